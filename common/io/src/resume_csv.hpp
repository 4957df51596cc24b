#pragma once
// The CSV checks of resuming a run folder (RunRecorder::resume, SpaceRunRecorder::resume): the headers, the
// complete lines a killed process left, the rows parsed with errors naming file, line and column.
#include <algorithm>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "tandem/io/csv_rows.hpp"
#include "tandem/io/out_file.hpp"

namespace tandem::io::resume_csv {

using csv::column_of;
using csv::split;

inline OutFile open_for_append(const std::filesystem::path& p) { return OutFile(p, OutFile::Mode::kAppend); }

/// Why a found header is not the expected one, for the error message.
inline std::string header_difference(const std::string& found, const std::string& expected) {
  const auto f = split(found), e = split(expected);
  for (std::size_t i = 0; i < f.size() && i < e.size(); ++i)
    if (f[i] != e[i])
      return "column " + std::to_string(i + 1) + " is '" + std::string(f[i]) + "' where this recorder writes '" +
             std::string(e[i]) + "'";
  return std::to_string(f.size()) + " columns where this recorder writes " + std::to_string(e.size());
}

/// A run file checked for resuming: its header is the expected one, and `complete` bytes end in '\n'.
struct CsvState {
  std::filesystem::path path;
  std::string header;
  std::uintmax_t size{0}, complete{0};
};

inline CsvState inspect_csv(const std::filesystem::path& p, const std::string& header) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(p, ec))
    throw std::runtime_error("cannot resume: '" + p.string() + "' does not exist");
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error("cannot resume: cannot read '" + p.string() + "'");
  std::string first;
  // A header without its '\n' was cut off while being written: it is not the header this recorder writes.
  const bool whole_line = static_cast<bool>(std::getline(in, first)) && !in.eof();
  if (!whole_line || first != header) {
    const std::string why = first.empty() && !whole_line ? "the file is empty"
                            : !whole_line                 ? "the header line is incomplete"
                                                          : header_difference(first, header);
    throw std::runtime_error("cannot resume: '" + p.string() + "': header differs from the one this recorder writes (" +
                             why + ")");
  }
  CsvState s{p, header, std::filesystem::file_size(p), 0};
  // The last '\n', searched from the end: the files can be large and only their tail matters here.
  char buf[4096];
  std::uintmax_t end = s.size;
  while (end > 0 && s.complete == 0) {
    const std::uintmax_t n = std::min<std::uintmax_t>(sizeof buf, end);
    in.clear();
    in.seekg(static_cast<std::streamoff>(end - n));
    if (!in.read(buf, static_cast<std::streamsize>(n)))
      throw std::runtime_error("cannot resume: cannot read '" + p.string() + "'");
    for (std::uintmax_t i = n; i-- > 0;) {
      if (buf[i] == '\n') {
        s.complete = end - n + i + 1;
        break;
      }
    }
    end -= n;
  }
  return s;  // complete >= header.size() + 1: the header line ends in '\n'
}

/// The complete rows of a checked run file, one at a time, with parse errors naming file, line and column.
class CsvRows {
 public:
  explicit CsvRows(const CsvState& f) : f_(f), names_(split(f_.header)), in_(f.path, std::ios::binary) {
    std::string header;
    std::getline(in_, header);
    pos_ = header.size() + 1;
  }

  bool next() {
    if (pos_ >= f_.complete || !std::getline(in_, line_)) return false;  // stops before a partial last line
    pos_ += line_.size() + 1;
    ++line_no_;
    fields_ = split(line_);
    if (fields_.size() != names_.size())
      fail("has " + std::to_string(fields_.size()) + " fields, the header " + std::to_string(names_.size()));
    return true;
  }
  bool empty_at(std::size_t col) const { return fields_[col].empty(); }
  std::int64_t int_at(std::size_t col) const { return number<std::int64_t>(col); }
  double double_at(std::size_t col) const { return number<double>(col); }

 private:
  template <class T>
  T number(std::size_t col) const {
    const std::string_view s = fields_[col];
    T v{};
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || r.ec != std::errc{} || r.ptr != s.data() + s.size())
      fail("column " + std::string(names_[col]) + " = '" + std::string(s) + "' is not a number");
    return v;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("cannot resume: '" + f_.path.string() + "' line " + std::to_string(line_no_) + ": " + what);
  }

  const CsvState& f_;
  std::vector<std::string_view> names_;
  std::ifstream in_;
  std::string line_;
  std::vector<std::string_view> fields_;
  std::uintmax_t pos_{0};
  std::int64_t line_no_{1};  // the header is line 1
};

}  // namespace tandem::io::resume_csv
