// Run-folder claims (io::claim_run_folder, io::make_unique_run_folder).
#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "tandem/io/run_folder.hpp"

#include "temp_dir.hpp"

using namespace tandem;
using tandem::test_support::TempDir;
namespace fs = std::filesystem;

TEST(RunFolder, SecondClaimOfALockedFolderIsRefused) {
  TempDir d;
  const fs::path dir = d.path() / "run";
  io::RunFolderLock first = io::claim_run_folder(dir, false);
  ASSERT_TRUE(first.held());
  try {
    io::claim_run_folder(dir, true);  // even with --overwrite: a run is writing into it
    FAIL() << "second claim accepted";
  } catch (const io::RunFolderRefused& e) {
    EXPECT_NE(std::string(e.what()).find("run folder '" + dir.string() + "' is in use by another run"), std::string::npos)
        << e.what();
  }
  first = io::RunFolderLock();  // released: the folder can be claimed again (a restarted process)
  EXPECT_TRUE(io::claim_run_folder(dir, false).held());
}

TEST(RunFolder, FolderHoldingARunIsRefusedUnlessOverwrite) {
  TempDir d;
  for (const std::string f : {"tool.csv", "summary.json", "run.json", "sf/tool.csv", "ehgo/summary.json"}) {
    const fs::path dir = d.path() / ("run-" + std::to_string(std::hash<std::string>{}(f)));
    fs::create_directories((dir / f).parent_path());
    std::ofstream(dir / f) << "x\n";
    try {
      io::claim_run_folder(dir, false);
      FAIL() << "folder with " << f << " accepted";
    } catch (const io::RunFolderRefused& e) {
      EXPECT_EQ(std::string(e.what()),
                "run folder '" + dir.string() + "' already holds a run (" + f + "); use --overwrite or another --out");
    }
    EXPECT_TRUE(io::claim_run_folder(dir, true).held());
  }
}

TEST(RunFolder, EmptyOrLogsOnlyFolderIsAccepted) {
  TempDir d;
  const fs::path dir = d.path() / "run";
  fs::create_directories(dir / "logs");
  std::ofstream(dir / "logs" / "tandem-base-uav.out") << "x\n";
  EXPECT_TRUE(io::claim_run_folder(dir, false).held());
  EXPECT_TRUE(io::claim_run_folder(d.path() / "new" / "nested", false).held());  // created
}

TEST(RunFolder, UniqueFoldersInTheSameSecondDiffer) {
  TempDir d;
  const fs::path a = io::make_unique_run_folder(d.path() / "runs", "sim-paper-");
  const fs::path b = io::make_unique_run_folder(d.path() / "runs", "sim-paper-");
  EXPECT_NE(a, b);
  EXPECT_TRUE(fs::is_directory(a));
  EXPECT_TRUE(fs::is_directory(b));
  EXPECT_EQ(a.filename().string().rfind("sim-paper-", 0), 0u) << a;
  EXPECT_TRUE(fs::is_empty(a));
}
