// Starting helper programs (gnuplot, gmsh) without a shell: an argument vector, never a command
// line, so that no path or scene text can be read as shell syntax.
#pragma once

#include <string>
#include <vector>

namespace usm
{
struct ProcessOptions
{
  std::string stdin_file;       ///< empty: /dev/null
  std::string stderr_file;      ///< empty: discarded (stdout always is)
  double      timeout_s = 0;    ///< > 0: killed (SIGKILL) after this many seconds
};

struct ProcessResult
{
  int  exit_status = -1; ///< the program's exit status; -1 where it could not start, was killed or timed out
  bool signalled = false, timed_out = false;
};

/// Runs argv[0] (looked up on PATH unless it contains a '/') with the given arguments.
ProcessResult run_process(const std::vector<std::string> &argv, const ProcessOptions &options = {});

/// Whether `name` is an executable file on PATH (or, with a '/', at that path).
bool executable_exists(const std::string &name);

/// A private temporary folder (mkdtemp under $TMPDIR or /tmp), removed with everything in it when
/// the object goes out of scope: scratch files of a plot or a mesh never land in an output folder.
class ScratchDirectory
{
public:
  ScratchDirectory();
  ~ScratchDirectory();
  ScratchDirectory(const ScratchDirectory &)            = delete;
  ScratchDirectory &operator=(const ScratchDirectory &) = delete;
  const std::string &path() const { return path_; }

private:
  std::string path_;
};
} // namespace usm
