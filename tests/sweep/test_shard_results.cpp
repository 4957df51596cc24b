// Shards partition the runs; results rows read back, merge, and refuse what does not join.
#include <gtest/gtest.h>

#include <vector>

#include "sweep_test_util.hpp"
#include "tandem/sweep/results.hpp"
#include "tandem/sweep/shard.hpp"

using namespace tandem::sweep;
using tandem::sweep_test::SweepDir;
namespace sweep_test = tandem::sweep_test;

TEST(Shard, EveryRunIsInExactlyOneShard) {
  for (const std::int64_t total : {0, 1, 7, 100, 1001}) {
    for (const std::int64_t n : {1, 2, 3, 8, 13}) {
      std::vector<int> owners(static_cast<std::size_t>(total), 0);
      std::int64_t sizes = 0;
      for (std::int64_t i = 1; i <= n; ++i) {
        const Shard s{i, n};
        std::int64_t mine = 0;
        for (std::int64_t r = 0; r < total; ++r)
          if (s.owns(r)) ++owners[static_cast<std::size_t>(r)], ++mine;
        EXPECT_EQ(s.size(total), mine) << i << "/" << n << " of " << total;
        sizes += mine;
      }
      EXPECT_EQ(sizes, total);
      for (std::int64_t r = 0; r < total; ++r) EXPECT_EQ(owners[static_cast<std::size_t>(r)], 1) << "run " << r << ", N = " << n;
    }
  }
}

TEST(Shard, Parse) {
  const Shard s = parse_shard("2/8");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 8);
  EXPECT_EQ(s.text(), "2/8");
  for (const char* bad : {"", "2", "0/3", "4/3", "1/0", "a/b", "1/2x", "-1/2", "1/100001"}) {
    try {
      parse_shard(bad);
      ADD_FAILURE() << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).rfind(std::string("--shard '") + bad + "'", 0), 0u) << e.what();
    }
  }
}

TEST(Results, RowsHoldShortestNumbersAndNoMetricsForFailures) {
  RunOutcome ok;
  ok.steps = 10000;
  ok.metrics.steps = 10000;
  ok.metrics.window_steps = 5001;
  ok.metrics.rms_error_m = 0.1;
  ok.metrics.max_error_m = 1.0 / 3.0;
  ok.peak_tension_n = 33.0;
  EXPECT_EQ(results_row(3, {"0.01", "ehgo"}, ok), "3,0.01,ehgo,ok,,10000,0.1,0.3333333333333333,0,0,33,0,0,\n");
  // No step in the metrics window (a run shorter than it): its RMS is empty, not 0; no tracked step at all: every
  // error is empty.
  ok.metrics.window_steps = 0;
  EXPECT_EQ(results_row(3, {"0.01", "ehgo"}, ok), "3,0.01,ehgo,ok,,10000,0.1,0.3333333333333333,,0,33,0,0,\n");
  ok.metrics.non_finite_values = 10000;
  EXPECT_EQ(results_row(3, {"0.01", "ehgo"}, ok), "3,0.01,ehgo,ok,,10000,,,,,33,0,0,\n");
  RunOutcome div;
  div.status = RunStatus::kDiverged;
  div.event_step = 2480;
  div.steps = 2481;
  div.metrics.rms_error_m = 5.5;  // never written for a failed run
  div.reason = "tracking error 1.002 m > limits.max_error_m = 1 m at step 2480 (t = 2.48 s); before it, x";
  EXPECT_EQ(results_row(4, {"0.002", "ehgo"}, div),
            "4,0.002,ehgo,diverged,2480,2481,,,,,,,,\"tracking error 1.002 m > limits.max_error_m = 1 m at step 2480 (t = "
            "2.48 s); before it, x\"\n");
  EXPECT_EQ(results_header({"a", "b"}, "rms_error_5_10_m"),
            "run,a,b,status,event_step,steps,rms_error_m,max_error_m,rms_error_5_10_m,final_error_m,peak_tension_n,"
            "peak_thrust_n,peak_tilt_rad,reason");
}

