#include "io/safe_file.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <mutex>

namespace sectio::io {

namespace fs = std::filesystem;

OutputError::OutputError(std::string path, const std::string& message)
    : std::runtime_error(message), path_(std::move(path)) {}

OutputLocked::OutputLocked(std::string path, std::string holder)
    : OutputError(path, "output folder " + fs::path(path).parent_path().string() +
                            " is in use by another run (" + holder + ", lock " + path +
                            "); wait for it to finish or choose another --out"),
      holder_(std::move(holder)) {}

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what, int err) {
  throw OutputError(path, "cannot write " + path + ": " + what + " (" + std::strerror(err) + ")");
}

// RLIMIT_FSIZE kills a process with SIGXFSZ unless it is ignored; ignored, write(2) fails
// with EFBIG, which is reported like a full disk. A handler someone installed is kept.
void ignore_sigxfsz() {
  static std::once_flag once;
  std::call_once(once, [] {
    struct sigaction old {};
    if (sigaction(SIGXFSZ, nullptr, &old) == 0 && old.sa_handler == SIG_DFL) {
      struct sigaction ign {};
      ign.sa_handler = SIG_IGN;
      sigemptyset(&ign.sa_mask);
      sigaction(SIGXFSZ, &ign, nullptr);
    }
  });
}

std::uint64_t random_u64() {
  std::uint64_t r = 0;
  if (getrandom(&r, sizeof r, GRND_NONBLOCK) != static_cast<ssize_t>(sizeof r)) {
    r = static_cast<std::uint64_t>(
        std::chrono::steady_clock::now().time_since_epoch().count());
  }
  return r;
}

// Writes all of `data` to fd; returns 0 or the errno of the failing write(2).
int write_all(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    if (n == 0) return EIO;
    data += n;
    size -= static_cast<std::size_t>(n);
  }
  return 0;
}

// Open flags of every file sectio creates.
constexpr int kCreateFlags = O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC;

}  // namespace

void write_file_atomically(const std::string& path, const std::string& content, bool sync) {
  ignore_sigxfsz();
  const fs::path target(path);
  std::string name = target.filename().string();
  if (name.empty() || name == "." || name == "..")
    throw OutputError(path, "cannot write " + path + ": not a file name");
  // NAME_MAX is 255: keep the temporary's name below it for long target names.
  if (name.size() > 180) name.resize(180);
  // rename(2) would replace a device, FIFO or folder entry (as root: /dev/full, or the
  // link /dev/stdout): only a regular file, or a symlink to one (or to nothing), is replaced.
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
    throw OutputError(path, "cannot write " + path + ": it exists and is not a regular file (" +
                                (S_ISDIR(st.st_mode) ? "a folder" : "a device, FIFO or socket") +
                                "); give the name of a file");
  const fs::path folder = target.parent_path();
  std::string tmp;
  int fd = -1;
  for (int attempt = 0; fd < 0; ++attempt) {
    char suffix[64];
    std::snprintf(suffix, sizeof suffix, ".%ld.%016llx.tmp", static_cast<long>(::getpid()),
                  static_cast<unsigned long long>(random_u64()));
    tmp = (folder / ("." + name + suffix)).string();
    fd = ::open(tmp.c_str(), kCreateFlags, 0644);
    if (fd < 0 && (errno != EEXIST || attempt >= 100))
      fail(path, "cannot create a temporary file in " +
                     (folder.empty() ? std::string(".") : folder.string()),
           errno);
  }
  auto give_up = [&](const std::string& what, int err) {
    if (fd >= 0) ::close(fd);
    ::unlink(tmp.c_str());
    fail(path, what, err);
  };
  if (const int err = write_all(fd, content.data(), content.size())) give_up("write failed", err);
  if (sync && ::fsync(fd) != 0) give_up("fsync failed", errno);
  const int closed = ::close(fd);
  fd = -1;
  if (closed != 0) give_up("close failed", errno);
  // rename(2) replaces the target in one step: a reader sees the old or the new file.
  // The folder is not fsync'ed: that would double the cost of a VTU step (measured 0.23 s
  // -> 0.45 s for 10 steps of 4 files on ext4) and only matters for a power loss; a killed
  // process loses nothing once rename(2) returned.
  if (::rename(tmp.c_str(), path.c_str()) != 0) give_up("rename failed", errno);
}

