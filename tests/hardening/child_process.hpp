#pragma once
// A program run in a child process by the hardening tests: killed, limited (RLIMIT_FSIZE for
// a full disk, RLIMIT_AS for `ulimit -v`), with its standard output and error in files.
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <optional>
#include <string>
#include <vector>

namespace sectio::test {

struct ChildOptions {
  std::string stdout_file = "/dev/null";
  std::string stderr_file = "/dev/null";
  std::string cwd;                     // empty: the parent's
  std::optional<rlim_t> file_size;     // RLIMIT_FSIZE in bytes
  std::optional<rlim_t> address_space; // RLIMIT_AS in bytes
};

// Starts argv (argv[0] the executable's path); returns the child's pid.
inline pid_t start_child(std::vector<std::string> argv, const ChildOptions& o = {}) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (o.file_size) {
      const rlimit rl{*o.file_size, *o.file_size};
      ::setrlimit(RLIMIT_FSIZE, &rl);
    }
    if (o.address_space) {
      const rlimit rl{*o.address_space, *o.address_space};
      ::setrlimit(RLIMIT_AS, &rl);
    }
    if (!o.cwd.empty() && ::chdir(o.cwd.c_str()) != 0) ::_exit(126);
    const int out = ::open(o.stdout_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = ::open(o.stderr_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (out >= 0) ::dup2(out, 1);
    if (err >= 0) ::dup2(err, 2);
    std::vector<char*> args;
    for (auto& a : argv) args.push_back(a.data());
    args.push_back(nullptr);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  return pid;
}

// Waits for the child: its exit status, or 128 + the signal that killed it.
inline int wait_child(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

inline int run_child(std::vector<std::string> argv, const ChildOptions& o = {}) {
  return wait_child(start_child(std::move(argv), o));
}

}  // namespace sectio::test
