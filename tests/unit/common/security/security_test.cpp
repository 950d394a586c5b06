#include "common/security/security.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace erc::security {
namespace {

namespace fs = std::filesystem;

// A scratch directory with certificates made by openssl (as make-certs.sh makes them).
class SecurityFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("erc-security-test-" + std::to_string(::getpid()));
    fs::create_directories(dir_ / "members");
  }
  void TearDown() override {
    fs::remove_all(dir_);
    ids::use_certificate_prefixes({});
  }
  // A self-signed certificate with this subject (and a key) at members/NAME.
  void make_member(const std::string& name, const std::string& subject) {
    const std::string base = (dir_ / "members" / name).string();
    const std::string command = "openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:P-256 -nodes -days 1 -subj '" +
                                subject + "' -keyout '" + base + ".key' -out '" + base + ".pem' > /dev/null 2>&1";
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
  }
  void touch(const std::string& name) { std::ofstream(dir_ / name) << "x"; }
  void make_swarm(const std::vector<int>& robots) {
    touch("ca.pem");
    touch("governance.p7s");
    touch("permissions.p7s");
    for (const std::string& m : members(robots)) make_member(m, "/O=ERC swarm/CN=" + m);
  }
  fs::path dir_;
};

TEST(SecurityMembers, TheWorldEveryRobotAMonitorAndATool) {
  EXPECT_EQ(members({0, 7}), (std::vector<std::string>{"world", "robot_0", "robot_7", "monitor", "tool"}));
}

TEST_F(SecurityFiles, MissingFilesAreNamed) {
  try {
    files_of((dir_ / "nowhere").string(), "world");
    FAIL() << "no error";
  } catch (const SecurityError& e) {
    EXPECT_NE(std::string(e.what()).find("not a directory"), std::string::npos) << e.what();
  }
  touch("ca.pem");
  try {
    files_of(dir_.string(), "world");
    FAIL() << "no error";
  } catch (const SecurityError& e) {
    EXPECT_EQ(std::string(e.what()), (dir_ / "governance.p7s").string() +
                                         ": no such file (the signed governance document); make the swarm's files with "
                                         "deploy/security/make-certs.sh");
  }
}

// DDS Security's participant key: a 1 bit, then 47 bits of the subject name's SHA-256. It depends
// on the subject alone: a new key pair with the same subject has the same one.
TEST_F(SecurityFiles, SubjectKeyDependsOnTheSubjectOnly) {
  make_member("a", "/O=ERC swarm/CN=robot_1");
  make_member("b", "/O=ERC swarm/CN=robot_1");
  make_member("c", "/O=ERC swarm/CN=robot_2");
  const auto key = [&](const std::string& n) { return subject_key((dir_ / "members" / (n + ".pem")).string()); };
  EXPECT_EQ(key("a")[0] & 0x80, 0x80);
  EXPECT_EQ(key("a"), key("b"));
  EXPECT_NE(key("a"), key("c"));
  touch("members/not-a-cert.pem");
  EXPECT_THROW(subject_key((dir_ / "members" / "not-a-cert.pem").string()), SecurityError);
}

TEST_F(SecurityFiles, JoinInstallsTheBookOfEveryMember) {
  make_swarm({1, 2});
  const Files files = join(dir_.string(), "robot_2", {1, 2});
  EXPECT_EQ(files.certificate, (dir_ / "members" / "robot_2.pem").string());
  EXPECT_EQ(files.private_key, (dir_ / "members" / "robot_2.key").string());
  // A participant with robot 2's certificate is known as robot 2 by its prefix's first six bytes.
  const ids::SubjectKey key = subject_key(files.certificate);
  std::uint8_t prefix[12] = {};
  std::copy(key.begin(), key.end(), prefix);
  EXPECT_EQ(ids::identity_in_prefix(prefix), ids::encode({ids::Role::kRobot, 2}));
  const auto book = certificate_book(dir_.string(), {1, 2});
  EXPECT_EQ(book.size(), 5u);
  EXPECT_EQ(book.at(subject_key(files.certificate)), ids::encode({ids::Role::kRobot, 2}));
  // The monitor and the tool have certificates of their own and one identity: a tool.
  EXPECT_EQ(book.at(subject_key((dir_ / "members" / "monitor.pem").string())), ids::encode({ids::Role::kTool}));
  EXPECT_EQ(book.at(subject_key((dir_ / "members" / "tool.pem").string())), ids::encode({ids::Role::kTool}));
}

// A host of a swarm on several hosts holds its own members' private keys only: a member joins
// with every certificate and its own key; one whose key is not there cannot.
TEST_F(SecurityFiles, AMemberJoinsWithItsOwnKeyAlone) {
  make_swarm({1, 2});
  for (const std::string m : {"world", "robot_1", "monitor", "tool"}) fs::remove(dir_ / "members" / (m + ".key"));
  EXPECT_EQ(certificate_book(dir_.string(), {1, 2}).size(), 5u);
  EXPECT_EQ(join(dir_.string(), "robot_2", {1, 2}).private_key, (dir_ / "members" / "robot_2.key").string());
  try {
    join(dir_.string(), "robot_1", {1, 2});
    FAIL() << "no error";
  } catch (const SecurityError& e) {
    EXPECT_NE(std::string(e.what()).find("robot_1.key: no such file (robot_1's private key)"), std::string::npos) << e.what();
  }
}

TEST_F(SecurityFiles, UnknownMembersAndMissingCertificatesAreRefused) {
  make_swarm({1, 2});
  try {
    join(dir_.string(), "robot_9", {1, 2});
    FAIL() << "no error";
  } catch (const SecurityError& e) {
    EXPECT_EQ(std::string(e.what()), "no member robot_9 in this swarm (expected one of world, robot_1, robot_2, monitor, tool)");
  }
  // A scenario with a robot the directory was not made for.
  try {
    certificate_book(dir_.string(), {1, 2, 3});
    FAIL() << "no error";
  } catch (const SecurityError& e) {
    EXPECT_NE(std::string(e.what()).find("robot_3.pem: no such file (robot_3's certificate)"), std::string::npos) << e.what();
  }
  // Two members with one subject could speak for each other.
  make_member("robot_1", "/O=ERC swarm/CN=robot_2");
  EXPECT_THROW(certificate_book(dir_.string(), {1, 2}), SecurityError);
}

}  // namespace
}  // namespace erc::security
