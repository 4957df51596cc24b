// The stepping shell (tandem/dds/stepping_shell.hpp) on an in-memory transport: three shells wired like the
// participants (two vehicles and the cable as the replier), each subscription delivered by its own thread as a
// DDS reader's listener would be, so that steps run on whichever thread completes them. No Fast DDS participant
// exists here; these tests run under ThreadSanitizer too (label shell). The participants' own steps on the same
// bus, both dimensions, against the in-process runner: test_stepping_steps.cpp.
#include <gtest/gtest.h>

#include <condition_variable>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include <spdlog/spdlog.h>

#include "memory_bus.hpp"
#include "tandem/dds/stepping_shell.hpp"

namespace td = tandem::dds;
namespace tc = tandem::core;

namespace {

using namespace tandem_test;  // the in-memory transport (memory_bus.hpp)

// ---- three processes with the participants' topology and a simple, exactly reproducible physics ----

// Vehicle i: x_{k+1} = 0.5 x_k + 0.25 f_k + 0.125 y_k, with f_k the cable's force on it and y_k the other
// vehicle's position (the tool reads the base; the base, when it reads the tool, likewise).
tc::Vec2 vehicle_next(const tc::Vec2& x, const tc::Vec2& f, const tc::Vec2& y) { return 0.5 * x + 0.25 * f + 0.125 * y; }
// The cable: f_base = (tool - base) / 3, f_tool = -f_base + (0, -1).
tc::CableSample cable_of(const tc::VehicleSample& b, const tc::VehicleSample& t, std::int64_t k) {
  tc::CableSample c;
  c.step = k;
  c.force_on_base_n = (t.p_m - b.p_m) / 3.0;
  c.force_on_tool_n = -c.force_on_base_n + tc::Vec2(0.0, -1.0);
  return c;
}

struct Bus {
  Topic<tc::VehicleSample> base_state, tool_state;
  Topic<tc::CableSample> cable_state;
  void close() {
    base_state.close();
    tool_state.close();
    cable_state.close();
  }
};

td::ShellConfig lockstep_config(td::Role role, std::int64_t steps) {
  td::ShellConfig c;
  c.role = role;
  c.mode = td::Mode::kLockstep;
  c.steps = steps;
  c.period_s = 0.001;
  c.peer_timeout_s = 5.0;
  c.resend_interval_s = 0.002;
  c.flow_controlled = role != td::Role::kCable;
  return c;
}

class Vehicle final : public td::StepProcess {
 public:
  Vehicle(const td::ShellConfig& cfg, td::NodeSync& sync, spdlog::logger& log, tc::VehicleId id, bool reads_other,
          Topic<tc::VehicleSample>& out_topic, tc::Vec2 x0)
      : shell(cfg, sync, log), id_(id), out_topic_(out_topic),
        cable(shell.add_input<tc::CableSample>({.name = "CableState", .from = td::Role::kCable, .on_stale = td::OnStale::kEstimate})),
        other(reads_other ? &shell.add_input<tc::VehicleSample>({.name = "VehicleState", .from = td::Role::kBase}) : nullptr),
        out_(shell.mutex()) {
    state_.vehicle = id;
    state_.p_m = x0;
  }
  std::string unmatched_endpoints() const override { return ""; }
  void open_step(std::int64_t) override {
    out_.keep(state_);
    out_topic_.publish(state_);
  }
  std::string step(std::int64_t k) override {
    const tc::Vec2 f = id_ == tc::VehicleId::kBase ? cable.sample().force_on_base_n : cable.sample().force_on_tool_n;
    const tc::Vec2 y = other ? other->sample().p_m : tc::Vec2::Zero();
    used_estimate += cable.on_estimate() ? 1 : 0;
    state_.p_m = vehicle_next(state_.p_m, f, y);
    state_.step = k + 1;
    trajectory.push_back(state_.p_m);
    return "";
  }
  void resend_latest() override {
    for (const auto& s : shell.resends(out_, {-1, 0})) out_topic_.publish(s);
  }

