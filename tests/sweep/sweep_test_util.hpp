#pragma once
// Helpers of the sweep tests: sweep files written into a fresh folder beside a copy of the paper scenario.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

namespace tandem::sweep_test {

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

inline void write_file(const std::filesystem::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary);
  f << text;
}

/// A folder per test holding paper.yaml (optionally shortened to duration_s), removed at the end.
class SweepDir {
 public:
  explicit SweepDir(double duration_s = 10.0) {
    static std::atomic<int> counter{0};
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            ("tandem_sweep_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" +
             std::to_string(::getpid()) + "_" + std::to_string(counter++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
    std::string paper = read_file(std::string(TANDEM_SOURCE_DIR) + "/deploy/scenarios/paper.yaml");
    std::ostringstream d;
    d << "duration_s: " << duration_s;
    paper = std::regex_replace(paper, std::regex("duration_s: 10.0"), d.str(), std::regex_constants::format_first_only);
    write_file(path_ / "paper.yaml", paper);
  }
  ~SweepDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  SweepDir(const SweepDir&) = delete;
  SweepDir& operator=(const SweepDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  /// Writes a sweep file "scenario: paper.yaml\n" + body and returns its path.
  std::filesystem::path sweep(const std::string& body, const std::string& name = "s.yaml") const {
    write_file(path_ / name, "scenario: paper.yaml\n" + body);
    return path_ / name;
  }

 private:
  std::filesystem::path path_;
};

}  // namespace tandem::sweep_test
