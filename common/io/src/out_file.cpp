#include "tandem/io/out_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <stdexcept>
#include <sys/stat.h>
#include <unistd.h>

namespace tandem::io {

namespace {
std::string os_error(const std::string& what, const std::filesystem::path& p, int err) {
  return what + " '" + p.string() + "': " + std::strerror(err);
}
}  // namespace

OutFile::OutFile(const std::filesystem::path& path, Mode mode) : path_(path) {
  const int flags = O_WRONLY | O_CREAT | O_CLOEXEC | (mode == Mode::kTruncate ? O_TRUNC : O_APPEND);
  fd_ = ::open(path.c_str(), flags, 0644);
  if (fd_ < 0) throw std::runtime_error(os_error(mode == Mode::kTruncate ? "cannot create" : "cannot open", path, errno));
  struct stat st {};
  if (::fstat(fd_, &st) != 0) {
    const int err = errno;
    release();
    throw std::runtime_error(os_error("cannot stat", path, err));
  }
  size_ = static_cast<long long>(st.st_size);
  buf_.reserve(kBufferBytes + 4096);
}

OutFile::~OutFile() {
  try {
    close();
  } catch (const std::exception&) {
    // Reported by whoever called flush()/close() before; the file keeps its complete lines either way.
  }
}

OutFile::OutFile(OutFile&& o) noexcept
    : fd_(o.fd_), path_(std::move(o.path_)), buf_(std::move(o.buf_)), size_(o.size_), error_(std::move(o.error_)) {
  o.fd_ = -1;
}

OutFile& OutFile::operator=(OutFile&& o) noexcept {
  if (this != &o) {
    try {
      close();
    } catch (const std::exception&) {
    }
    fd_ = o.fd_;
    path_ = std::move(o.path_);
    buf_ = std::move(o.buf_);
    size_ = o.size_;
    error_ = std::move(o.error_);
    o.fd_ = -1;
  }
  return *this;
}

void OutFile::release() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void OutFile::fail(const std::string& what, int err) {
  error_ = os_error(what, path_, err);
  buf_.clear();
  throw std::runtime_error(error_);
}

void OutFile::flush() {
  if (!error_.empty()) throw std::runtime_error(error_);
  if (fd_ < 0 || buf_.empty()) return;
  std::size_t done = 0;
  while (done < buf_.size()) {
    const ssize_t n = ::write(fd_, buf_.data() + done, buf_.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = n < 0 ? errno : EIO;
      // Cut a line the disk took only part of: the rows before it stay readable, none is half there.
      const std::size_t last_nl = std::string_view(buf_.data(), done).rfind('\n');
      const long long keep = size_ + (last_nl == std::string_view::npos ? 0 : static_cast<long long>(last_nl) + 1);
      if (static_cast<long long>(done) != keep - size_) (void)::ftruncate(fd_, static_cast<off_t>(keep));
      size_ = keep;
      fail("cannot write", err);
    }
    done += static_cast<std::size_t>(n);
  }
  size_ += static_cast<long long>(done);
  buf_.clear();
}

void OutFile::close() {
  if (fd_ < 0) {
    if (!error_.empty()) throw std::runtime_error(error_);
    return;
  }
  try {
    flush();
  } catch (...) {
    release();
    throw;
  }
  const int rc = ::close(fd_);
  fd_ = -1;
  if (rc != 0 && errno != EINTR) fail("cannot write", errno);
}

void write_file_atomically(const std::filesystem::path& path, std::string_view content) {
  std::filesystem::path tmp = path;
  tmp += ".tmp";
  try {
    OutFile f(tmp, OutFile::Mode::kTruncate);
    f.write(content);
    f.close();
  } catch (const std::runtime_error& e) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    // Name the file the caller asked for; the OS error is the temporary file's.
    const std::string msg = e.what();
    const auto colon = msg.rfind("': ");
    throw std::runtime_error("cannot write '" + path.string() + "'" +
                             (colon == std::string::npos ? std::string() : msg.substr(colon + 1)));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error(os_error("cannot write", path, err));
  }
}

}  // namespace tandem::io
