#include "agent/controller.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace erc::agent {
namespace {

class FixedController final : public Controller {
 public:
  explicit FixedController(int self_id) : self_id_(self_id) {}
  Decision compute(const Observation&) override {
    Decision d;
    d.leader = self_id_;
    return d;
  }

 private:
  int self_id_;
};

ControllerContext context_named(const std::string& name) {
  ControllerContext ctx;
  ctx.self_id = 7;
  ctx.params.name = ControllerName::parse(name).value();
  return ctx;
}

TEST(ControllerRegistry, ExternalNameFindsTheRegisteredFactory) {
  register_controller("fixed", [](const ControllerContext& ctx) { return std::make_unique<FixedController>(ctx.self_id); });
  const auto controller = make_controller(context_named("external:fixed"));
  EXPECT_EQ(controller->compute(Observation{}).leader, 7);
  const std::vector<std::string> names = controller_names();
  ASSERT_EQ(names.size(), 4u);
  EXPECT_EQ(names[0], "erc");
  EXPECT_EQ(names[3], "external:fixed");
}

TEST(ControllerRegistry, MissingExternalNameListsTheRegisteredOnes) {
  register_controller("fixed", [](const ControllerContext& ctx) { return std::make_unique<FixedController>(ctx.self_id); });
  try {
    make_controller(context_named("external:nobody"));
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "unknown controller 'external:nobody': expected one of erc, apf, iapf, external:fixed");
  }
}

TEST(ControllerRegistry, OnlyExternalNamesReachTheRegistry) {
  EXPECT_FALSE(ControllerName::parse("fixed"));  // a scenario cannot name a registered one bare
  register_controller("fixed", [](const ControllerContext& ctx) { return std::make_unique<FixedController>(ctx.self_id); });
  ControllerContext ctx;
  ctx.params.name = {ControllerKind::kExternal, "fixed"};
  EXPECT_NO_THROW(make_controller(ctx));
}

TEST(MakeObservation, SortsPeersById) {
  const Observation obs = make_observation(3, {2, BodyState{Vec3(1, 2, 0), Vec3(0, 1, 0)}, 1}, {Vec3(5, 5, 0)},
                                           {Vec3(1, 3, 0), Vec3(1, 0, 0)},
                                           {{4, Vec3::Zero(), Vec3::Zero(), 0.0}, {2, Vec3::Zero(), Vec3::Zero(), 0.0}});
  EXPECT_EQ(obs.step, 3);
  EXPECT_EQ(obs.odometry_step, 2);
  EXPECT_EQ(obs.command_step, 1);
  EXPECT_EQ(obs.position, Vec3(1, 2, 0));
  EXPECT_EQ(obs.velocity, Vec3(0, 1, 0));
  ASSERT_EQ(obs.peers.size(), 2u);
  EXPECT_EQ(obs.peers[0].id, 2);
  EXPECT_EQ(obs.peers[1].id, 4);
  ASSERT_EQ(obs.obstacle_points.size(), 1u);
  // Robot points stay apart from the obstacle points, in the sensor's order.
  ASSERT_EQ(obs.robot_points.size(), 2u);
  EXPECT_EQ(obs.robot_points[0], Vec3(1, 3, 0));
  EXPECT_EQ(obs.robot_points[1], Vec3(1, 0, 0));
}

TEST(MakeObservation, HearsOnlyPeersWithinTheCommunicationRange) {
  const Odometry self{0, {Vec3(0, 0, 0), Vec3::Zero()}};
  const std::vector<PeerState> peers = {{1, Vec3(3, 4, 0), Vec3::Zero(), 0.0},    // 5 m away
                                        {2, Vec3(5.01, 0, 0), Vec3::Zero(), 0.0},  // just beyond
                                        {3, Vec3(0, -1, 0), Vec3::Zero(), 0.0}};
  EXPECT_EQ(make_observation(0, self, {}, {}, peers).peers.size(), 3u);  // 0: every peer
  const Observation near = make_observation(0, self, {}, {}, peers, 5.0);
  ASSERT_EQ(near.peers.size(), 2u);
  EXPECT_EQ(near.peers[0].id, 1);  // exactly at the range: heard
  EXPECT_EQ(near.peers[1].id, 3);
  EXPECT_TRUE(make_observation(0, self, {}, {}, peers, 0.5).peers.empty());
}

}  // namespace
}  // namespace erc::agent
