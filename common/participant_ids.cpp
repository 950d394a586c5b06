#include "common/participant_ids.h"

#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <stdexcept>

namespace erc::ids {

namespace {

// The identity's top byte names the role; a robot's id is in the low 24 bits.
constexpr std::uint32_t kWorldCode = 0x45524300u;  // "ERC\0" read as big-endian bytes
constexpr std::uint32_t kRobotTag = 0x01000000u;
constexpr std::uint32_t kToolCode = 0x02000000u;
constexpr std::uint32_t kServerTag = 0x03000000u;
constexpr std::uint32_t kLow24 = 0x00FFFFFFu;

void check_fits(const std::vector<int>& robots_here) {
  if (static_cast<int>(robots_here.size()) > kMaxRobotsPerAddress) {
    throw std::invalid_argument(
        std::to_string(robots_here.size()) + " robots on one address: a DDS domain has room for " +
        std::to_string(kPortSlots) + " participants per address (the world, at most " +
        std::to_string(kMaxRobotsPerAddress) + " robots, " + std::to_string(kToolSlots) +
        " monitors or tools and " + std::to_string(kServerSlots) + " discovery servers); place the robots on more hosts");
  }
}

bool udp_port_free(int port) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) return true;  // cannot tell: let Fast DDS try
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_ANY);
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  const bool free = ::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0;
  ::close(fd);
  return free;
}

int swarm_peers_range(const std::vector<int>& robots_here) { return 1 + static_cast<int>(robots_here.size()); }

}  // namespace

std::uint32_t encode(const Identity& identity) {
  switch (identity.role) {
    case Role::kWorld:
      return kWorldCode;
    case Role::kRobot:
      if (identity.robot_id < 0 || static_cast<std::uint32_t>(identity.robot_id) > kLow24) {
        throw std::invalid_argument("robot id " + std::to_string(identity.robot_id) + " has no participant identity (0.." +
                                    std::to_string(kLow24) + ")");
      }
      return kRobotTag | static_cast<std::uint32_t>(identity.robot_id);
    case Role::kTool:
      return kToolCode;
    case Role::kServer:
      if (identity.robot_id < 0 || identity.robot_id >= kServerSlots) {
        throw std::invalid_argument("discovery server " + std::to_string(identity.robot_id) + ": expected 0 or 1");
      }
      return kServerTag | static_cast<std::uint32_t>(identity.robot_id);
  }
  return kToolCode;
}

std::optional<Identity> decode(std::uint32_t code) {
  if (code == kWorldCode) return Identity{Role::kWorld};
  if (code == kToolCode) return Identity{Role::kTool};
  if ((code & ~kLow24) == kRobotTag) return Identity{Role::kRobot, static_cast<int>(code & kLow24)};
  if ((code & ~kLow24) == kServerTag && (code & kLow24) < static_cast<std::uint32_t>(kServerSlots)) {
    return Identity{Role::kServer, static_cast<int>(code & kLow24)};
  }
  return std::nullopt;
}

std::string describe(const Identity& identity) {
  switch (identity.role) {
    case Role::kWorld:
      return "the world";
    case Role::kRobot:
      return "robot " + std::to_string(identity.robot_id);
    case Role::kTool:
      return "a tool";
    case Role::kServer:
      return "discovery server " + std::to_string(identity.robot_id);
  }
  return "a tool";
}

namespace {
// Written once before the process's first participant, read by its receive threads after.
std::map<SubjectKey, std::uint32_t>& certificate_book() {
  static std::map<SubjectKey, std::uint32_t> book;
  return book;
}
}  // namespace

void use_certificate_prefixes(std::map<SubjectKey, std::uint32_t> book) { certificate_book() = std::move(book); }

std::optional<std::uint32_t> identity_in_prefix(const std::uint8_t* prefix) {
  const auto& book = certificate_book();
  if (book.empty()) {
    return static_cast<std::uint32_t>(prefix[8]) | static_cast<std::uint32_t>(prefix[9]) << 8 |
           static_cast<std::uint32_t>(prefix[10]) << 16 | static_cast<std::uint32_t>(prefix[11]) << 24;
  }
  SubjectKey key;
  std::copy(prefix, prefix + key.size(), key.begin());
  const auto it = book.find(key);
  if (it == book.end()) return std::nullopt;
  return it->second;
}

