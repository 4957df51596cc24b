#pragma once
/// @file run_folder.hpp
/// A run folder belongs to one run. Two runs writing into one folder interleaved their rows (two launches
/// with the same --out), and a second run silently overwrote the first. A writer therefore claims its folder:
/// an exclusive flock(2) on DIR/.tandem.lock for the life of the process (the kernel releases it when the
/// process dies, so a killed ground station can be started again and rejoin its folder), and it refuses a
/// folder that already holds a run's outputs unless told to overwrite them.
#include <filesystem>
#include <stdexcept>
#include <string>

namespace tandem::io {

/// A folder that may not be used: it is locked by another process, or holds a run (a configuration error:
/// exit status 2). The message names the folder and what is in it.
struct RunFolderRefused : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Holds the lock of a run folder; released on destruction (and by the kernel when the process dies).
class RunFolderLock {
 public:
  RunFolderLock() = default;
  ~RunFolderLock();
  RunFolderLock(RunFolderLock&& o) noexcept : fd_(o.fd_), dir_(std::move(o.dir_)) { o.fd_ = -1; }
  RunFolderLock& operator=(RunFolderLock&& o) noexcept;
  RunFolderLock(const RunFolderLock&) = delete;
  RunFolderLock& operator=(const RunFolderLock&) = delete;

  bool held() const { return fd_ >= 0; }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  friend RunFolderLock lock_run_folder(const std::filesystem::path& dir);
  int fd_{-1};
  std::filesystem::path dir_;
};

/// The name of the lock file inside a run folder.
inline constexpr const char* kRunFolderLockName = ".tandem.lock";

/// Creates dir (and parents) and takes its lock without waiting. Throws RunFolderRefused when another
/// process holds it ("run folder 'runs/x' is in use by another run (process holding runs/x/.tandem.lock)"),
/// std::runtime_error (with the OS error) when the folder or the lock file cannot be created.
RunFolderLock lock_run_folder(const std::filesystem::path& dir);

/// The first of a run's outputs found in dir, as a path relative to it (tool.csv, summary.json, run.json, and
/// the same in the sf/ and ehgo/ subfolders tandem-sim --controller both writes); empty when there is none.
std::string run_output_in(const std::filesystem::path& dir);

/// lock_run_folder(), then, unless overwrite, refuses a folder holding a run's outputs with
/// RunFolderRefused("run folder 'DIR' already holds a run (tool.csv); use --overwrite or another --out").
RunFolderLock claim_run_folder(const std::filesystem::path& dir, bool overwrite);

/// A new, empty folder parent/PREFIXYYYYmmdd-HHMMSS-XXXXXX (local time, random suffix: unique even for runs
/// started in the same second). Creates parent. Throws std::runtime_error with the OS error.
std::filesystem::path make_unique_run_folder(const std::filesystem::path& parent, const std::string& prefix);

/// The time now as std::strftime formats it, in local time or (utc) in UTC: "%Y%m%d-%H%M%S" is the stamp of a
/// run folder's name and of a ground station's run id.
std::string time_now(const char* strftime_format, bool utc = false);

}  // namespace tandem::io
