// The topic manifest (tandem/dds/topics.hpp) against what else names a topic: the DDS-Security access policy
// (deploy/security/policy.conf, every grant per role, both ways), the live channels (io::live::channels() and
// space_channels(): the channel and schema each row names, and every tandem.* step channel named by a row), the
// schema files, the ground station's stream names and the roles' spelling.
#include <fnmatch.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tandem/dds/participant.hpp"
#include "tandem/dds/run_types.hpp"
#include "tandem/dds/topics.hpp"
#include "tandem/ground_station/step_assembly.hpp"
#include "tandem/io/live_channels.hpp"

namespace td = tandem::dds;
namespace live = tandem::io::live;
namespace gs = tandem::ground_station;

namespace {

const std::filesystem::path kSource = TANDEM_SOURCE_DIR;

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string roles_text(unsigned set) {
  std::string out;
  for (std::size_t i = 0; i < td::kRoleCount; ++i) {
    if (!(set & (1u << i))) continue;
    if (!out.empty()) out += ',';
    out += td::kRoleNames[i];
  }
  return out.empty() ? "-" : out;
}

// policy.conf's role list ("*", "-", or comma-separated roles) as a RoleBit set; an unknown role is reported.
unsigned parse_roles(const std::string& field, std::vector<std::string>& errors, const std::string& where) {
  if (field == "*") return td::kAllRoles;
  if (field == "-") return 0;
  unsigned set = 0;
  std::stringstream s(field);
  std::string r;
  while (std::getline(s, r, ',')) {
    bool known = false;
    for (std::size_t i = 0; i < td::kRoleCount; ++i)
      if (r == td::kRoleNames[i]) set |= 1u << i, known = true;
    if (!known) errors.push_back(where + ": unknown role '" + r + "'");
  }
  return set;
}

/// What differs between an access policy's text (policy.conf's format) and the manifest, one line each; empty
/// when they agree. A policy line may be an fnmatch pattern (as DDS-Security's are): it grants every manifest
/// topic it matches.
std::vector<std::string> policy_mismatches(const std::string& policy) {
  std::vector<std::string> errors;
  std::vector<unsigned> granted_w(std::size(td::kTopics), 0), granted_r(std::size(td::kTopics), 0);
  std::vector<bool> listed(std::size(td::kTopics), false);
  std::stringstream in(policy);
  std::string line;
  for (int lineno = 1; std::getline(in, line); ++lineno) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::stringstream fields(line);
    std::string topic, pubs, subs, rest;
    if (!(fields >> topic)) continue;
    const std::string where = "policy.conf:" + std::to_string(lineno);
    if (!(fields >> pubs >> subs) || (fields >> rest)) {
      errors.push_back(where + ": expected 'TOPIC PUBLISHERS SUBSCRIBERS'");
      continue;
    }
    const unsigned w = parse_roles(pubs, errors, where), r = parse_roles(subs, errors, where);
    bool matched = false;
    for (std::size_t i = 0; i < std::size(td::kTopics); ++i) {
      if (fnmatch(topic.c_str(), td::kTopics[i].name, 0) != 0) continue;
      matched = listed[i] = true;
      granted_w[i] |= w;
      granted_r[i] |= r;
    }
    if (!matched) errors.push_back(where + ": grants topic " + topic + ", which the manifest (topics.hpp) does not have");
  }
  for (std::size_t i = 0; i < std::size(td::kTopics); ++i) {
    const td::TopicSpec& t = td::kTopics[i];
    if (!listed[i]) {
      errors.push_back(std::string("topic ") + t.name + " of the manifest is not in policy.conf");
      continue;
    }
    if (granted_w[i] != t.writers)
      errors.push_back(std::string("topic ") + t.name + ": policy.conf lets " + roles_text(granted_w[i]) +
                       " publish, the manifest " + roles_text(t.writers));
    if (granted_r[i] != t.readers)
      errors.push_back(std::string("topic ") + t.name + ": policy.conf lets " + roles_text(granted_r[i]) +
                       " subscribe, the manifest " + roles_text(t.readers));
  }
  return errors;
}

std::string joined(const std::vector<std::string>& v) {
  std::string out;
  for (const std::string& s : v) out += s + "\n";
  return out;
}

const std::string kPolicyPath = (kSource / "deploy/security/policy.conf").string();

}  // namespace

TEST(TopicManifest, ThePolicyGrantsEachTopicToTheManifestsRolesOnly) {
  const std::string policy = read_text(kPolicyPath);
  ASSERT_FALSE(policy.empty()) << kPolicyPath;
  const std::vector<std::string> errors = policy_mismatches(policy);
  EXPECT_TRUE(errors.empty()) << joined(errors);
}

