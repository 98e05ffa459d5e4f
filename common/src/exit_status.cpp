#include <usm/exit_status.hpp>

#include <filesystem>
#include <ios>
#include <iostream>
#include <new>

namespace usm
{
int exit_status_of(const std::exception &e)
{
  if (dynamic_cast<const InputError *>(&e))
    return exit_bad_input;
  if (dynamic_cast<const NotConvergedError *>(&e))
    return exit_not_converged;
  return exit_other;
}

bool ends_the_run(const std::exception &e)
{
  return dynamic_cast<const InputError *>(&e) || dynamic_cast<const IOError *>(&e) ||
         dynamic_cast<const std::bad_alloc *>(&e) || dynamic_cast<const std::filesystem::filesystem_error *>(&e) ||
         dynamic_cast<const std::ios_base::failure *>(&e);
}

int run_guarded(const std::string &program, const std::function<int()> &body, const bool print)
{
  try
  {
    return body();
  }
  catch (const std::bad_alloc &)
  {
    if (print)
      std::cerr << program << ": out of memory\n";
    return exit_other;
  }
  catch (const std::exception &e)
  {
    if (print)
      std::cerr << program << ": " << e.what() << "\n";
    return exit_status_of(e);
  }
  catch (...)
  {
    if (print)
      std::cerr << program << ": unknown error\n";
    return exit_other;
  }
}
} // namespace usm