  td::SteppingShell shell;
  std::vector<tc::Vec2> trajectory;  // x_1 ... x_n
  int used_estimate{0};

 private:
  tc::VehicleId id_;
  Topic<tc::VehicleSample>& out_topic_;
  tc::VehicleSample state_;

 public:
  td::Input<tc::CableSample>& cable;
  td::Input<tc::VehicleSample>* other;

 private:
  td::Output<tc::VehicleSample> out_;
};

class Cable final : public td::StepProcess {
 public:
  Cable(const td::ShellConfig& cfg, td::NodeSync& sync, spdlog::logger& log, Topic<tc::CableSample>& out_topic)
      : shell(cfg, sync, log), out_topic_(out_topic),
        base(shell.add_input<tc::VehicleSample>({.name = "VehicleState from the base", .from = td::Role::kBase})),
        tool(shell.add_input<tc::VehicleSample>({.name = "VehicleState from the tool", .from = td::Role::kTool})), out_(shell.mutex()) {}
  std::string unmatched_endpoints() const override { return ""; }
  std::string step(std::int64_t k) override {
    result_ = cable_of(base.sample(), tool.sample(), k);
    if (fail_at == k) result_.status = tc::CableStatus::kTaut;
    out_.keep(result_);
    return result_.status == tc::CableStatus::kOk ? "" : "cable failed at step " + std::to_string(k);
  }
  void close_step(std::int64_t) override { out_topic_.publish(result_); }
  void resend_latest() override {
    for (const auto& s : shell.resends(out_, {-2, -1})) out_topic_.publish(s);
  }

  td::SteppingShell shell;
  std::int64_t fail_at{-1};

 private:
  Topic<tc::CableSample>& out_topic_;
  tc::CableSample result_;

 public:
  td::Input<tc::VehicleSample>& base;
  td::Input<tc::VehicleSample>& tool;

 private:
  td::Output<tc::CableSample, 4> out_;
};

/// The recurrence computed directly, in one thread: the reference the distributed run must equal bit for bit.
void reference(std::int64_t n, tc::Vec2 b, tc::Vec2 t, std::vector<tc::Vec2>& bs, std::vector<tc::Vec2>& ts) {
  tc::VehicleSample sb, st;
  for (std::int64_t k = 0; k < n; ++k) {
    sb.p_m = b;
    st.p_m = t;
    const tc::CableSample c = cable_of(sb, st, k);
    const tc::Vec2 b1 = vehicle_next(b, c.force_on_base_n, tc::Vec2::Zero());
    const tc::Vec2 t1 = vehicle_next(t, c.force_on_tool_n, b);
    b = b1;
    t = t1;
    bs.push_back(b);
    ts.push_back(t);
  }
}

/// The three shells of one run, wired on `bus` (loss: per delivery).
struct Team {
  td::NodeSync base_sync, tool_sync, cable_sync;
  std::shared_ptr<spdlog::logger> log = quiet_logger("shell-test");
  Bus bus;
  Vehicle base, tool;
  Cable cable;
  Finishers finishers{.expected = 3};
  MemoryLink base_link{1 << 30, &finishers}, tool_link{1 << 30, &finishers}, cable_link{1 << 30, &finishers};
  int base_rc{-1}, tool_rc{-1}, cable_rc{-1};

