#pragma once
// Safe output files (issue 20.2): the one routine every sectio output goes through, the
// lock on an output folder, and the check that an output does not replace an input.
// docs/hardening.md, "Output files".
#include <stdexcept>
#include <string>
#include <vector>

namespace sectio::io {

// An output that could not be written: what() names the target path and the system's
// reason (strerror). The commands map it to exit status 4.
class OutputError : public std::runtime_error {
 public:
  OutputError(std::string path, const std::string& message);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// Writes `content` to `path` so that a reader sees the old file or the whole new one,
// never a part: a temporary `.<name>.<pid>.<random>.tmp` is created in the target's folder
// with O_CREAT|O_EXCL|O_NOFOLLOW (a planted file or symlink of that name is never opened;
// another name is drawn), written with every write(2) checked (ENOSPC, EFBIG; SIGXFSZ is
// ignored so that RLIMIT_FSIZE gives EFBIG instead of killing the process), fsync'ed, closed
// (checked) and renamed over `path`. rename(2) replaces a symlink at `path` itself, never
// its target. On any failure the temporary is removed and OutputError is thrown; `path`
// is then unchanged.
// sync = false skips the fsync: the file then survives a killed process (the kernel has
// it once rename(2) returned), not a power loss; for files rewritten at every step
// (the checkpoint), where an fsync each time costs more than the step.
void write_file_atomically(const std::string& path, const std::string& content,
                           bool sync = true);

// An exclusive lock on an output folder: flock(LOCK_EX | LOCK_NB) on DIR/.sectio.lock
// (opened with O_NOFOLLOW), held until destruction. The file records the holder's pid,
// command and start time, so a refused run can name the run that holds the folder. The
// kernel drops the lock when the process ends, however it ends: no stale locks.
class OutputLock {
 public:
  // Takes the lock (DIR must exist). Throws OutputLocked if another process holds it,
  // OutputError if the lock file cannot be opened or written.
  OutputLock(const std::string& dir, const std::string& command);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
};

// The folder is locked by another run; holder() is the lock file's record of it.
class OutputLocked : public OutputError {
 public:
  OutputLocked(std::string path, std::string holder);
  const std::string& holder() const { return holder_; }

 private:
  std::string holder_;
};

// Name of the lock file in an output folder.
inline constexpr const char* kOutputLockName = ".sectio.lock";

// Whether two paths name the same existing file (std::filesystem::equivalent; false if
// either does not exist or cannot be examined). Follows symlinks.
bool same_file(const std::string& a, const std::string& b);

// Whether `name` (a file name, no folder) is one `sectio run` writes into its output
// folder: result.json, history.csv, sectio.pvd, sectio_*.vtu, checkpoint.json,
// checkpoint_steps.jsonl and the lock file. (Temporaries are new files, O_EXCL: never an
// input.)
bool is_run_output_name(const std::string& name);

// The first of `inputs` that `sectio run` into `out_dir` would replace: an input that is,
// or is a link to, a file of `out_dir` with an output name (is_run_output_name). Returns
// {input, output path}, or two empty strings. Inputs that do not exist are skipped.
std::pair<std::string, std::string> input_overwritten_by_run(
    const std::string& out_dir, const std::vector<std::string>& inputs);

}  // namespace sectio::io