Discovery parse_discovery(const std::string& text) {
  if (text == "simple") return Discovery::kSimple;
  if (text == "server") return Discovery::kServer;
  if (text == "single-server") return Discovery::kSingleServer;
  throw std::invalid_argument("discovery: expected simple, server or single-server, found " + text);
}

Discovery auto_discovery(int robot_count, bool secure) {
  return secure || robot_count <= kSimpleDiscoveryMaxRobots ? Discovery::kSimple : Discovery::kSingleServer;
}

int server_count(Discovery discovery) {
  switch (discovery) {
    case Discovery::kSimple:
      return 0;
    case Discovery::kServer:
      return kServerSlots;
    case Discovery::kSingleServer:
      return 1;
  }
  return 0;
}

Place world_place(const std::vector<int>& robots_here) {
  check_fits(robots_here);
  return Place{0, encode(Identity{Role::kWorld}), swarm_peers_range(robots_here), {}, {}, {}, -1};
}

Place robot_place(const std::vector<int>& robots_here, int robot_id) {
  check_fits(robots_here);
  const auto it = std::find(robots_here.begin(), robots_here.end(), robot_id);
  if (it == robots_here.end()) {
    throw std::invalid_argument("robot " + std::to_string(robot_id) + " is not one of this address's robots");
  }
  return Place{1 + static_cast<int>(it - robots_here.begin()), encode(Identity{Role::kRobot, robot_id}),
               swarm_peers_range(robots_here), {}, {}, {}, -1};
}

Place tool_place(int slot) {
  const std::vector<int> slots = tool_slots();
  if (std::find(slots.begin(), slots.end(), slot) == slots.end()) {
    throw std::invalid_argument("port slot " + std::to_string(slot) + " is not a tool's (" + std::to_string(slots.back()) +
                                "-" + std::to_string(slots.front()) + ")");
  }
  return Place{slot, encode(Identity{Role::kTool}), kPortSlots, {}, {}, {}, -1};
}

std::vector<int> tool_slots() {
  std::vector<int> slots;
  const int top = kPortSlots - kServerSlots - 1;
  for (int s = top; s > top - kToolSlots; --s) slots.push_back(s);
  return slots;
}

int server_slot(int index) {
  if (index < 0 || index >= kServerSlots) {
    throw std::invalid_argument("discovery server " + std::to_string(index) + ": expected 0 or 1");
  }
  return kPortSlots - kServerSlots + index;
}

ServerLocation server_location(int domain, int index, const std::string& address) {
  return ServerLocation{address.empty() ? "127.0.0.1" : address, discovery_port(domain, server_slot(index)),
                        encode(Identity{Role::kServer, index})};
}

std::vector<ServerLocation> server_locations(int domain, const std::string& address0, const std::string& address1) {
  return {server_location(domain, 0, address0), server_location(domain, 1, address1)};
}

Place server_place(int index, const std::vector<ServerLocation>& servers, const std::string& address) {
  return Place{server_slot(index), encode(Identity{Role::kServer, index}), kPortSlots, address, {}, servers, index};
}

int discovery_port(int domain, int slot) { return 7400 + 250 * domain + 10 + 2 * slot; }

void check_domain(int domain) {
  if (domain < 0 || domain > kMaxDomainId) {
    throw std::invalid_argument("DDS domain id " + std::to_string(domain) + " out of range: expected 0.." +
                                std::to_string(kMaxDomainId) + " (its ports must stay below 65536)");
  }
}

bool in_ephemeral_range(int port) {
  int low = 32768, high = 60999;
  if (FILE* f = std::fopen("/proc/sys/net/ipv4/ip_local_port_range", "r")) {
    if (std::fscanf(f, "%d %d", &low, &high) != 2) low = 32768, high = 60999;
    std::fclose(f);
  }
  return port >= low && port <= high;
}

bool port_slot_free(int domain, int slot) {
  const int port = discovery_port(domain, slot);
  return udp_port_free(port) && udp_port_free(port + 1);
}

}  // namespace erc::ids