OutputLock::OutputLock(const std::string& dir, const std::string& command)
    : path_((fs::path(dir) / kOutputLockName).string()) {
  ignore_sigxfsz();
  // Not O_EXCL: the file stays after a run and is locked again by the next one. O_NOFOLLOW:
  // a symlink planted at the name is refused (ELOOP), its target never truncated.
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd_ < 0) fail(path_, "cannot open the lock file", errno);
  struct stat st {};
  const bool stat_failed = ::fstat(fd_, &st) != 0;
  if (stat_failed || !S_ISREG(st.st_mode)) {
    const int err = stat_failed ? errno : EINVAL;
    ::close(fd_);
    fd_ = -1;
    fail(path_, "the lock file is not a regular file", err);
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    std::string holder;
    if (err == EWOULDBLOCK) {
      char buf[512];
      ssize_t n;
      while ((n = ::pread(fd_, buf, sizeof buf - 1, 0)) < 0 && errno == EINTR) {
      }
      // "pid 123\nstarted ...\ncommand ...\n" -> "pid 123, started ..., command ..."
      for (ssize_t i = 0; i < n; ++i) {
        if (buf[i] != '\n') {
          holder += buf[i];
        } else if (i + 1 < n) {
          holder += ", ";
        }
      }
      if (holder.empty()) holder = "holder not recorded yet";
    }
    ::close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK) throw OutputLocked(path_, holder);
    fail(path_, "cannot lock the output folder", err);
  }
  // Record who holds the folder (read by a refused run).
  char started[64];
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  std::strftime(started, sizeof started, "%Y-%m-%dT%H:%M:%SZ", &tm);
  const std::string record = "pid " + std::to_string(::getpid()) + "\nstarted " + started +
                             "\ncommand " + command + "\n";
  int err = 0;
  if (::ftruncate(fd_, 0) != 0) err = errno;
  if (!err) {
    const char* p = record.data();
    std::size_t left = record.size();
    off_t at = 0;
    while (left > 0) {
      const ssize_t n = ::pwrite(fd_, p, left, at);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        err = n < 0 ? errno : EIO;
        break;
      }
      p += n, at += n, left -= static_cast<std::size_t>(n);
    }
  }
  if (err) {
    ::close(fd_);
    fd_ = -1;
    fail(path_, "cannot record the run in the lock file", err);
  }
}

OutputLock::~OutputLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock
}

bool same_file(const std::string& a, const std::string& b) {
  std::error_code ec;
  const bool same = fs::equivalent(a, b, ec);
  return !ec && same;
}

bool is_run_output_name(const std::string& n) {
  auto starts = [&](const char* p) { return n.rfind(p, 0) == 0; };
  auto ends = [&](const char* s) {
    const std::size_t k = std::strlen(s);
    return n.size() >= k && n.compare(n.size() - k, k, s) == 0;
  };
  // The checkpoint names are app/checkpoint.hpp's kCheckpointName, kCheckpointStepsName.
  return n == "result.json" || n == "history.csv" || n == "sectio.pvd" || n == kOutputLockName ||
         n == "checkpoint.json" || n == "checkpoint.previous.json" ||
         n == "checkpoint_steps.jsonl" ||
         (starts("sectio_") && ends(".vtu"));
}

std::pair<std::string, std::string> input_overwritten_by_run(
    const std::string& out_dir, const std::vector<std::string>& inputs) {
  std::error_code ec;
  if (!fs::is_directory(out_dir, ec)) return {};
  for (fs::directory_iterator it(out_dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (!is_run_output_name(name)) continue;
    for (const std::string& in : inputs) {
      if (same_file(in, it->path().string())) return {in, it->path().string()};
    }
  }
  return {};
}

}  // namespace sectio::io
