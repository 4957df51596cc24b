#pragma once
/// @file out_file.hpp
/// An output file whose every write is checked. std::ofstream hides errno and reports a failed write only
/// through a state bit nobody reads; a run folder on a full disk then looked complete. OutFile buffers like a
/// stream (one write(2) per 64 KiB) and turns a failed write, flush or close into std::runtime_error naming
/// the file and the OS error ("cannot write 'runs/x/tool.csv': No space left on device").
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

namespace tandem::io {

class OutFile {
 public:
  enum class Mode { kTruncate, kAppend };

  OutFile() = default;
  /// Opens (creating it, mode 0644) path. Throws std::runtime_error naming the file and the OS error.
  OutFile(const std::filesystem::path& path, Mode mode);
  /// Flushes and closes; an error here is not reported (call close() to see it), but the file still keeps
  /// only complete lines.
  ~OutFile();
  OutFile(OutFile&& o) noexcept;
  OutFile& operator=(OutFile&& o) noexcept;
  OutFile(const OutFile&) = delete;
  OutFile& operator=(const OutFile&) = delete;

  /// Appends s to the buffer; writes the buffer out when it is full. Throws like flush().
  void write(std::string_view s) {
    buf_.append(s.data(), s.size());
    if (buf_.size() >= kBufferBytes) flush();
  }
  /// Writes the buffer out. On a failed write(2) the file is cut back to its last complete line (what was
  /// written before stays readable), the file is marked failed and std::runtime_error is thrown naming the
  /// file and strerror(errno); every later write, flush or close throws the same error.
  void flush();
  /// flush(), then close(2), checked. Idempotent.
  void close();

  bool is_open() const { return fd_ >= 0; }
  const std::filesystem::path& path() const { return path_; }

 private:
  static constexpr std::size_t kBufferBytes = 64 * 1024;
  [[noreturn]] void fail(const std::string& what, int err);
  void release() noexcept;

  int fd_{-1};
  std::filesystem::path path_;
  std::string buf_;
  long long size_{0};  // bytes in the file (what this object wrote after the size it found)
  std::string error_;  // set once a write failed
};

/// Writes content to path through a temporary file in the same folder and renames it over path: a failed
/// write (full disk) leaves no half-written file, and a previous version of path stays as it was.
/// Throws std::runtime_error naming the file and the OS error.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

}  // namespace tandem::io