// The check itself fails on each kind of drift (so a green run above means agreement, not a blind parser).
TEST(TopicManifest, TheCheckNamesAnExtraTopicAMissingOneAndAWrongRole) {
  const std::string policy = read_text(kPolicyPath);
  ASSERT_NE(policy.find("tandem/base_telemetry3 "), std::string::npos);

  std::vector<std::string> e = policy_mismatches(policy + "tandem/secret_topic  tool_uav  ground_station\n");
  ASSERT_EQ(e.size(), 1u) << joined(e);
  EXPECT_NE(e[0].find("grants topic tandem/secret_topic, which the manifest (topics.hpp) does not have"),
            std::string::npos) << e[0];

  std::string without = policy;
  const auto at = without.find("tandem/base_telemetry3 ");
  without.erase(at, without.find('\n', at) + 1 - at);
  e = policy_mismatches(without);
  ASSERT_EQ(e.size(), 1u) << joined(e);
  EXPECT_EQ(e[0], "topic tandem/base_telemetry3 of the manifest is not in policy.conf");

  e = policy_mismatches(policy + "tandem/cable_state  -  tool_uav,cable_sim\n");  // a second grant adds rights
  ASSERT_EQ(e.size(), 1u) << joined(e);
  EXPECT_EQ(e[0], "topic tandem/cable_state: policy.conf lets base_uav,tool_uav,cable_sim,ground_station subscribe, "
                  "the manifest base_uav,tool_uav,ground_station");

  e = policy_mismatches(policy + "tandem/vehicle_state/*  ground_station  -\n");  // a pattern grants what it matches
  ASSERT_EQ(e.size(), 2u) << joined(e);
  EXPECT_EQ(e[0], "topic tandem/vehicle_state/base_uav: policy.conf lets base_uav,ground_station publish, the "
                  "manifest base_uav");
}

TEST(TopicManifest, TheConstantsAndTheRunControlTopicsComeFromTheRows) {
  EXPECT_STREQ(td::kCableStateTopic, "tandem/cable_state");
  EXPECT_STREQ(td::kTrajectoryCommand3Topic, "tandem/trajectory_command3");
  EXPECT_EQ(td::kCableStateTopic, td::topic_name(td::TopicId::kCableState));  // the same pointer: no second literal
  // Each run-control row is kRunControlTopicBase/<its writer's role>, the topic node.cpp builds for that role.
  const td::Role roles[] = {td::Role::kBase, td::Role::kTool, td::Role::kCable, td::Role::kGroundStation};
  for (std::size_t i = 0; i < td::kRoleCount; ++i) {
    EXPECT_STREQ(td::security_role(roles[i]), td::kRoleNames[i]);
    const std::string name = std::string(td::kRunControlTopicBase) + "/" + td::kRoleNames[i];
    const td::TopicSpec* t = td::find_topic(name);
    ASSERT_NE(t, nullptr) << name;
    EXPECT_EQ(t->qos, td::TopicQos::kRunControl) << name;
    EXPECT_EQ(t->writers, 1u << i) << name;
    EXPECT_STREQ(t->idl_type, "RunControl");
  }
  for (const td::TopicSpec& t : td::kTopics) {
    const bool run_control = std::string_view(t.name).rfind(td::kRunControlTopicBase, 0) == 0;
    EXPECT_EQ(run_control, t.qos == td::TopicQos::kRunControl) << t.name;
  }
}

TEST(TopicManifest, EachLiveChannelARowNamesIsStreamedWithItsSchemaAndEveryStepChannelHasARow) {
  std::set<std::pair<std::string, std::string>> named;  // (channel, schema) the rows name
  for (const td::TopicSpec& t : td::kTopics) {
    if (*t.live_channel == '\0') {
      EXPECT_STREQ(t.schema, "") << t.name << ": a schema without a live channel";
      continue;
    }
    named.emplace(t.live_channel, t.schema);
    const std::string schema = t.schema;
    const bool space = schema.back() == '3';
    const std::vector<live::Channel>& cs = space ? live::space_channels() : live::channels();
    bool found = false;
    for (const live::Channel& c : cs)
      if (c.topic == t.live_channel) {
        found = true;
        EXPECT_EQ(c.schema_name, schema) << t.name << " on " << c.topic;
      }
    EXPECT_TRUE(found) << t.name << ": live channel " << t.live_channel << " is not in "
                       << (space ? "space_channels()" : "channels()");
    const std::string file = schema.substr(schema.find('.') + 1) + ".json";
    EXPECT_TRUE(std::filesystem::exists(kSource / "common/io/schemas/tandem" / file)) << t.name << ": " << file;
    // The step streams are the live ones; their IDL type is their dimension's (a 3 for a 3-D schema).
    EXPECT_EQ(t.qos, td::TopicQos::kStep) << t.name;
    EXPECT_EQ(std::string_view(t.idl_type).back() == '3', space) << t.name;
  }
  for (const auto* cs : {&live::channels(), &live::space_channels()})
    for (const live::Channel& c : *cs) {
      if (c.schema_name.rfind("tandem.", 0) != 0 || c.schema_name == "tandem.Event") continue;  // not a topic's
      EXPECT_TRUE(named.count({c.topic, c.schema_name})) << "live channel " << c.topic << " (" << c.schema_name
                                                         << ") maps no topic of the manifest";
    }
}

