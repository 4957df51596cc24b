// Checked output files (io::OutFile, io::write_file_atomically).
#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "tandem/io/out_file.hpp"

#include "temp_dir.hpp"

using namespace tandem;
using tandem::test_support::TempDir;
namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

/// The message of the std::runtime_error fn throws ("" if none).
template <class F>
std::string error_of(F&& fn) {
  try {
    fn();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// /dev/full takes the open and refuses every write with ENOSPC, as a full disk does.
TEST(OutFile, FailedFlushNamesFileAndOsError) {
  io::OutFile f("/dev/full", io::OutFile::Mode::kAppend);
  f.write("step,t_s\n0,0\n");  // buffered: nothing written yet
  const std::string e = error_of([&] { f.flush(); });
  EXPECT_EQ(e, "cannot write '/dev/full': No space left on device");
  // Once failed, it stays failed: a later write or close cannot pretend the rows got there.
  EXPECT_EQ(error_of([&] { f.write("1,0.001\n"); f.flush(); }), e);
  EXPECT_EQ(error_of([&] { f.close(); }), e);
}

TEST(OutFile, FullBufferIsWrittenAndChecked) {
  io::OutFile f("/dev/full", io::OutFile::Mode::kAppend);
  const std::string row(1000, 'x');
  std::string e;
  for (int i = 0; i < 1000 && e.empty(); ++i) e = error_of([&] { f.write(row + "\n"); });  // > 64 KiB: write(2)
  EXPECT_EQ(e, "cannot write '/dev/full': No space left on device");
}

TEST(OutFile, CloseChecksTheLastRows) {
  io::OutFile f("/dev/full", io::OutFile::Mode::kAppend);
  f.write("last row\n");
  EXPECT_EQ(error_of([&] { f.close(); }), "cannot write '/dev/full': No space left on device");
}

TEST(OutFile, OpenFailureNamesFileAndOsError) {
  TempDir d;
  const fs::path p = d.path() / "no" / "such" / "tool.csv";
  EXPECT_EQ(error_of([&] { io::OutFile f(p, io::OutFile::Mode::kTruncate); }),
            "cannot create '" + p.string() + "': No such file or directory");
}

TEST(OutFile, WritesTruncatesAndAppends) {
  TempDir d;
  const fs::path p = d.path() / "a.csv";
  {
    io::OutFile f(p, io::OutFile::Mode::kTruncate);
    f.write("h\n1\n");
    f.close();
  }
  {
    io::OutFile f(p, io::OutFile::Mode::kAppend);
    f.write("2\n");
  }  // the destructor writes what is buffered
  EXPECT_EQ(slurp(p), "h\n1\n2\n");
  {
    io::OutFile f(p, io::OutFile::Mode::kTruncate);
    f.write("h\n");
    f.close();
  }
  EXPECT_EQ(slurp(p), "h\n");
}

TEST(OutFile, AtomicWriteReplacesWholeOrLeavesTheOldFile) {
  TempDir d;
  const fs::path p = d.path() / "summary.json";
  io::write_file_atomically(p, "{\"a\": 1}\n");
  EXPECT_EQ(slurp(p), "{\"a\": 1}\n");
  io::write_file_atomically(p, "{\"a\": 2}\n");
  EXPECT_EQ(slurp(p), "{\"a\": 2}\n");
  const fs::path bad = d.path() / "gone" / "summary.json";
  EXPECT_EQ(error_of([&] { io::write_file_atomically(bad, "{}"); }),
            "cannot write '" + bad.string() + "': No such file or directory");
  EXPECT_FALSE(fs::exists(d.path() / "summary.json.tmp"));
}
