#include "tandem/dds/step_ports.hpp"

#include <cstdint>
#include <string>
#include <utility>

namespace tandem::dds {

std::string StepNode::unmatched_endpoints() const {
  std::string out;
  for (const Need& need : needs_) {
    const int m = need.matched();
    if (m >= need.n) continue;
    if (!out.empty()) out += "; ";
    out += need.topic + ": " + std::to_string(m) + " of " + std::to_string(need.n) + " " + need.peers;
  }
  return out;
}

std::unique_ptr<Reader<msg::VehicleStatePubSubType>> vehicle_reader(Participant& p, const char* topic,
                                                                   core::VehicleId vehicle, const SampleLimits& lim,
                                                                   SteppingShell& shell,
                                                                   Input<core::VehicleSample>& in) {
  return std::make_unique<Reader<msg::VehicleStatePubSubType>>(
      p, topic, step_reader_qos(false), [vehicle, &lim, &shell, &in](const msg::VehicleState& m) {
        const core::VehicleSample s = from_msg(m);
        std::string why;
        const Verdict v = check_received(m, s, vehicle, lim, &why);
        shell.accept(in, v, s, why);
      });
}

std::unique_ptr<Reader<msg::CableStatePubSubType>> cable_reader(Participant& p, const SampleLimits& lim,
                                                               SteppingShell& shell, Input<core::CableSample>& in) {
  return std::make_unique<Reader<msg::CableStatePubSubType>>(
      p, kCableStateTopic, step_reader_qos(false), [&lim, &shell, &in](const msg::CableState& m) {
        core::CableSample s;
        from_msg(m, s);
        std::string why;
        const Verdict v = check(s, lim, &why);
        shell.accept(in, v, std::move(s), why);
      });
}

std::unique_ptr<Reader<msg::VehicleState3PubSubType>> vehicle3_reader(Participant& p, const char* topic,
                                                                     core::VehicleId vehicle, const SampleLimits& lim,
                                                                     SteppingShell& shell,
                                                                     Input<core::VehicleSample3>& in,
                                                                     FirstRefusal& refusal, spdlog::logger& log) {
  return std::make_unique<Reader<msg::VehicleState3PubSubType>>(
      p, topic, step_reader_qos(false), [vehicle, &lim, &shell, &in, &refusal, &log](const msg::VehicleState3& m) {
        const core::VehicleSample3 s = from_msg(m);
        std::string why;
        const Verdict v = check_received(m, s, vehicle, lim, &why);
        refusal.note(v, why, log);
        shell.accept(in, v, s, why);
      });
}

std::unique_ptr<Reader<msg::CableState3PubSubType>> cable3_reader(Participant& p, const SampleLimits& lim,
                                                                 SteppingShell& shell, Input<core::CableSample3>& in,
                                                                 FirstRefusal& refusal, spdlog::logger& log) {
  return std::make_unique<Reader<msg::CableState3PubSubType>>(
      p, kCableState3Topic, step_reader_qos(false), [&lim, &shell, &in, &refusal, &log](const msg::CableState3& m) {
        core::CableSample3 s;
        from_msg(m, s);
        std::string why;
        const Verdict v = check(s, lim, &why);
        refusal.note(v, why, log);
        shell.accept(in, v, std::move(s), why);
      });
}

}  // namespace tandem::dds
