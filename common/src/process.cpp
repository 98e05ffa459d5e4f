#include <usm/exit_status.hpp>
#include <usm/process.hpp>

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <thread>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>

extern char **environ;

namespace usm
{
ProcessResult run_process(const std::vector<std::string> &argv, const ProcessOptions &options)
{
  ProcessResult result;
  if (argv.empty())
    return result;
  std::vector<char *> args;
  for (const auto &a : argv)
    args.push_back(const_cast<char *>(a.c_str()));
  args.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, options.stdin_file.empty() ? "/dev/null" : options.stdin_file.c_str(),
                                   O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  if (options.stderr_file.empty())
    posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  else
    posix_spawn_file_actions_addopen(&actions, 2, options.stderr_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t     pid = 0;
  const int rc  = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0)
    return result;
  const auto t0     = std::chrono::steady_clock::now();
  int        status = 0;
  while (true)
  {
    const pid_t w = waitpid(pid, &status, options.timeout_s > 0 ? WNOHANG : 0);
    if (w == pid)
      break;
    if (w < 0 && errno != EINTR)
      return result;
    if (options.timeout_s > 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > options.timeout_s)
    {
      ::kill(pid, SIGKILL);
      while (waitpid(pid, &status, 0) < 0 && errno == EINTR)
        ;
      result.timed_out = true;
      return result;
    }
    if (options.timeout_s > 0)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  result.signalled   = WIFSIGNALED(status);
  result.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

bool executable_exists(const std::string &name)
{
  if (name.find('/') != std::string::npos)
    return ::access(name.c_str(), X_OK) == 0;
  const char *path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':'))
  {
    const std::string candidate = (dir.empty() ? "." : dir) + "/" + name;
    struct stat st{};
    if (::stat(candidate.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(candidate.c_str(), X_OK) == 0)
      return true;
  }
  return false;
}

ScratchDirectory::ScratchDirectory()
{
  const char *tmp = std::getenv("TMPDIR");
  std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/usm-XXXXXX";
  std::vector<char> buffer(pattern.begin(), pattern.end());
  buffer.push_back('\0');
  if (!::mkdtemp(buffer.data()))
    throw IOError("cannot create a temporary folder under " + pattern.substr(0, pattern.size() - 11) + ": " +
                  std::strerror(errno));
  path_ = buffer.data();
}

ScratchDirectory::~ScratchDirectory()
{
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}
} // namespace usm
