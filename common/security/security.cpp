#include "common/security/security.h"

#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/x509.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>

namespace erc::security {

namespace {

std::string readable_file(const std::string& path, const std::string& what) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    throw SecurityError(path + ": no such file (" + what + "); make the swarm's files with deploy/security/make-certs.sh");
  }
  if (!std::ifstream(path).good()) throw SecurityError(path + ": cannot be read (" + what + ")");
  return path;
}

std::uint32_t identity_of_member(const std::string& member, const std::vector<int>& robot_ids) {
  if (member == kWorldMember) return ids::encode({ids::Role::kWorld});
  if (member == kMonitorMember || member == kToolMember) return ids::encode({ids::Role::kTool});
  for (int id : robot_ids) {
    if (member == robot_member(id)) return ids::encode({ids::Role::kRobot, id});
  }
  std::string known;
  for (const std::string& m : members(robot_ids)) known += (known.empty() ? "" : ", ") + m;
  throw SecurityError("no member " + member + " in this swarm (expected one of " + known + ")");
}

}  // namespace

std::string robot_member(int robot_id) { return "robot_" + std::to_string(robot_id); }

std::vector<std::string> members(const std::vector<int>& robot_ids) {
  std::vector<std::string> out = {kWorldMember};
  for (int id : robot_ids) out.push_back(robot_member(id));
  out.push_back(kMonitorMember);
  out.push_back(kToolMember);
  return out;
}

namespace {

// `member`'s files but its private key: what every host of the swarm holds.
Files public_files_of(const std::string& dir, const std::string& member) {
  const std::filesystem::path root(dir);
  std::error_code error;
  if (!std::filesystem::is_directory(root, error)) {
    throw SecurityError(dir + ": not a directory (a secure swarm's files: deploy/security/make-certs.sh)");
  }
  Files f;
  f.identity_ca = readable_file((root / "ca.pem").string(), "the certificate authority");
  f.permissions_ca = f.identity_ca;
  f.governance = readable_file((root / "governance.p7s").string(), "the signed governance document");
  f.permissions = readable_file((root / "permissions.p7s").string(), "the signed permissions document");
  f.certificate = readable_file((root / "members" / (member + ".pem")).string(), member + "'s certificate");
  return f;
}

}  // namespace

Files files_of(const std::string& dir, const std::string& member) {
  Files f = public_files_of(dir, member);
  f.private_key = readable_file((std::filesystem::path(dir) / "members" / (member + ".key")).string(), member + "'s private key");
  return f;
}

ids::SubjectKey subject_key(const std::string& certificate_file) {
  std::unique_ptr<FILE, int (*)(FILE*)> file(std::fopen(certificate_file.c_str(), "r"), &std::fclose);
  if (!file) throw SecurityError(certificate_file + ": cannot be read (a certificate)");
  std::unique_ptr<X509, void (*)(X509*)> cert(PEM_read_X509(file.get(), nullptr, nullptr, nullptr), &X509_free);
  if (!cert) throw SecurityError(certificate_file + ": expected a PEM certificate, found none");
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  if (!X509_NAME_digest(X509_get_subject_name(cert.get()), EVP_sha256(), md, &length) || length < 6) {
    throw SecurityError(certificate_file + ": cannot hash its subject name");
  }
  // A 1 bit, then the digest's first 47 bits (the DDS Security specification's participant key).
  ids::SubjectKey key;
  key[0] = static_cast<std::uint8_t>(0x80 | (md[0] >> 1));
  for (int i = 1; i < 6; ++i) key[i] = static_cast<std::uint8_t>((md[i - 1] << 7) | (md[i] >> 1));
  return key;
}

std::map<ids::SubjectKey, std::uint32_t> certificate_book(const std::string& dir, const std::vector<int>& robot_ids) {
  std::map<ids::SubjectKey, std::uint32_t> book;
  std::map<ids::SubjectKey, std::string> whose;
  for (const std::string& member : members(robot_ids)) {
    // Certificates only: a host holds the private keys of its own members alone.
    const ids::SubjectKey key = subject_key(public_files_of(dir, member).certificate);
    const std::uint32_t identity = identity_of_member(member, robot_ids);
    if (const auto it = whose.find(key); it != whose.end() && book[key] != identity) {
      throw SecurityError(dir + ": " + member + " and " + it->second + " have certificates with one subject name");
    }
    book[key] = identity;
    whose[key] = member;
  }
  return book;
}

Files join(const std::string& dir, const std::string& member, const std::vector<int>& robot_ids) {
  identity_of_member(member, robot_ids);  // a member of this swarm
  Files files = files_of(dir, member);
  ids::use_certificate_prefixes(certificate_book(dir, robot_ids));
  return files;
}

std::optional<Files> join_swarm(const Scenario& scenario, const std::string& member) {
  if (scenario.run.security.empty()) return std::nullopt;
  return join(scenario.run.security, member, scenario.robot_ids());
}

}  // namespace erc::security
