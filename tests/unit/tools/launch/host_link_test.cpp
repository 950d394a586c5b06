#include "tools/launch/host_link.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace erc::launch::host_link {
namespace {

TEST(HostLink, EveryByteSurvivesTheLine) {
  std::string all;
  for (int c = 0; c < 256; ++c) all += static_cast<char>(c);
  const Message m = {"start", "3", "swarm", "/opt/erc/bin/erc-agent", "it's a file.yaml", "", all, "a\\x41"};
  const std::string line = encode(m);
  ASSERT_EQ(line.back(), '\n');
  EXPECT_EQ(line.find('\n'), line.size() - 1);  // one line
  std::string buffer = line;
  const std::vector<Message> got = take_messages(buffer);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0], m);
  EXPECT_TRUE(buffer.empty());
}

TEST(HostLink, APartialLineWaitsForItsEnd) {
  const std::string two = encode({"exit", "1", "0"}) + encode({"ping"});
  std::string buffer = two.substr(0, two.size() - 2);
  std::vector<Message> got = take_messages(buffer);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0], (Message{"exit", "1", "0"}));
  EXPECT_EQ(buffer, "pin");
  buffer += two.substr(two.size() - 2);
  got = take_messages(buffer);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0], Message{"ping"});
}

TEST(HostLink, AMalformedEscapeIsRefused) {
  for (const std::string bad : {"out 1 \\x4\n", "out 1 \\q\n", "out 1 ab\\\n", "out 1 \\xzz\n"}) {
    std::string buffer = bad;
    EXPECT_THROW(take_messages(buffer), std::invalid_argument) << bad;
  }
}

}  // namespace
}  // namespace erc::launch::host_link
