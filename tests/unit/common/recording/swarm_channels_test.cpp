#include "common/recording/swarm_channels.h"

#include <gtest/gtest.h>

#include <fstream>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "idl/idl_text.h"
#include "tests/unit/shipped_sources.h"

namespace erc::recording {
namespace {

using Json = nlohmann::json;

std::set<std::string> topics() {
  std::set<std::string> out;
  for (const SwarmChannel& c : {world_status_channel(), sensors_channel(0), command_channel(), state_channel(), links_channel(),
                                rejected_channel(), scene_channel(), scan_channel(), frames_channel(), log_channel(),
                                metrics_channel()}) {
    out.insert(c.topic);
  }
  return out;
}

// The IDL's text of struct `name` (up to its closing brace).
std::string idl_struct(const std::string& name) {
  const std::string idl(msg::idl_text());
  const std::size_t at = idl.find("struct " + name + "\n");
  if (at == std::string::npos) return "";
  return idl.substr(at, idl.find("};", at) - at);
}

// The shipped layout plots and logs what the channels have: its topics are channels, and the
// fields it plots are fields of the channel's IDL type.
TEST(SwarmChannels, TheShippedFoxgloveLayoutNamesWhatTheChannelsHold) {
  std::ifstream in(std::string(ERC_SOURCE_DIR) + "/deploy/foxglove/erc-layout.json");
  ASSERT_TRUE(in);
  const Json layout = Json::parse(in);
  const std::set<std::string> known = topics();
  int plotted = 0;
  for (const auto& [id, config] : layout.at("configById").items()) {
    if (id.rfind("Plot!", 0) == 0) {
      for (const Json& path : config.at("paths")) {
        const std::string value = path.at("value");
        const std::string topic = value.substr(0, value.find('.'));
        const std::string field = value.substr(value.find('.') + 1);
        EXPECT_TRUE(known.count(topic)) << value;
        ASSERT_EQ(topic, "/erc/world_status") << "plots read the status, which the recording and the live view both have";
        EXPECT_NE(idl_struct("WorldStatus").find(" " + field + ";"), std::string::npos) << value;
        ++plotted;
      }
    } else if (id.rfind("RosOut!", 0) == 0) {
      EXPECT_EQ(config.at("topicToRender"), log_channel().topic);
    } else if (id.rfind("3D!", 0) == 0) {
      for (const auto& [topic, settings] : config.at("topics").items()) EXPECT_TRUE(known.count(topic)) << topic;
    }
  }
  EXPECT_EQ(plotted, 3);
}

// The sensed points as float32 x, y, z, base64 (1, 2, 3 and -0.5, 0, 4); a contact as a ring.
TEST(SwarmChannels, TheScanIsAPointCloudAndAContactARing) {
  const Json scan = Json::parse(scan_json({Vec3(1, 2, 3), Vec3(-0.5, 0, 4)}, 1'500'000'000));
  EXPECT_EQ(scan.at("data"), "AACAPwAAAEAAAEBAAAAAvwAAAAAAAIBA");
  EXPECT_EQ(scan.at("point_stride"), 12);
  EXPECT_EQ(scan.at("fields").size(), 3u);
  EXPECT_EQ(scan.at("timestamp").at("sec"), 1);
  EXPECT_EQ(Json::parse(scan_json({}, 0)).at("data"), "");
  const Json contact = Json::parse(contact_json(2, Vec3(3, 4, 0), 0, 0.3));
  const Json& e = contact.at("entities").at(0);
  EXPECT_EQ(e.at("id"), "contact_2");
  ASSERT_EQ(e.at("lines").size(), 1u);
  EXPECT_EQ(e["lines"][0].at("points").size(), 25u);
  EXPECT_NEAR(e["lines"][0]["points"][0].at("x").get<double>(), 3.3, 1e-12);
}

TEST(SwarmChannels, TheSceneHasTheMapAndEveryRobot) {
  const Scenario s = load_scenario(std::string(ERC_SOURCE_DIR) + "/deploy/scenarios/paper-pentagon.yaml", {}, test::shipped_sources());
  const Json map = Json::parse(map_scene_json(s));
  ASSERT_EQ(map.at("entities").size(), 1u);
  const Json& e = map["entities"][0];
  EXPECT_EQ(e.at("id"), "map");
  std::size_t shapes = 0;
  for (const char* kind : {"triangles", "cubes", "cylinders", "spheres"}) shapes += e.at(kind).size();
  EXPECT_EQ(shapes, s.map.obstacles.size());
  EXPECT_EQ(e.at("lines").size(), 2u);  // the arena and the goal line

  StepRow a, b;
  a.robot = 3;
  a.p = Vec3(1.23456, -2, 0);
  a.v = Vec3(0, 1, 0);
  b.robot = 4;
  b.braking = true;
  const SceneAndFrames robots = robots_json({a, b}, 1'500'000'000, 0.3);
  const Json scene = Json::parse(robots.scene);
  ASSERT_EQ(scene.at("entities").size(), 2u);
  EXPECT_EQ(scene["entities"][0].at("id"), "robot_3");
  EXPECT_EQ(scene["entities"][0]["timestamp"], Json({{"sec", 1}, {"nsec", 500000000}}));
  EXPECT_DOUBLE_EQ(scene["entities"][0]["spheres"][0]["pose"]["position"]["x"].get<double>(), 1.2346);  // to 0.1 mm
  EXPECT_EQ(scene["entities"][0]["arrows"].size(), 1u);  // moving: its velocity
  EXPECT_EQ(scene["entities"][1]["arrows"].size(), 0u);  // at rest
  EXPECT_EQ(scene["entities"][1]["metadata"][0]["value"], "braking");
  const Json frames = Json::parse(robots.frames);
  ASSERT_EQ(frames.at("transforms").size(), 2u);
  EXPECT_EQ(frames["transforms"][1]["child_frame_id"], "robot_4");
  EXPECT_EQ(frames["transforms"][1]["parent_frame_id"], "world");
}

// The scene's numbers are fmt's {:.4f} text, written faster: the same text for any position.
TEST(SwarmChannels, TheScenesNumbersAreFixedFourDecimals) {
  std::mt19937_64 random(29);
  std::uniform_real_distribution<double> wide(-1e6, 1e6), narrow(-1e-3, 1e-3);
  for (int i = 0; i < 20000; ++i) {
    StepRow row;
    row.robot = 1;
    row.p = Vec3(wide(random), narrow(random), i % 2 ? wide(random) * 1e-6 : -0.0);
    const std::string frames = robots_json({row}, 0, 0.3).frames;
    const std::string expected = fmt::format(R"("translation":{{"x":{:.4f},"y":{:.4f},"z":{:.4f}}})", row.p.x(), row.p.y(), row.p.z());
    ASSERT_NE(frames.find(expected), std::string::npos) << expected << " not in " << frames;
  }
}

TEST(SwarmChannels, MetricsAsMetricsCsvHasThem) {
  StepMetrics m;
  m.step = 7;
  m.nearest_obstacle = "wall, \"north\"";
  const Json j = Json::parse(metrics_json(m));
  EXPECT_EQ(j.at("step"), 7);
  EXPECT_TRUE(j.at("min_robot_distance_m").is_null());  // infinite: null, as in metrics.csv
  EXPECT_TRUE(j.at("kappa_mean_formation").is_null());  // NaN
  EXPECT_EQ(j.at("nearest_obstacle"), "wall, \"north\"");
}

TEST(SwarmChannels, TheLogEndsWithTheOutcome) {
  RunSummary s;
  s.outcome = Outcome::kCollision;
  s.steps = 20;
  s.collisions.push_back({0.95, 19, CollisionKind::kRobotRobot, 1, 2, "", 0.59});
  s.faults.push_back({0.5, "partition 0 starts"});
  const std::vector<LogEntry> log = run_events(s, 0.05);
  ASSERT_EQ(log.size(), 3u);
  EXPECT_EQ(log[0].message, "fault: partition 0 starts");
  EXPECT_EQ(log[1].level, kError);
  EXPECT_EQ(log[1].time_ns, 950'000'000u);
  EXPECT_EQ(log[2].message, "the run ended: collision");
  EXPECT_EQ(log[2].time_ns, 1'000'000'000u);
  EXPECT_EQ(Json::parse(log_json(log[2])).at("name"), "warning");
}

// The summary's counts over the run go in at its end, before the outcome.
TEST(SwarmChannels, TheLogHasTheLinksAndTheRefusalsAtTheEnd) {
  RunSummary s;
  s.outcome = Outcome::kSuccess;
  s.steps = 20;
  faults::LinkCounts c;
  c.sent = 20;
  c.delivered = 15;
  c.dropped = 5;
  c.overtaken = 2;
  s.links.push_back({0, faults::kWorld, c});
  s.rejected.push_back({faults::kWorld, "participant 0102", "not its robot's participant", 3});
  const std::vector<LogEntry> log = run_events(s, 0.05);
  ASSERT_EQ(log.size(), 3u);
  EXPECT_EQ(log[0].message, "link robot 0 -> world: 20 sent, 15 delivered, 5 dropped (0 by a partition), 0 delayed, 0 duplicated, 2 overtaken");
  EXPECT_EQ(log[0].time_ns, 1'000'000'000u);
  EXPECT_EQ(log[1].message, "refused by world: 3 from participant 0102 (not its robot's participant)");
  EXPECT_EQ(log[1].level, kWarning);
  EXPECT_EQ(log[2].message, "the run ended: success");
}

}  // namespace
}  // namespace erc::recording