  Team(std::int64_t n, double loss, td::Mode mode = td::Mode::kLockstep)
      : base(with_mode(lockstep_config(td::Role::kBase, n), mode), base_sync, *log, tc::VehicleId::kBase, false,
             bus.base_state, tc::Vec2(0.0, 10.0)),
        tool(with_mode(lockstep_config(td::Role::kTool, n), mode), tool_sync, *log, tc::VehicleId::kTool, true,
             bus.tool_state, tc::Vec2(5.0, 0.0)),
        cable(with_mode(lockstep_config(td::Role::kCable, n), mode), cable_sync, *log, bus.cable_state) {
    unsigned seed = 11;
    bus.base_state.subscribe([this](const tc::VehicleSample& s) { cable.shell.accept(cable.base, td::Verdict::kOk, s); }, loss, seed++);
    bus.tool_state.subscribe([this](const tc::VehicleSample& s) { cable.shell.accept(cable.tool, td::Verdict::kOk, s); }, loss, seed++);
    bus.base_state.subscribe([this](const tc::VehicleSample& s) { tool.shell.accept(*tool.other, td::Verdict::kOk, s); }, loss, seed++);
    bus.cable_state.subscribe([this](const tc::CableSample& s) { base.shell.accept(base.cable, td::Verdict::kOk, s); }, loss, seed++);
    bus.cable_state.subscribe([this](const tc::CableSample& s) { tool.shell.accept(tool.cable, td::Verdict::kOk, s); }, loss, seed++);
  }
  static td::ShellConfig with_mode(td::ShellConfig c, td::Mode m) {
    c.mode = m;
    c.stale_after_s = 10.0;  // real time: no stream counts as stopped however late a thread runs on a loaded machine
    return c;
  }
  void run() {
    std::thread tb([this] { base_rc = base.shell.run(base_link, base); });
    std::thread tt([this] { tool_rc = tool.shell.run(tool_link, tool); });
    std::thread tcab([this] { cable_rc = cable.shell.run(cable_link, cable); });
    tb.join();
    tt.join();
    tcab.join();
    bus.close();
  }
};

TEST(SteppingShell, LockstepOnThreadsEqualsTheDirectComputationBitForBit) {
  constexpr std::int64_t n = 3000;
  Team team(n, 0.0);
  team.run();
  ASSERT_EQ(team.base_rc, 0) << team.base_link.finished_message;
  ASSERT_EQ(team.tool_rc, 0) << team.tool_link.finished_message;
  ASSERT_EQ(team.cable_rc, 0) << team.cable_link.finished_message;
  std::vector<tc::Vec2> bs, ts;
  reference(n, tc::Vec2(0.0, 10.0), tc::Vec2(5.0, 0.0), bs, ts);
  ASSERT_EQ(team.base.trajectory.size(), static_cast<std::size_t>(n));
  ASSERT_EQ(team.tool.trajectory.size(), static_cast<std::size_t>(n));
  for (std::int64_t k = 0; k < n; ++k) {
    ASSERT_EQ(team.base.trajectory[k].x(), bs[k].x()) << k;  // exact: same operations in the same order
    ASSERT_EQ(team.base.trajectory[k].y(), bs[k].y()) << k;
    ASSERT_EQ(team.tool.trajectory[k].x(), ts[k].x()) << k;
    ASSERT_EQ(team.tool.trajectory[k].y(), ts[k].y()) << k;
  }
  EXPECT_EQ(team.tool_link.finished_stats.steps, n);
  EXPECT_EQ(team.cable_link.finished_stats.steps, n);
  EXPECT_EQ(team.tool_link.finished_stats.dropped, 0u);
  EXPECT_EQ(team.tool.used_estimate, 0);
}

TEST(SteppingShell, LockstepUnderLossRecoversByResendsAndStaysExact) {
  constexpr std::int64_t n = 1500;
  Team team(n, 0.05);
  team.run();
  ASSERT_EQ(team.base_rc, 0) << team.base_link.finished_message;
  ASSERT_EQ(team.tool_rc, 0) << team.tool_link.finished_message;
  ASSERT_EQ(team.cable_rc, 0) << team.cable_link.finished_message;
  std::vector<tc::Vec2> bs, ts;
  reference(n, tc::Vec2(0.0, 10.0), tc::Vec2(5.0, 0.0), bs, ts);
  for (std::int64_t k = 0; k < n; ++k) {
    ASSERT_EQ(team.tool.trajectory[k].x(), ts[k].x()) << k;
    ASSERT_EQ(team.tool.trajectory[k].y(), ts[k].y()) << k;
    ASSERT_EQ(team.base.trajectory[k].y(), bs[k].y()) << k;
  }
  const std::uint64_t lost = team.bus.base_state.lost() + team.bus.tool_state.lost() + team.bus.cable_state.lost();
  EXPECT_GT(lost, 0u);
  const std::uint64_t resends = team.base_link.finished_stats.resends + team.tool_link.finished_stats.resends +
                                team.cable_link.finished_stats.resends;
  EXPECT_GT(resends, 0u);
  // A resend of a step already used is ignored as stale (not as a duplicate of a held one), and is no drop.
  EXPECT_EQ(team.tool_link.finished_stats.dropped, 0u);
  EXPECT_EQ(team.cable_link.finished_stats.dropped, 0u);
}

TEST(SteppingShell, AFailedCableStateEndsTheVehiclesRunAtThatStepInBothModes) {
  for (const td::Mode mode : {td::Mode::kLockstep, td::Mode::kRealtime}) {
    constexpr std::int64_t n = 400;
    Team team(n, 0.0, mode);
    team.cable.fail_at = 123;
    team.run();
    EXPECT_EQ(team.cable_rc, 1) << td::to_string(mode);
    EXPECT_EQ(team.cable_link.finished_message, "cable failed at step 123") << td::to_string(mode);
    EXPECT_EQ(team.tool_rc, 1) << td::to_string(mode);
    EXPECT_EQ(team.base_rc, 1) << td::to_string(mode);
    if (mode == td::Mode::kLockstep) {
      EXPECT_EQ(team.tool_link.finished_message, "cable: taut at step 123");
      EXPECT_EQ(team.base_link.finished_message, "cable: taut at step 123");
      EXPECT_EQ(team.tool_link.finished_stats.steps, 124);
    } else {
      // Real time: at the tick that first uses CableState 123 (the latest then; the three clocks start apart).
      for (const MemoryLink* l : {&team.tool_link, &team.base_link}) {
        EXPECT_EQ(l->finished_message.rfind("cable: taut at step ", 0), 0u) << l->finished_message;
        EXPECT_LT(l->finished_stats.steps, n) << l->finished_message;
      }
    }
  }
}

// ---- one shell, driven from the test ----

struct Single final : td::StepProcess {
  explicit Single(td::ShellConfig cfg, spdlog::logger& log)
      : shell(cfg, sync, log), a(shell.add_input<tc::VehicleSample>({.name = "A from the base", .from = td::Role::kBase})),
        b(shell.add_input<tc::CableSample>({.name = "B from the cable", .from = td::Role::kCable, .on_stale = td::OnStale::kEstimate})) {}
  std::string unmatched_endpoints() const override { return ""; }
  std::string step(std::int64_t k) override {
    std::lock_guard<std::mutex> lk(mu);
    steps_run.push_back(k);
    estimated.push_back(b.on_estimate());
    return "";
  }
  // After the shell's bookkeeping of step k (its rings' floors are past k).
  void close_step(std::int64_t) override {
    {
      std::lock_guard<std::mutex> lk(mu);
      ++steps_closed;
    }
    cv.notify_all();
  }
  void resend_latest() override {}
  /// Waits (bounded) until the shell has finished n steps.
  bool wait_steps(std::size_t n) {
    std::unique_lock<std::mutex> lk(mu);
    return cv.wait_for(lk, std::chrono::seconds(10), [&] { return steps_closed >= n; });
  }
  std::size_t steps_closed{0};
  std::mutex mu;
  std::condition_variable cv;
  td::NodeSync sync;
  td::SteppingShell shell;
  td::Input<tc::VehicleSample>& a;
  td::Input<tc::CableSample>& b;
  std::vector<std::int64_t> steps_run;
  std::vector<bool> estimated;
};

tc::VehicleSample vs(std::int64_t k) {
  tc::VehicleSample s;
  s.step = k;
  return s;
}
tc::CableSample cs(std::int64_t k) {
  tc::CableSample s;
  s.step = k;
  return s;
}

TEST(SteppingShell, LockstepCountsDuplicatesStaleAndAheadSeparately) {
  auto log = quiet_logger("single");
  td::ShellConfig cfg = lockstep_config(td::Role::kCable, 3);
  Single p(cfg, *log);
  MemoryLink link;
  std::thread runner([&] { p.shell.run(link, p); });
  // Step 0 needs A0 and B0; A0 twice is a duplicate; B99 is beyond the ring; after step 0, A0 again is stale, and
  // a non-finite B0 is counted (a refusal of a step already run does not end the run: LockstepRefusalEndsTheRun).
  p.shell.accept(p.a, td::Verdict::kOk, vs(0));
  p.shell.accept(p.a, td::Verdict::kOk, vs(0));
  p.shell.accept(p.b, td::Verdict::kOk, cs(99));
  p.shell.accept(p.b, td::Verdict::kOk, cs(0));  // completes step 0 (on this thread once the shell runs)
  ASSERT_TRUE(p.wait_steps(1));
  p.shell.accept(p.a, td::Verdict::kOk, vs(0));
  p.shell.accept(p.b, td::Verdict::kNonFinite, cs(0));
  for (std::int64_t k = 1; k < 3; ++k) {
    p.shell.accept(p.a, td::Verdict::kOk, vs(k));
    p.shell.accept(p.b, td::Verdict::kOk, cs(k));
  }
  runner.join();
  EXPECT_TRUE(link.finished_ok) << link.finished_message;
  EXPECT_EQ(p.steps_run, (std::vector<std::int64_t>{0, 1, 2}));
  EXPECT_EQ(p.shell.drops().duplicate, 1u);
  EXPECT_EQ(p.shell.drops().stale, 1u);
  EXPECT_EQ(p.shell.drops().ahead, 1u);
  EXPECT_EQ(p.shell.drops().non_finite, 1u);
  EXPECT_EQ(link.finished_stats.dropped, 2u);  // the non-finite and the one ahead; duplicates and stale are ignored
  EXPECT_EQ(link.finished_stats.stale, 1u);
  EXPECT_EQ(link.finished_stats.duplicates, 1u);
}

TEST(SteppingShell, LockstepRefusalEndsTheRunAtItsStepNamingIt) {
  // A refused sample of a step not yet run ends a lockstep run when the shell reaches that step (its peer resends
  // it bit for bit: no other will come), naming the input, the step and the validator's reason, not a time-out.
  auto log = quiet_logger("single");
  td::ShellConfig cfg = lockstep_config(td::Role::kCable, 10);
  cfg.peer_timeout_s = 30.0;  // a time-out would fail the test by its message, long after the refusal
  Single p(cfg, *log);
  MemoryLink link;
  std::thread runner([&] { EXPECT_EQ(p.shell.run(link, p), 1); });
  p.shell.accept(p.b, td::Verdict::kOutOfRange, cs(1), "CableState.force_on_tool_n.x = 2e+07: beyond +-1e+07");
  p.shell.accept(p.b, td::Verdict::kBadId, cs(0), "not this stream's");  // another vehicle's: counted only
  p.shell.accept(p.a, td::Verdict::kOk, vs(0));
  p.shell.accept(p.b, td::Verdict::kOk, cs(0));
  p.shell.accept(p.a, td::Verdict::kOk, vs(1));
  runner.join();
  EXPECT_EQ(p.steps_run, (std::vector<std::int64_t>{0}));
  EXPECT_FALSE(link.finished_ok);
  EXPECT_EQ(link.finished_message,
            "refused B from the cable at step 1: CableState.force_on_tool_n.x = 2e+07: beyond +-1e+07");
  EXPECT_EQ(p.shell.drops().out_of_range, 1u);
  EXPECT_EQ(p.shell.drops().bad_id, 1u);
}

TEST(SteppingShell, LockstepTimeoutNamesEveryMissingInput) {
  auto log = quiet_logger("single");
  td::ShellConfig cfg = lockstep_config(td::Role::kCable, 10);
  cfg.peer_timeout_s = 0.2;
  Single p(cfg, *log);
  MemoryLink link;
  EXPECT_EQ(p.shell.run(link, p), 1);
  EXPECT_EQ(link.finished_message, "step 0: no A from the base nor B from the cable within 0.200000 s");
}

TEST(SteppingShell, FlowControlHoldsAVehicleWithinTheRecorderWindow) {
  auto log = quiet_logger("single");
  td::ShellConfig cfg = lockstep_config(td::Role::kTool, 50);
  cfg.peer_timeout_s = 0.3;
  cfg.recorder_window_steps = 8;
  Single p(cfg, *log);
  MemoryLink link(/*recorded=*/0);
  std::thread runner([&] { p.shell.run(link, p); });
  for (std::int64_t k = 0; k < 50; ++k) {
    p.shell.accept(p.a, td::Verdict::kOk, vs(k));
    p.shell.accept(p.b, td::Verdict::kOk, cs(k));
    if (k == 12) break;  // the ring holds 16 steps: all that the window lets through is in
  }
  runner.join();
  // Advancing to step k + 1 needs k + 1 < recorded + window: steps 0..6 run, step 7 waits.
  EXPECT_EQ(p.steps_run.size(), 7u);
  EXPECT_FALSE(link.finished_ok);
  EXPECT_EQ(link.finished_message, "step 7: the ground station recorded only 0 steps within 0.300000 s");
}

TEST(SteppingShell, TheOperatorsStopEndsALockstepRunWithoutFailure) {
  auto log = quiet_logger("single");
  td::ShellConfig cfg = lockstep_config(td::Role::kCable, 1000);
  Single p(cfg, *log);
  MemoryLink link;
  std::thread runner([&] { p.shell.run(link, p); });
  p.shell.accept(p.a, td::Verdict::kOk, vs(0));
  p.shell.accept(p.b, td::Verdict::kOk, cs(0));
  ASSERT_TRUE(p.wait_steps(1));
  link.set_stop({true, "operator"});  // the shell sees it at its next wake (a resend interval at the latest)
  runner.join();
  EXPECT_TRUE(link.finished_ok) << link.finished_message;
  EXPECT_EQ(link.finished_stats.steps, 1);
}

TEST(SteppingShell, RealTimeUsesTheEstimateWhileAStreamHasStoppedAndCountsOnlyTheAgesOfWhatItUsed) {
  auto log = quiet_logger("single");
  td::ShellConfig cfg = lockstep_config(td::Role::kTool, 60);
  cfg.mode = td::Mode::kRealtime;
  cfg.period_s = 0.002;
  cfg.stale_after_s = 0.004;  // 2 steps
  Single p(cfg, *log);
  MemoryLink link;
  // Before the run: the first samples (the tick-0 wait finds them), then the run paces itself.
  p.shell.accept(p.a, td::Verdict::kOk, vs(0));
  p.shell.accept(p.b, td::Verdict::kOk, cs(0));
  EXPECT_EQ(p.shell.run(link, p), 0) << link.finished_message;
  ASSERT_EQ(p.steps_run.size(), 60u);
  // Neither stream moves past step 0: B is on the estimate from step 3 on (3 - 0 > 2 steps), A keeps its last.
  for (std::size_t k = 0; k < 60; ++k) EXPECT_EQ(p.estimated[k], k >= 3) << k;
  // Ages: A at every step, B only while it was used (steps 0..2).
  EXPECT_EQ(link.finished_stats.age_samples, 60u + 3u);
  EXPECT_DOUBLE_EQ(link.finished_stats.max_sample_age_s, 59 * 0.002);
}

TEST(SteppingShell, RealTimeNamesTheFirstInputThatNeverCame) {
  auto log = quiet_logger("single");
  td::ShellConfig cfg = lockstep_config(td::Role::kTool, 10);
  cfg.mode = td::Mode::kRealtime;
  cfg.peer_timeout_s = 0.1;
  Single p(cfg, *log);
  MemoryLink link;
  p.shell.accept(p.a, td::Verdict::kOk, vs(0));
  EXPECT_EQ(p.shell.run(link, p), 1);
  EXPECT_EQ(link.finished_message, "no B from the cable within 0.100000 s of the start");
}

}  // namespace