TEST(Results, CsvQuotingRoundTrips) {
  for (const std::string s : {"plain", "a,b", "say \"no\"", "", "[4, 0]", "x\ny"}) {
    const auto f = split_csv("1," + csv_field(s) + ",z");
    ASSERT_EQ(f.size(), 3u) << s;
    std::string want = s;
    for (char& c : want)
      if (c == '\n') c = ' ';
    EXPECT_EQ(f[1], want);
    EXPECT_EQ(f[2], "z");
  }
  EXPECT_THROW(split_csv("1,\"open"), std::invalid_argument);
}

namespace {

const std::string kHeader = results_header({"a"}, "rms_error_5_10_m");

std::string row(std::int64_t id, const std::string& status = "ok") {
  RunOutcome r;
  r.status = *parse_status(status);
  r.steps = id;
  r.reason = "why, " + std::to_string(id);
  return results_row(id, {std::to_string(id * 10)}, r);
}

}  // namespace

TEST(Results, ReadBackInRunOrderAndDropAPartialTail) {
  SweepDir d;
  const auto p = d.path() / "results.csv";
  sweep_test::write_file(p, kHeader + "\n" + row(2) + row(0, "diverged") + row(1) + "3,30,ok,,3");
  std::string dropped;
  const ResultsTable t = read_results(p, kHeader, true, &dropped);
  EXPECT_EQ(t.rows.size(), 3u);
  EXPECT_EQ(dropped, "an incomplete last line (line 5)");
  EXPECT_EQ(results_text(t), kHeader + "\n" + row(0, "diverged") + row(1) + row(2));
  EXPECT_THROW(read_results(p, kHeader, false), std::runtime_error);          // a merge takes complete files only
  EXPECT_THROW(read_results(p, results_header({"b"}, "rms_error_5_10_m"), true), std::runtime_error);  // another sweep
  sweep_test::write_file(p, kHeader + "\n" + row(1) + row(1));
  EXPECT_THROW(read_results(p, kHeader, true), std::runtime_error);           // a run twice
  sweep_test::write_file(p, kHeader + "\n" + "1,10,ok\n");
  EXPECT_THROW(read_results(p, kHeader, true), std::runtime_error);           // too few fields
  sweep_test::write_file(p, kHeader + "\n" + "1,10,fine,,1,,,,,,,,\n");
  EXPECT_THROW(read_results(p, kHeader, true), std::runtime_error);           // unknown status
}

TEST(Results, MergedShardsEqualTheWhole) {
  ResultsTable whole{kHeader, {}};
  std::vector<ResultsTable> parts(3, ResultsTable{kHeader, {}});
  for (std::int64_t id = 0; id < 11; ++id) {
    whole.rows[id] = row(id);
    const Shard s{id % 3 + 1, 3};
    ASSERT_TRUE(s.owns(id));
    parts[static_cast<std::size_t>(id % 3)].rows[id] = row(id);
  }
  EXPECT_EQ(results_text(merge_results(parts, 11)), results_text(whole));
  EXPECT_EQ(results_text(merge_results({parts[2], parts[0], parts[1]}, 11)), results_text(whole));  // any order
  try {
    merge_results({parts[0], parts[2]}, 11);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "4 of 11 runs missing (runs 1, 4, 7, 10)");
  }
  EXPECT_THROW(merge_results({parts[0], parts[1], parts[2], parts[1]}, 11), std::invalid_argument);  // twice
  EXPECT_THROW(merge_results(parts, 10), std::invalid_argument);  // a run beyond the sweep
  ResultsTable other = parts[1];
  other.header = results_header({"b"}, "rms_error_5_10_m");
  EXPECT_THROW(merge_results({parts[0], other, parts[2]}, 11), std::invalid_argument);
}
