// The participant id allocation: a table of roles on one address, identities that survive the
// trip through a GUID prefix, and the limits of one address and of the domain ids.
#include "common/participant_ids.h"

#include <gtest/gtest.h>

#include <numeric>
#include <set>
#include <stdexcept>

namespace erc::ids {
namespace {

std::vector<int> robots(int n, int first_id = 0) {
  std::vector<int> v(static_cast<std::size_t>(n));
  std::iota(v.begin(), v.end(), first_id);
  return v;
}

TEST(ParticipantIds, EveryRoleHasItsOwnSlotOnAnAddress) {
  for (int n : {1, 5, 25, 100, kMaxRobotsPerAddress}) {
    const std::vector<int> here = robots(n, 10);  // ids need not start at 0
    std::set<int> slots{world_place(here).port_slot};
    for (int id : here) slots.insert(robot_place(here, id).port_slot);
    for (int s : tool_slots()) slots.insert(tool_place(s).port_slot);
    for (int i = 0; i < kServerSlots; ++i) slots.insert(server_place(i, server_locations(0), "").port_slot);
    EXPECT_EQ(slots.size(), static_cast<std::size_t>(1 + n + kToolSlots + kServerSlots)) << n << " robots";
    EXPECT_EQ(*slots.begin(), 0);
    EXPECT_LT(*slots.rbegin(), kPortSlots);
  }
}

TEST(ParticipantIds, TheTable) {
  const std::vector<int> here = {4, 2, 9};
  EXPECT_EQ(world_place(here).port_slot, 0);
  EXPECT_EQ(robot_place(here, 4).port_slot, 1);  // scenario order, not id order
  EXPECT_EQ(robot_place(here, 2).port_slot, 2);
  EXPECT_EQ(robot_place(here, 9).port_slot, 3);
  EXPECT_EQ(tool_slots().front(), 117);
  EXPECT_EQ(tool_slots().back(), 112);
  EXPECT_EQ(server_slot(0), 118);
  EXPECT_EQ(server_slot(1), 119);
  EXPECT_THROW(server_slot(2), std::invalid_argument);
  // The swarm's initial peers reach the swarm's slots; a tool's reach every slot.
  EXPECT_EQ(world_place(here).peers_range, 4);
  EXPECT_EQ(robot_place(here, 9).peers_range, 4);
  EXPECT_EQ(tool_place(117).peers_range, kPortSlots);
  EXPECT_THROW(tool_place(118), std::invalid_argument);  // a discovery server's
}

TEST(ParticipantIds, DiscoveryServersListenOnTheirSlotsPorts) {
  const std::vector<ServerLocation> two = server_locations(7, "10.0.0.1", "10.0.0.2");
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[0].address, "10.0.0.1");
  EXPECT_EQ(two[0].port, 7400 + 250 * 7 + 10 + 2 * 118);
  EXPECT_EQ(two[1].address, "10.0.0.2");
  EXPECT_EQ(two[1].port, 7400 + 250 * 7 + 10 + 2 * 119);
  EXPECT_EQ(decode(two[1].identity), (Identity{Role::kServer, 1}));
  EXPECT_EQ(describe(*decode(two[0].identity)), "discovery server 0");
  EXPECT_EQ(server_locations(7)[1].address, "127.0.0.1");
  // A server knows both (itself, to listen, and the other); it is no client and no robot.
  const Place backup = server_place(1, two, "10.0.0.2");
  EXPECT_EQ(backup.port_slot, 119);
  EXPECT_EQ(backup.serves, 1);
  EXPECT_EQ(backup.servers, two);
  EXPECT_EQ(backup.address, "10.0.0.2");
  EXPECT_EQ(world_place({0, 1}).serves, -1);
  EXPECT_TRUE(world_place({0, 1}).servers.empty());  // simple discovery unless made a client
  EXPECT_EQ(parse_discovery("server"), Discovery::kServer);
  EXPECT_EQ(parse_discovery("simple"), Discovery::kSimple);
  EXPECT_EQ(parse_discovery("single-server"), Discovery::kSingleServer);
  EXPECT_THROW(parse_discovery("Server"), std::invalid_argument);
  for (const std::string& name : kDiscoveryNames) EXPECT_NO_THROW(parse_discovery(name)) << name;
  EXPECT_EQ(server_count(Discovery::kSimple), 0);
  EXPECT_EQ(server_count(Discovery::kServer), 2);
  EXPECT_EQ(server_count(Discovery::kSingleServer), 1);
}

TEST(ParticipantIds, IdentitiesAreDistinctAndDecode) {
  std::set<std::uint32_t> codes;
  for (const Identity& who : {Identity{Role::kWorld}, Identity{Role::kTool}, Identity{Role::kRobot, 0},
                              Identity{Role::kRobot, 1}, Identity{Role::kRobot, 99999}, Identity{Role::kServer, 0},
                              Identity{Role::kServer, 1}}) {
    const std::uint32_t code = encode(who);
    EXPECT_TRUE(codes.insert(code).second) << describe(who);
    ASSERT_TRUE(decode(code)) << describe(who);
    EXPECT_EQ(*decode(code), who);
  }
  // Fast DDS's own participant ids (a participant of another program on the domain) are no one.
  for (std::uint32_t fast_dds_id : {0u, 1u, 5u, 119u, 1000u}) EXPECT_FALSE(decode(fast_dds_id)) << fast_dds_id;
  EXPECT_THROW(encode(Identity{Role::kRobot, -1}), std::invalid_argument);
  EXPECT_THROW(encode(Identity{Role::kRobot, 1 << 24}), std::invalid_argument);
  EXPECT_THROW(encode(Identity{Role::kServer, 2}), std::invalid_argument);
}

// Plain: the identity is in bytes 8-11. With a book of certificate prefixes (a secure swarm), by
// the first six bytes alone; a prefix of no certificate of the book has none.
TEST(ParticipantIds, IdentityInPrefixPlainAndByCertificate) {
  std::uint8_t prefix[12] = {0x01, 0x0f, 1, 2, 3, 4, 5, 6, 0, 0, 0, 0};
  const std::uint32_t robot3 = encode({Role::kRobot, 3});
  for (int i = 0; i < 4; ++i) prefix[8 + i] = static_cast<std::uint8_t>(robot3 >> (8 * i));
  EXPECT_EQ(identity_in_prefix(prefix), robot3);
  std::uint8_t secure[12] = {0x93, 0x11, 0x22, 0x33, 0x44, 0x55, 0xaa, 0xbb, 0xcc, 0xdd, 0xee, 0xff};
  use_certificate_prefixes({{SubjectKey{0x93, 0x11, 0x22, 0x33, 0x44, 0x55}, encode({Role::kWorld})}});
  EXPECT_EQ(identity_in_prefix(secure), encode({Role::kWorld}));
  secure[5] ^= 1;
  EXPECT_EQ(identity_in_prefix(secure), std::nullopt);
  EXPECT_EQ(identity_in_prefix(prefix), std::nullopt);  // bytes 8-11 say nothing in a secure swarm
  use_certificate_prefixes({});
  EXPECT_EQ(identity_in_prefix(prefix), robot3);
}

TEST(ParticipantIds, ClearErrorsPastTheLimits) {
  EXPECT_NO_THROW(world_place(robots(kMaxRobotsPerAddress)));
  try {
    robot_place(robots(kMaxRobotsPerAddress + 1), 0);
    ADD_FAILURE() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("112 robots on one address"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("more hosts"), std::string::npos) << e.what();
  }
  EXPECT_THROW(world_place(robots(200)), std::invalid_argument);
  EXPECT_THROW(robot_place(robots(5), 7), std::invalid_argument);  // not on this address
  EXPECT_THROW(tool_place(5), std::invalid_argument);               // a robot's slot
  EXPECT_NO_THROW(check_domain(0));
  EXPECT_NO_THROW(check_domain(kMaxDomainId));
  EXPECT_THROW(check_domain(kMaxDomainId + 1), std::invalid_argument);
  EXPECT_THROW(check_domain(-1), std::invalid_argument);
  // The last slot of the last domain still has a port.
  EXPECT_LE(discovery_port(kMaxDomainId, kPortSlots - 1) + 1, 65535);
  // A domain's last slot stays below the next domain's first port (its multicast one, 7400 + 250 d).
  EXPECT_LT(discovery_port(3, kPortSlots - 1) + 1, 7400 + 250 * 4);
}

TEST(ParticipantIds, AutoDiscoveryIsSimpleForSmallAndSecureSwarms) {
  EXPECT_EQ(auto_discovery(1, false), Discovery::kSimple);
  EXPECT_EQ(auto_discovery(kSimpleDiscoveryMaxRobots, false), Discovery::kSimple);
  EXPECT_EQ(auto_discovery(kSimpleDiscoveryMaxRobots + 1, false), Discovery::kSingleServer);
  EXPECT_EQ(auto_discovery(200, false), Discovery::kSingleServer);
  EXPECT_EQ(auto_discovery(200, true), Discovery::kSimple);
  for (const std::string& name : kDiscoveryNames) EXPECT_EQ(discovery_name(parse_discovery(name)), name);
}

}  // namespace
}  // namespace erc::ids
