// tandem-barrier: the bare two-hop lockstep step barrier, with the transport, QoS, sample types, resend
// protocol and in-callback stepping (StepGate) of the distributed lockstep run, and no physics. Measures what the
// exchange itself allows, so that the lockstep run's overhead over the transport can be read in one run.
//
//   tandem-barrier --role replier|base|tool|recorder --steps N --domain D [--no-recorder] [--nodes K]
//                  [--rt-priority N]   (SCHED_FIFO of the stepping roles, default 20 as the nodes; 0 = off)
//                  [--dds-profile FILE] (a deploy/dds profile, as the nodes' option: e.g. unicast across hosts;
//                                        default $TANDEM_DDS_PROFILE, else shared memory only)
//                  [--security-dir DIR] (DDS-Security with the material of deploy/security/make_security.sh DIR,
//                                        as the nodes' option; the role's identity is that of the node it
//                                        stands for: base_uav, tool_uav, cable_sim (replier), ground_station
//                                        (recorder), so the same permissions apply)
//
// Run one process per role (tests/benchmarks/run_distributed.sh does). base and tool publish
// VehicleState k; the replier answers CableState k (carrying K node positions, as the cable sim) once it
// holds both; base and tool go on to k+1 once they hold CableState k and the other's state k. The recorder
// (a RELIABLE reader of both step topics, as the ground station) counts samples. The replier prints
// "barrier: N steps in S s = R steps/s".
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <iostream>
#include <mutex>
#include <pthread.h>
#include <sched.h>
#include <string>
#include <vector>

#include "tandem/dds/convert.hpp"
#include "tandem/dds/lockstep.hpp"
#include "tandem/dds/participant.hpp"

