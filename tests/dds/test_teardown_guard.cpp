// app::TeardownGuard: the end of a participant once its exit status is known (tandem/app/process.hpp).
#include <sched.h>

#include <chrono>
#include <memory>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include "tandem/app/process.hpp"
#include "tandem/dds/node.hpp"

namespace {

std::shared_ptr<spdlog::logger> stream_logger(std::ostringstream& out) {
  return std::make_shared<spdlog::logger>("teardown", std::make_shared<spdlog::sinks::ostream_sink_st>(out));
}

TEST(TeardownGuard, ATeardownThatEndsInTimeLeavesTheProcessRunningAndSaysNothing) {
  std::ostringstream out;
  auto log = stream_logger(out);
  { tandem::app::TeardownGuard guard(1, *log, 30.0); }  // the teardown: nothing to do
  EXPECT_EQ(out.str().find("did not end"), std::string::npos) << out.str();
}

TEST(TeardownGuard, PutsEveryThreadBackToNormalScheduling) {
  std::ostringstream out;
  auto log = stream_logger(out);
  tandem::dds::raise_process_priority(5, *log);
  if (sched_getscheduler(0) != SCHED_FIFO) GTEST_SKIP() << "SCHED_FIFO not permitted here: " << out.str();
  tandem::app::TeardownGuard guard(0, *log, 30.0);
  EXPECT_EQ(sched_getscheduler(0), SCHED_OTHER);
}

TEST(TeardownGuardDeathTest, AStuckTeardownEndsTheProcessWithTheRunsStatus) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        auto log = std::make_shared<spdlog::logger>("teardown", std::make_shared<spdlog::sinks::stderr_sink_st>());
        tandem::app::TeardownGuard guard(3, *log, 0.2);
        std::this_thread::sleep_for(std::chrono::seconds(30));  // a teardown that never ends
      },
      testing::ExitedWithCode(3), "the DDS teardown did not end within 0.2 s; leaving with exit status 3");
}

}  // namespace
