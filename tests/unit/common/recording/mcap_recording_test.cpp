#include "common/recording/mcap_recording.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>

#include "common/wire/cdr_bytes.h"
#include "idl/idl_text.h"
#include "tests/unit/common/mcap/mcap_test_reader.h"
#include "tests/unit/shipped_sources.h"

namespace erc::recording {
namespace {

namespace fs = std::filesystem;
using mcap::test::le_at;
using mcap::test::Record;

struct Message {
  std::string topic;
  std::uint64_t log_time_ns = 0;
  std::string data;
};

struct Read {
  std::map<std::uint16_t, std::string> topics, schema_names, schema_encodings, schema_data;
  std::vector<Message> messages;  // in file order
};

std::string text_at(const std::string& b, std::size_t& at) {
  const auto n = le_at<std::uint32_t>(b, at);
  std::string s = b.substr(at + 4, n);
  at += 4 + n;
  return s;
}

// The schemas, channels and messages of a file, from its chunks.
Read read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  const mcap::test::File file = mcap::test::parse(bytes.str());
  Read out;
  std::map<std::uint16_t, std::uint16_t> schema_of;
  for (const Record* chunk : file.each(0x06)) {
    for (const Record& r : mcap::test::chunk_records(*chunk)) {
      const std::string& c = r.content;
      if (r.op == 0x03) {  // schema: id, name, encoding, data
        const auto id = le_at<std::uint16_t>(c, 0);
        std::size_t at = 2;
        out.schema_names[id] = text_at(c, at);
        out.schema_encodings[id] = text_at(c, at);
        out.schema_data[id] = text_at(c, at);
      } else if (r.op == 0x04) {  // channel: id, schema id, topic, ...
        const auto id = le_at<std::uint16_t>(c, 0);
        std::size_t at = 4;
        out.topics[id] = text_at(c, at);
        schema_of[id] = le_at<std::uint16_t>(c, 2);
      } else if (r.op == 0x05) {  // message: channel, sequence, log time, publish time, data
        out.messages.push_back({out.topics.at(le_at<std::uint16_t>(c, 0)), le_at<std::uint64_t>(c, 6), c.substr(22)});
      }
    }
  }
  return out;
}

Scenario scenario(const std::string& clock) {
  return load_scenario_text("robots: {count: 2}\ntime: {step_s: 0.05}\nrun: {clock: " + clock + "}\n", "test.yaml", {},
                            test::shipped_sources());
}

wire::SensorsMessage sensors_of_robot_1() {
  wire::SensorsMessage m;
  m.robot_id = 1;
  m.header = {0xabcdef, 17, 3, 1'700'000'000'000'000'000};
  m.body.position = Vec3(2.0, 3.0, 0.0);
  m.points = {Vec3(4, 5, 0)};
  return m;
}

// Robot 1's command of step 3, as it reached the world at step 4 (a step late).
wire::CommandMessage command_of_robot_1() {
  wire::CommandMessage m;
  m.robot_id = 1;
  m.header = {0xabcdef, 18, 3, 1'700'000'000'000'000'001};
  m.acceleration = Vec3(0.5, -0.25, 0.0);
  m.mode = Mode::kTailgating;
  m.kappa = 0.75;
  m.leader = 0;
  return m;
}

std::string record(const Scenario& s, const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("mcap_recording_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  McapRecording rec((dir / kMcapFile).string(), s);
  StepRow row;
  StepMetrics metrics;
  rec.step({row, row}, metrics);
  rec.sensors(sensors_of_robot_1());
  rec.command(command_of_robot_1(), 0.2);
  RunSummary summary;
  summary.outcome = Outcome::kTimeout;
  rec.finish(summary);
  return (dir / kMcapFile).string();
}

const Message& only(const Read& r, const std::string& topic) {
  const Message* found = nullptr;
  for (const Message& m : r.messages) {
    if (m.topic == topic) {
      EXPECT_EQ(found, nullptr) << "two messages on " << topic;
      found = &m;
    }
  }
  if (!found) throw std::runtime_error("no message on " + topic);
  return *found;
}

// A lockstep recording is the scenario's: the headers' process and wall-clock facts are 0, the
// rest is the message as the topic carries it, at the time of its step.
TEST(McapRecording, LockstepHeadersHoldTheStepAlone) {
  const Read r = read_file(record(scenario("lockstep"), "lockstep"));
  const Message& m = only(r, "/erc/sensors/1");
  wire::SensorsMessage expected = sensors_of_robot_1();
  expected.header = {0, 0, 3, 0};
  EXPECT_EQ(m.data, wire::cdr_bytes(wire::to_wire(expected)));
  EXPECT_EQ(m.log_time_ns, 150'000'000u);  // step 3 of 0.05 s
  // A command at the time it reached the world, not its step's.
  const Message& c = only(r, "/erc/command");
  wire::CommandMessage command = command_of_robot_1();
  command.header = {0, 0, 3, 0};
  EXPECT_EQ(c.data, wire::cdr_bytes(wire::to_wire(command)));
  EXPECT_EQ(c.log_time_ns, 200'000'000u);
}

TEST(McapRecording, RealtimeHeadersAreAsSent) {
  const Read r = read_file(record(scenario("realtime"), "realtime"));
  EXPECT_EQ(only(r, "/erc/sensors/1").data, wire::cdr_bytes(wire::to_wire(sensors_of_robot_1())));
  EXPECT_EQ(only(r, "/erc/command").data, wire::cdr_bytes(wire::to_wire(command_of_robot_1())));
}

// An agent's link report as it reached a realtime world, at the world's time; a recording in
// simulated time has no such channel (the reports come on wall-clock time there).
TEST(McapRecording, LinkReportsInRealtimeOnly) {
  wire::LinkReportMessage report;
  report.receiver = 1;
  report.header = {0x1234, 5, 7, 1'700'000'000'000'000'002};
  faults::LinkCounts counts;
  counts.sent = 10;
  counts.delivered = 9;
  counts.dropped = 1;
  report.entries.push_back({0, counts, 0.1});
  const fs::path dir = fs::path(::testing::TempDir()) / "mcap_recording_links";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const Scenario realtime = scenario("realtime"), lockstep_scenario = scenario("lockstep");  // the recordings keep a reference
  {
    McapRecording rec((dir / kMcapFile).string(), realtime);
    rec.link_report(report, 0.4);
    rec.finish(RunSummary{});
  }
  const Read r = read_file((dir / kMcapFile).string());
  EXPECT_EQ(only(r, "/erc/links").data, wire::cdr_bytes(wire::to_wire(report)));
  EXPECT_EQ(only(r, "/erc/links").log_time_ns, 400'000'000u);
  McapRecording lockstep((dir / "lockstep.mcap").string(), lockstep_scenario);
  EXPECT_THROW(lockstep.link_report(report, 0.4), std::logic_error);
}

// The swarm's channels carry the IDL itself as their omgidl schema, named by the scoped type.
TEST(McapRecording, ChannelsAndSchemas) {
  const Read r = read_file(record(scenario("lockstep"), "channels"));
  std::map<std::string, std::string> schema_of_topic;
  for (const auto& [id, topic] : r.topics) schema_of_topic[topic] = "";
  for (const char* topic : {"/erc/world_status", "/erc/sensors/0", "/erc/sensors/1", "/erc/command", "/erc/scene", "/erc/frames", "/erc/log", "/erc/metrics"}) {
    EXPECT_EQ(schema_of_topic.count(topic), 1u) << topic;
  }
  bool sensors_schema = false;
  for (const auto& [id, name] : r.schema_names) {
    if (name != "erc::msg::Sensors") continue;
    sensors_schema = true;
    EXPECT_EQ(r.schema_encodings.at(id), "omgidl");
    EXPECT_EQ(r.schema_data.at(id), std::string(msg::idl_text()));
  }
  EXPECT_TRUE(sensors_schema);
  EXPECT_NE(std::string(msg::idl_text()).find("struct Sensors"), std::string::npos);
  // The map first, then the robots of step 0; the log ends with the outcome.
  EXPECT_NE(r.messages.front().data.find("\"id\":\"map\""), std::string::npos);
  EXPECT_NE(only(r, "/erc/log").data.find("the run ended: timeout"), std::string::npos);
}

}  // namespace
}  // namespace erc::recording
