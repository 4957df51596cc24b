#include "tandem/io/run_folder.hpp"

#include <cerrno>
#include <cstring>
#include <ctime>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

namespace tandem::io {

RunFolderLock::~RunFolderLock() {
  if (fd_ >= 0) ::close(fd_);  // closing the descriptor releases the flock
}

RunFolderLock& RunFolderLock::operator=(RunFolderLock&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = o.fd_;
    dir_ = std::move(o.dir_);
    o.fd_ = -1;
  }
  return *this;
}

RunFolderLock lock_run_folder(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create run folder '" + dir.string() + "': " + ec.message());
  const std::filesystem::path lock = dir / kRunFolderLockName;
  // O_CLOEXEC: a child (gnuplot) must not keep the folder locked after this process is gone.
  const int fd = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot create '" + lock.string() + "': " + std::strerror(errno));
  int rc;
  do rc = ::flock(fd, LOCK_EX | LOCK_NB);
  while (rc != 0 && errno == EINTR);
  if (rc != 0) {
    const int err = errno;
    ::close(fd);
    if (err == EWOULDBLOCK)
      throw RunFolderRefused("run folder '" + dir.string() + "' is in use by another run (a running process holds " +
                             lock.string() + "); use another --out");
    throw std::runtime_error("cannot lock '" + lock.string() + "': " + std::strerror(err));
  }
  RunFolderLock l;
  l.fd_ = fd;
  l.dir_ = dir;
  return l;
}

std::string run_output_in(const std::filesystem::path& dir) {
  static const char* const kOutputs[] = {"tool.csv",      "summary.json",      "run.json",
                                         "sf/tool.csv",   "sf/summary.json",   "ehgo/tool.csv",
                                         "ehgo/summary.json"};
  for (const char* f : kOutputs) {
    std::error_code ec;
    if (std::filesystem::exists(dir / f, ec)) return f;
  }
  return "";
}

RunFolderLock claim_run_folder(const std::filesystem::path& dir, bool overwrite) {
  RunFolderLock l = lock_run_folder(dir);
  if (!overwrite) {
    if (const std::string f = run_output_in(dir); !f.empty())
      throw RunFolderRefused("run folder '" + dir.string() + "' already holds a run (" + f +
                             "); use --overwrite or another --out");
  }
  return l;
}

std::filesystem::path make_unique_run_folder(const std::filesystem::path& parent, const std::string& prefix) {
  std::error_code ec;
  std::filesystem::create_directories(parent, ec);
  if (ec) throw std::runtime_error("cannot create '" + parent.string() + "': " + ec.message());
  std::string tmpl = (parent / (prefix + time_now("%Y%m%d-%H%M%S") + "-XXXXXX")).string();
  std::vector<char> buf(tmpl.begin(), tmpl.end());
  buf.push_back('\0');
  if (!::mkdtemp(buf.data()))
    throw std::runtime_error("cannot create a run folder in '" + parent.string() + "': " + std::strerror(errno));
  ::chmod(buf.data(), 0755);  // mkdtemp makes it private; a run folder is as readable as one made by mkdir
  return std::filesystem::path(buf.data());
}

std::string time_now(const char* strftime_format, bool utc) {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  if (utc) gmtime_r(&now, &tm);
  else localtime_r(&now, &tm);
  char buf[64];
  return std::strftime(buf, sizeof buf, strftime_format, &tm) > 0 ? buf : "";
}

}  // namespace tandem::io
