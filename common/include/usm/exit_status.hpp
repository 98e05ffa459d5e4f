// The exit-status contract of every program (contracts.md, "Exit status"), in one place:
//   0 success, 1 bad input (scene, override, command line), 2 a study did not converge or its
//   result failed an admissibility check, 3 anything else (I/O, memory, internal errors).
#pragma once

#include <functional>
#include <stdexcept>
#include <string>

namespace usm
{
enum ExitStatus : int
{
  exit_success       = 0,
  exit_bad_input     = 1,
  exit_not_converged = 2,
  exit_other         = 3
};

/// Bad input: a scene file, an override or a command-line argument. The message names the key
/// (or argument) and the file.
class InputError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// A solve that did not converge, or whose solution fails a check it must satisfy (amplitude
/// target, Coulomb bound, force balance, linear-theory limits): nothing converged-looking is written.
class NotConvergedError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// A file that cannot be written or read (not the scene: that is InputError).
class IOError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// The status an exception stands for: InputError 1, NotConvergedError 2, I/O, memory and every
/// other exception 3.
int exit_status_of(const std::exception &e);

/// True for the failures that end a whole run rather than one study: bad input, I/O, memory.
/// Any other exception inside a study is that study's numerical failure (exit status 2).
bool ends_the_run(const std::exception &e);

/// Runs a program's body and maps whatever it throws to the contract's status, printing a one-line
/// reason "program: message" on stderr (only where `print` is true, e.g. on MPI rank 0).
int run_guarded(const std::string &program, const std::function<int()> &body, bool print = true);
} // namespace usm
