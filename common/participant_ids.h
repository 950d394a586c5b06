// Who a DDS participant of a swarm is and which ports it takes: the allocation of participant
// ids for every role, on one address. Pure: no DDS types (common/dds/dds_node.cpp applies it).
//
// Two numbers, kept apart because they answer different questions:
// - The identity (world, robot k, a tool) is written into the last four bytes of the
//   participant's GUID prefix. It is the same on every host, so a receiver knows who sent a
//   datagram from its RTPS header alone (the fault transport's links).
// - The port slot is Fast DDS's participant id: its ports on its address are
//   7400 + 250 domain + 10 + 2 slot (discovery) and the next one (data). Slots of one domain stay
//   below the next domain's ports while slot < 120, so one address has room for 120 participants
//   of a domain. Every swarm process fixes its slot by role: processes that start at the same
//   instant never race for one (a race was the cause of failed start-ups).
//
// Slots on one address: 0 the world, 1..n the robots placed there in scenario order, 112-117
// monitors, erc-fault and other tools, which take the first free one from the top, and 118-119
// the two discovery servers (erc-discovery 0 and 1) of a swarm that uses them. With simple
// discovery a swarm participant's initial peers cover the swarm's slots 0..n only (fewer
// discovery datagrams than the whole range); a tool announces itself to the whole range, and
// every participant answers a newcomer at once, so tools are found all the same. With the
// servers every participant is their client and announces itself to them alone.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace erc::ids {

inline constexpr int kPortSlots = 120;
inline constexpr int kServerSlots = 2;  // the discovery server and its backup
inline constexpr int kToolSlots = 6;
inline constexpr int kMaxRobotsPerAddress = kPortSlots - 1 - kToolSlots - kServerSlots;  // 111
inline constexpr int kMaxDomainId = 231;  // the last whose ports all stay below 65536

enum class Role { kWorld, kRobot, kTool, kServer };

struct Identity {
  Role role = Role::kWorld;
  int robot_id = -1;  // robots only; a server's index (0, 1)
  bool operator==(const Identity&) const = default;
};

// The identity's four bytes (a number) and back; nullopt for a number no swarm process uses
// (a foreign participant's).
std::uint32_t encode(const Identity& identity);
std::optional<Identity> decode(std::uint32_t code);
std::string describe(const Identity& identity);  // "the world", "robot 3", "a tool", "discovery server 0"

// The identity a participant's 12-byte GUID prefix carries. A plain swarm writes it into bytes
// 8-11 (little-endian). In a secure swarm DDS Security gives every participant a prefix of its
// own making: bytes 0-5 are a 1 bit and the first 47 bits of the SHA-256 of its certificate's
// subject name, which every peer checks during authentication, and bytes 6-11 a hash. There the
// identity is found by the subject's six bytes in the book of the swarm's certificates
// (common/security), installed once per process before its first participant.
using SubjectKey = std::array<std::uint8_t, 6>;
void use_certificate_prefixes(std::map<SubjectKey, std::uint32_t> book);
// The identity code in `prefix`: bytes 8-11 (plain), or the book's entry (nullopt: none).
std::optional<std::uint32_t> identity_in_prefix(const std::uint8_t* prefix);

// How a swarm's participants find each other: each announcing itself to every port slot of
// every peer address (simple, the default), through discovery server 0 and its backup 1
// (server), or through server 0 alone (single-server). A client sends what it announces to, and
// hears every relay from, each server it lists: one server is half the discovery traffic of two,
// but once it is gone nobody new is found (the matched keep working).
enum class Discovery { kSimple, kServer, kSingleServer };
Discovery parse_discovery(const std::string& text);  // throws std::invalid_argument
inline const std::vector<std::string> kDiscoveryNames = {"simple", "server", "single-server"};  // in enum order
inline const std::string& discovery_name(Discovery d) { return kDiscoveryNames[static_cast<std::size_t>(d)]; }
// How many discovery servers a swarm runs: 0, 2 or 1.
int server_count(Discovery discovery);

// erc-launch's default: it chooses the discovery from the swarm. Measured on two cores (open-field
// swarms, lockstep start-up, docs/benchmarks.md "Which discovery"): simple started 25 robots in
// 0.8 s against 1.3 s with one server, both 35 in 1.6-1.8 s, and 50 in 4.4-4.5 s against 2.7-2.8 s;
// 100 did not start at all. A secure swarm has simple discovery only (the servers have no identity).
inline const std::string kAutoDiscovery = "auto";
inline constexpr int kSimpleDiscoveryMaxRobots = 35;
Discovery auto_discovery(int robot_count, bool secure);

// A discovery server as its clients reach it: the address and port it listens on and its
// identity (its GUID prefix is fixed by the identity alone, so that clients know it beforehand).
struct ServerLocation {
  std::string address;
  int port = 0;
  std::uint32_t identity = 0;
  bool operator==(const ServerLocation&) const = default;
};

// Where a participant sits: its port slot, its identity, how many port slots of each peer
// address its initial peers cover, and (several hosts) the address it binds and its peers'
// addresses; empty: the profile's (one host, 127.0.0.1).
struct Place {
  int port_slot = 0;
  std::uint32_t identity = 0;
  int peers_range = kPortSlots;
  std::string address;
  std::vector<std::string> peer_addresses;
  // Server discovery: the servers this participant is a client of, or, for a server, every
  // server (itself, where it listens, and the others, which it shares what it learns with);
  // empty: simple discovery.
  std::vector<ServerLocation> servers;
  int serves = -1;  // a discovery server's index, -1 for every other participant
};

// `robots_here`: the ids of the robots on this address, in scenario order.
// Throws std::invalid_argument when they do not fit one address (more than kMaxRobotsPerAddress)
// or when `robot_id` is not among them.
Place world_place(const std::vector<int>& robots_here);
Place robot_place(const std::vector<int>& robots_here, int robot_id);
// A tool in `slot` (one of tool_slots()).
Place tool_place(int slot);
// The tools' slots, in the order a tool tries them (from the top).
std::vector<int> tool_slots();
// The port slot of discovery server `index` (0 or 1); throws std::invalid_argument otherwise.
int server_slot(int index);
// Discovery server `index` at `address` (the one it binds; empty: 127.0.0.1) of `domain`, and
// where its clients reach it. `servers` are both servers' locations.
Place server_place(int index, const std::vector<ServerLocation>& servers, const std::string& address);
ServerLocation server_location(int domain, int index, const std::string& address);
// The swarm's servers on one host (127.0.0.1), or at the two addresses given.
std::vector<ServerLocation> server_locations(int domain, const std::string& address0 = "127.0.0.1",
                                             const std::string& address1 = "127.0.0.1");

// The discovery (metatraffic unicast) port of `slot` on `domain`; the data port is the next one.
int discovery_port(int domain, int slot);
// Throws std::invalid_argument for a domain id whose ports do not fit (0..kMaxDomainId).
void check_domain(int domain);
// Whether both ports of `slot` on `domain` can be bound now, on any address of this host.
bool port_slot_free(int domain, int slot);
// Whether `port` lies in this host's ephemeral range (/proc/sys/net/ipv4/ip_local_port_range,
// 32768-60999 by default): any program's outgoing socket may hold it for a while. Domains 0-100
// keep every slot below it.
bool in_ephemeral_range(int port);

}  // namespace erc::ids