namespace {

namespace td = tandem::dds;
namespace core = tandem::core;
namespace msg = tandem::msg;
using Clock = std::chrono::steady_clock;

struct Args {
  std::string role;
  long long steps{10000};
  int domain{90};
  bool recorder{true};
  int nodes{11};
  int rt_priority{20};  // as the nodes (tandem/app/process.hpp raise_thread_priority); the recorder stays normal
  std::string dds_profile;
  std::string security_dir;
};

// The node a barrier role stands for, by its security role name (tandem/dds/node.hpp security_role()).
const char* security_role_of(const std::string& role) {
  if (role == "base") return "base_uav";
  if (role == "tool") return "tool_uav";
  if (role == "replier") return "cable_sim";
  return "ground_station";  // recorder
}

int usage(const std::string& why) {
  std::cerr << "tandem-barrier: " << why
            << "\nusage: tandem-barrier --role replier|base|tool|recorder --steps N --domain D [--no-recorder] [--nodes K]\n"
               "                      [--rt-priority N] [--dds-profile FILE] [--security-dir DIR]\n";
  return 2;
}

bool wait_matched(const std::function<bool()>& ok, double timeout_s) {
  const auto end = Clock::now() + std::chrono::duration<double>(timeout_s);
  std::mutex m;
  std::condition_variable cv;
  std::unique_lock<std::mutex> lk(m);
  while (!ok()) {
    if (Clock::now() > end) return false;
    cv.wait_for(lk, std::chrono::milliseconds(5));  // polling the matched counters (no event to wait on)
  }
  return true;
}

int run(const Args& a) {
  td::ParticipantConfig cfg;
  cfg.name = "tandem-barrier-" + a.role;
  cfg.domain = a.domain;
  cfg.profile_file = td::resolve_profile_file(a.dds_profile);
  if (!a.security_dir.empty()) {
    cfg.security_dir = a.security_dir;
    cfg.security_role = security_role_of(a.role);
  }
  td::Participant p(cfg);
  std::mutex mu;
  std::condition_variable cv;
  const td::BarrierTiming timing{std::chrono::duration<double>(0.002), std::chrono::duration<double>(5.0)};

  if (a.role == "recorder") {
    long long n_vehicle = 0, n_cable = 0;
    std::vector<bool> got(static_cast<std::size_t>(a.steps), false);  // cable steps held (resends arrive twice)
    auto count_vehicle = [&](const msg::VehicleState&) {
      std::lock_guard<std::mutex> lk(mu);
      ++n_vehicle;
    };
    td::Reader<msg::VehicleStatePubSubType> rv(p, td::kVehicleStateBaseTopic, td::step_reader_qos(true), count_vehicle);
    td::Reader<msg::VehicleStatePubSubType> rv2(p, td::kVehicleStateToolTopic, td::step_reader_qos(true), count_vehicle);
    td::Reader<msg::CableStatePubSubType> rc(p, td::kCableStateTopic, td::step_reader_qos(true),
                                              [&](const msg::CableState& m) {
                                                std::lock_guard<std::mutex> lk(mu);
                                                if (m.step() < 0 || m.step() >= a.steps || got[m.step()]) return;
                                                got[m.step()] = true;
                                                if (++n_cable >= a.steps) cv.notify_all();
                                              });
    // Until every cable sample is in, or the replier has left: the barrier has no recorder window (the nodes'
    // flow control), so a recorder short of CPU falls behind and the writers' KEEP_LAST histories drop what it
    // has not repaired yet; what is missing then never comes, and is reported instead of waited for.
    bool matched_once = false;
    const auto give_up = Clock::now() + std::chrono::seconds(120);
    std::unique_lock<std::mutex> lk(mu);
    while (n_cable < a.steps && Clock::now() < give_up) {
      if (rc.matched() > 0) matched_once = true;
      else if (matched_once) break;
      cv.wait_for(lk, std::chrono::milliseconds(50));  // polling the matched counter (no event to wait on)
    }
    std::printf("recorder: %lld vehicle samples, %lld cable steps of %lld%s\n", n_vehicle, n_cable, a.steps,
                n_cable >= a.steps ? "" : " (incomplete: the replier left before the recorder had them all)");
    return n_cable >= a.steps ? 0 : 1;
  }

  td::Writer<msg::VehicleStatePubSubType>* wv_raw = nullptr;
  td::Writer<msg::CableStatePubSubType>* wc_raw = nullptr;
  std::unique_ptr<td::Writer<msg::VehicleStatePubSubType>> wv;
  std::unique_ptr<td::Writer<msg::CableStatePubSubType>> wc;

  const bool replier = a.role == "replier";
  const core::VehicleId self = a.role == "base" ? core::VehicleId::kBase : core::VehicleId::kTool;

  td::StepRing<core::VehicleSample> in_base, in_tool, out_vehicle;
  td::StepRing<core::CableSample> in_cable, out_cable;
  std::int64_t k = 0;
  std::uint64_t resends = 0;

  auto ready_locked = [&] {
    if (replier) return in_base.has(k) && in_tool.has(k);
    return in_cable.has(k) && (self == core::VehicleId::kBase || in_base.has(k));
  };
  // As the nodes (tandem/dds/lockstep.hpp): the callback that completes a step's inputs runs the step.
  td::StepGate gate;
  std::function<void(std::unique_lock<std::mutex>&)> step;  // set below, before the gate opens
  auto on_vehicle = [&](const msg::VehicleState& m) {
    const core::VehicleSample s = td::from_msg(m);
    std::unique_lock<std::mutex> lk(mu);
    if (!replier && s.vehicle == self) return;
    auto& ring = s.vehicle == core::VehicleId::kBase ? in_base : in_tool;
    // Stale samples are resends of steps already used.
    if (ring.put(s) == td::PutResult::kNew) gate.run_ready(lk, cv, ready_locked, step);
  };
  auto on_cable = [&](const msg::CableState& m) {
    core::CableSample s;
    td::from_msg(m, s);
    std::unique_lock<std::mutex> lk(mu);
    if (in_cable.put(s) == td::PutResult::kNew) gate.run_ready(lk, cv, ready_locked, step);
  };
  // As the kinematic (paper) base: the base does not read the tool's state.
  // One topic per vehicle, as the nodes: the replier reads both, the tool the base's.
  std::unique_ptr<td::Reader<msg::VehicleStatePubSubType>> rv, rv2;
  if (a.role != "base")
    rv = std::make_unique<td::Reader<msg::VehicleStatePubSubType>>(p, td::kVehicleStateBaseTopic, td::step_reader_qos(false),
                                                                  on_vehicle);
  if (replier)
    rv2 = std::make_unique<td::Reader<msg::VehicleStatePubSubType>>(p, td::kVehicleStateToolTopic, td::step_reader_qos(false),
                                                                   on_vehicle);
  std::unique_ptr<td::Reader<msg::CableStatePubSubType>> rc;
  if (replier) {
    wc = std::make_unique<td::Writer<msg::CableStatePubSubType>>(p, td::kCableStateTopic, td::step_writer_qos());
    wc_raw = wc.get();
  } else {
    wv = std::make_unique<td::Writer<msg::VehicleStatePubSubType>>(
        p, self == core::VehicleId::kBase ? td::kVehicleStateBaseTopic : td::kVehicleStateToolTopic, td::step_writer_qos());
    wv_raw = wv.get();
    rc = std::make_unique<td::Reader<msg::CableStatePubSubType>>(p, td::kCableStateTopic, td::step_reader_qos(false),
                                                                  on_cable);
  }
  // Matched: replier's writer <- base, tool (+ recorder); base's writer <- replier, tool (+ rec); tool's
  // writer <- replier, itself (+ rec).
  const int rec = a.recorder ? 1 : 0;
  const int vehicle_readers = (self == core::VehicleId::kBase ? 2 : 1) + rec;  // base's: replier, tool; tool's: replier
  const bool matched =
      replier ? wait_matched([&] { return wc_raw->matched() >= 2 + rec && rv->matched() >= 1 && rv2->matched() >= 1; }, 30)
              : wait_matched([&] { return wv_raw->matched() >= vehicle_readers && rc->matched() >= 1 &&
                                          (self == core::VehicleId::kBase || rv->matched() >= 1); }, 30);
  if (!matched) {
    std::fprintf(stderr, "%s: peers not matched within 30 s\n", cfg.name.c_str());
    return 1;
  }

  msg::VehicleState mv, mv_resend;  // the stepping thread's, the resending thread's
  msg::CableState mc, mc_resend;
  auto publish_vehicle = [&](const core::VehicleSample& s, msg::VehicleState& m) {
    td::to_msg(s, m);
    wv_raw->write(m);
  };
  auto publish_cable = [&](const core::CableSample& s, msg::CableState& m) {
    td::to_msg(s, m);
    wc_raw->write(m);
  };
  std::vector<core::VehicleSample> publish_later;
  std::vector<core::CableSample> publish_later_c;
  auto resend_latest = [&] {
    std::optional<core::VehicleSample> v;
    std::optional<core::CableSample> c;
    {
      std::lock_guard<std::mutex> lk(mu);
      if (replier) {
        if (const auto* x = out_cable.find(k - 2)) publish_later_c.push_back(*x);
        if (const auto* x = out_cable.find(k - 1)) c = *x;
      } else {
        if (const auto* x = out_vehicle.find(k - 1)) publish_later.push_back(*x);
        if (const auto* x = out_vehicle.find(k)) v = *x;
      }
    }
    for (const auto& x : publish_later) publish_vehicle(x, mv_resend);
    for (const auto& x : publish_later_c) publish_cable(x, mc_resend);
    publish_later.clear();
    publish_later_c.clear();
    if (v) publish_vehicle(*v, mv_resend);
    if (c) publish_cable(*c, mc_resend);
    ++resends;
  };
  auto never = [] { return false; };

  core::VehicleSample own;
  own.vehicle = self;
  own.p_m = core::Vec2(self == core::VehicleId::kBase ? 0.0 : 5.0, 0.0);
  core::CableSample cable;
  cable.nodes_m.assign(static_cast<std::size_t>(a.nodes), core::Vec2(1.0, -1.0));

  const auto t0 = Clock::now();
  std::unique_lock<std::mutex> lk(mu);
  if (!replier) {
    out_vehicle.keep(own);
    lk.unlock();
    publish_vehicle(own, mv);
    lk.lock();
  }
  step = [&](std::unique_lock<std::mutex>& l) {
    if (replier) {
      cable.step = k;
      cable.t_s = static_cast<double>(k) * 0.001;
      cable.force_on_tool_n = in_tool.find(k)->p_m;
      out_cable.keep(cable);
      in_base.set_floor(k + 1);
      in_tool.set_floor(k + 1);
      if (++k >= a.steps) gate.close();
      l.unlock();
      publish_cable(cable, mc);
      l.lock();
    } else {
      own.p_m += core::Vec2(1e-6, 0.0);
      in_cable.set_floor(k + 1);
      in_base.set_floor(k + 1);
      if (++k >= a.steps) {
        gate.close();
        return;
      }
      own.step = k;
      own.t_s = static_cast<double>(k) * 0.001;
      out_vehicle.keep(own);
      l.unlock();
      publish_vehicle(own, mv);
      l.lock();
    }
  };
  const auto st = td::drive_lockstep(
      lk, cv, timing, gate, [&] { return k; }, [&] { return k >= a.steps; }, ready_locked, step, never, resend_latest);
  if (st != td::WaitStatus::kReady) {
    std::fprintf(stderr, "%s: no progress at step %lld\n", cfg.name.c_str(), static_cast<long long>(k));
    return 1;
  }
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  const std::uint64_t resends_run = resends;
  // Linger a little to answer a peer that lost the last exchange, then leave.
  const td::BarrierTiming linger{std::chrono::duration<double>(0.02), std::chrono::duration<double>(0.3)};
  td::wait_step(lk, cv, linger, never, never, resend_latest);
  lk.unlock();
  if (replier) {
    std::printf("barrier: %lld steps in %.3f s = %.0f steps/s (resends %llu)\n", a.steps, wall,
                static_cast<double>(a.steps) / wall, static_cast<unsigned long long>(resends_run));
  } else if (resends_run > 0) {
    std::printf("%s: resends %llu\n", cfg.name.c_str(), static_cast<unsigned long long>(resends_run));
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    auto next = [&]() -> std::string { return i + 1 < argc ? argv[++i] : ""; };
    if (s == "--role") a.role = next();
    else if (s == "--steps") a.steps = std::atoll(next().c_str());
    else if (s == "--domain") a.domain = std::atoi(next().c_str());
    else if (s == "--nodes") a.nodes = std::atoi(next().c_str());
    else if (s == "--no-recorder") a.recorder = false;
    else if (s == "--rt-priority") a.rt_priority = std::atoi(next().c_str());
    else if (s == "--dds-profile") a.dds_profile = next();
    else if (s == "--security-dir") a.security_dir = next();
    else if (s == "--help" || s == "-h") return usage("help") == 2 ? 0 : 0;
    else return usage("unknown option '" + s + "'");
  }
  if (a.role != "replier" && a.role != "base" && a.role != "tool" && a.role != "recorder") return usage("bad --role");
  if (a.steps < 1) return usage("--steps must be >= 1");
  if (a.role != "recorder" && a.rt_priority > 0) {
    sched_param sp{};
    sp.sched_priority = a.rt_priority;
    if (pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) != 0) std::fprintf(stderr, "tandem-barrier: no SCHED_FIFO\n");
  }
  try {
    return run(a);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tandem-barrier: %s\n", e.what());
    return 1;
  }
}
