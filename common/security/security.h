// A secure swarm's files and identities (DDS Security: authentication by certificates, access
// control by signed governance and permissions documents, encryption). No DDS types: the DDS
// edge (common/dds/dds_node.cpp) hands the files to Fast DDS's built-in plugins.
//
// A secure swarm's directory, as deploy/security/make-certs.sh writes it:
//   ca.pem                 the certificate authority of identities and permissions
//   governance.p7s         what the domain protects, signed by the CA
//   permissions.p7s        what every member may publish and read, signed by the CA
//   members/NAME.pem       a member's certificate, subject "CN=NAME,O=ERC swarm"
//   members/NAME.key       its private key
// Members: "world", "robot_<id>" for every robot, "monitor" (reads only) and "tool" (erc-fault).
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/participant_ids.h"
#include "common/scenario.h"

namespace erc::security {

class SecurityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The files one member's participant is created with.
struct Files {
  std::string identity_ca, certificate, private_key;
  std::string permissions_ca, governance, permissions;
};

inline constexpr const char* kWorldMember = "world";
inline constexpr const char* kMonitorMember = "monitor";
inline constexpr const char* kToolMember = "tool";
std::string robot_member(int robot_id);  // "robot_3"
// The swarm's members for these robots: the world, the robots, the monitor, the tool.
std::vector<std::string> members(const std::vector<int>& robot_ids);

// `member`'s files in `dir`. Throws SecurityError naming the first one missing or unreadable.
Files files_of(const std::string& dir, const std::string& member);

// The six bytes DDS Security puts at the start of the GUID prefix of a participant with this
// certificate (ids::SubjectKey). Throws SecurityError for a file that holds no certificate.
ids::SubjectKey subject_key(const std::string& certificate_file);

// Every member's subject key and identity code, from the certificates in `dir` (its private keys
// are not needed: a host of several holds its own members' only).
std::map<ids::SubjectKey, std::uint32_t> certificate_book(const std::string& dir, const std::vector<int>& robot_ids);

// A process of the swarm joins it as `member`: checks that `dir` holds every member's
// certificate, installs the book of prefixes (ids::use_certificate_prefixes) and returns the
// member's files. Call before the process creates its participant.
Files join(const std::string& dir, const std::string& member, const std::vector<int>& robot_ids);
// join() the scenario's swarm when it runs secure (run.security); nullopt for a plain swarm.
std::optional<Files> join_swarm(const Scenario& scenario, const std::string& member);
// A pointer for dds::Participant's `secure` (nullptr: plain).
inline const Files* secure_or_null(const std::optional<Files>& files) { return files ? &*files : nullptr; }

}  // namespace erc::security