// The ground station names a missing stream by its IDL type and writer: the manifest's row of that stream.
TEST(TopicManifest, TheStationsStreamsAreTheRowsOfTheirTypeAndWriter) {
  auto from = [](td::TopicId id) {
    const td::TopicSpec& t = td::topic_spec(id);
    std::string who = "tandem-" + roles_text(t.writers);
    for (char& c : who) c = c == '_' ? '-' : c;
    return std::string(t.idl_type) + " from " + who;
  };
  EXPECT_EQ(gs::stream_name(gs::kBaseState), from(td::TopicId::kVehicleStateBase));
  EXPECT_EQ(gs::stream_name(gs::kToolState), from(td::TopicId::kVehicleStateTool));
  EXPECT_EQ(gs::stream_name(gs::kCableState), from(td::TopicId::kCableState));
  EXPECT_EQ(gs::stream_name(gs::kTelemetry), from(td::TopicId::kToolTelemetry));
  EXPECT_EQ(gs::stream_name(gs::kBaseState3), from(td::TopicId::kVehicleState3Base));
  EXPECT_EQ(gs::stream_name(gs::kToolState3), from(td::TopicId::kVehicleState3Tool));
  EXPECT_EQ(gs::stream_name(gs::kCableState3), from(td::TopicId::kCableState3));
  EXPECT_EQ(gs::stream_name(gs::kToolTelemetry3), from(td::TopicId::kToolTelemetry3));
  EXPECT_EQ(gs::stream_name(gs::kBaseTelemetry3), from(td::TopicId::kBaseTelemetry3));
}

TEST(TopicManifest, EachRowsTypeIsAnIdlStruct) {
  const std::string idl = read_text(kSource / "idl/tandem.idl");
  ASSERT_FALSE(idl.empty());
  for (const td::TopicSpec& t : td::kTopics)
    EXPECT_NE(idl.find("struct " + std::string(t.idl_type) + " {"), std::string::npos) << t.name << ": " << t.idl_type;
}

TEST(TopicManifest, EachRecordedTopicNamesAFileTheRecorderWrites) {
  const std::set<std::string> files = {"tool", "base", "cable"};
  for (const td::TopicSpec& t : td::kTopics) {
    if (*t.csv == '\0') continue;
    EXPECT_TRUE(files.count(t.csv)) << t.name << ": " << t.csv << ".csv";
    EXPECT_EQ(t.qos, td::TopicQos::kStep) << t.name << ": only the step streams are recorded";
  }
}

// The live page subscribes by channel name (web/page/app.js, TOPICS): each is a channel the station streams, so a
// renamed channel in the manifest and live_channels.cpp cannot leave the page subscribing to nothing.
TEST(TopicManifest, TheLivePageSubscribesToStreamedChannelsOnly) {
  const std::string app = read_text(kSource / "web/page/app.js");
  const auto at = app.find("const TOPICS = [");
  ASSERT_NE(at, std::string::npos) << "web/page/app.js: no TOPICS list";
  const std::string list = app.substr(at, app.find(']', at) - at);
  std::set<std::string> streamed;
  for (const live::Channel& c : live::channels()) streamed.insert(c.topic);
  int n = 0;
  for (auto q = list.find('"'); q != std::string::npos; q = list.find('"', list.find('"', q + 1) + 1), ++n) {
    const std::string topic = list.substr(q + 1, list.find('"', q + 1) - q - 1);
    EXPECT_TRUE(streamed.count(topic)) << "app.js subscribes to " << topic << ", which no live channel is";
  }
  EXPECT_GE(n, 4);
  for (const td::TopicSpec& t : td::kTopics) {  // every channel a topic feeds is one the page draws
    if (*t.live_channel == '\0') continue;
    EXPECT_NE(list.find('"' + std::string(t.live_channel) + '"'), std::string::npos) << t.name;
  }
}
