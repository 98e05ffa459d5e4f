// Starting helper programs (gnuplot, gmsh) without a shell: an argument vector, never a command
// line, so that no path or scene text can be read as shell syntax.
#pragma once

#include <string>
#include <vector>

namespace usm
{
/// Runs argv[0] (looked up on PATH unless it contains a '/') with the given arguments, its
/// standard input from `stdin_file` (empty: /dev/null), its output and errors discarded. Returns
/// the program's exit status, or -1 where it could not be started or ended by a signal.
int run_process(const std::vector<std::string> &argv, const std::string &stdin_file = "");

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
