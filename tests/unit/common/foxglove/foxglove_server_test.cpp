// The Foxglove WebSocket server against a client written from the protocol's bytes (RFC 6455
// frames, foxglove.websocket.v1's JSON and binary messages): what it advertises, that it sends a
// channel's messages to its subscribers only, and that a client that stops reading loses its
// oldest messages, counted, while publishing goes on. (tests/interop checks it with Foxglove's
// own client library.)
#include "common/foxglove/foxglove_server.h"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace erc::foxglove {
namespace {

using Json = nlohmann::json;

std::uint64_t le_at(const std::string& b, std::size_t at, int bytes) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= static_cast<std::uint64_t>(static_cast<std::uint8_t>(b.at(at + i))) << (8 * i);
  return v;
}

struct Frame {
  int opcode = 0;  // 1 text, 2 binary, 8 close
  std::string payload;
};

class RawClient {
 public:
  // Connects and asks for `subprotocol` (none: ""); whether the server switched protocols.
  RawClient(std::uint16_t port, const std::string& subprotocol = "foxglove.websocket.v1") {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) throw std::runtime_error("connect");
    std::string request = "GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                          "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n";
    if (!subprotocol.empty()) request += "Sec-WebSocket-Protocol: " + subprotocol + "\r\n";
    request += "\r\n";
    send_all(request);
    while (response_.find("\r\n\r\n") == std::string::npos) {
      if (!read_some(2000)) break;
    }
    const std::size_t end = response_.find("\r\n\r\n");
    head_ = end == std::string::npos ? response_ : response_.substr(0, end);
    buffer_ = end == std::string::npos ? "" : response_.substr(end + 4);
  }
  ~RawClient() { ::close(fd_); }

  bool upgraded() const { return head_.rfind("HTTP/1.1 101", 0) == 0; }
  const std::string& head() const { return head_; }

  // The next frame within `timeout_ms`, or none.
  std::optional<Frame> frame(int timeout_ms = 2000) {
    while (true) {
      if (buffer_.size() >= 2) {
        const auto b1 = static_cast<std::uint8_t>(buffer_[1]);
        std::size_t at = 2;
        std::uint64_t length = b1 & 0x7F;
        if (length == 126) {
          if (buffer_.size() < 4) goto more;
          length = (static_cast<std::uint8_t>(buffer_[2]) << 8) | static_cast<std::uint8_t>(buffer_[3]);
          at = 4;
        } else if (length == 127) {
          if (buffer_.size() < 10) goto more;
          length = 0;
          for (int i = 0; i < 8; ++i) length = (length << 8) | static_cast<std::uint8_t>(buffer_[2 + i]);
          at = 10;
        }
        if (buffer_.size() >= at + length) {
          Frame f{static_cast<std::uint8_t>(buffer_[0]) & 0x0F, buffer_.substr(at, length)};
          buffer_.erase(0, at + length);
          return f;
        }
      }
    more:
      if (!read_some(timeout_ms)) return std::nullopt;
    }
  }
  Json json_frame() {
    const std::optional<Frame> f = frame();
    if (!f || f->opcode != 1) throw std::runtime_error("no text frame");
    return Json::parse(f->payload);
  }
  // A client's frames are masked (here with a zero key, which leaves the bytes as they are).
  void send_text(const std::string& text) {
    std::string f(1, static_cast<char>(0x81));
    if (text.size() < 126) {
      f.push_back(static_cast<char>(0x80 | text.size()));
    } else {
      f.push_back(static_cast<char>(0x80 | 126));
      f.push_back(static_cast<char>(text.size() >> 8));
      f.push_back(static_cast<char>(text.size() & 0xFF));
    }
    f.append(4, '\0');
    f += text;
    send_all(f);
  }

 private:
  void send_all(const std::string& s) {
    std::size_t sent = 0;
    while (sent < s.size()) {
      const ssize_t n = ::send(fd_, s.data() + sent, s.size() - sent, MSG_NOSIGNAL);
      if (n <= 0) throw std::runtime_error("send");
      sent += static_cast<std::size_t>(n);
    }
  }
  bool read_some(int timeout_ms) {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, timeout_ms) <= 0) return false;
    char b[65536];
    const ssize_t n = ::recv(fd_, b, sizeof b, 0);
    if (n <= 0) return false;
    (head_.empty() && response_.find("\r\n\r\n") == std::string::npos ? response_ : buffer_).append(b, static_cast<std::size_t>(n));
    return true;
  }

  int fd_ = -1;
  std::string response_, head_, buffer_;
};

std::vector<Channel> two_channels() {
  return {{"/a", "json", "A", "jsonschema", R"({"type":"object"})"}, {"/b", "cdr", "erc::msg::B", "omgidl", "struct B { long x; };"}};
}

ServerOptions any_port() {
  ServerOptions o;
  o.port = 0;
  o.name = "test";
  return o;
}

TEST(FoxgloveServer, AdvertisesEveryChannelOnConnect) {
  Server server(any_port(), two_channels());
  RawClient c(server.port());
  ASSERT_TRUE(c.upgraded()) << c.head();
  EXPECT_NE(c.head().find("Sec-WebSocket-Protocol: foxglove.websocket.v1"), std::string::npos);
  const Json info = c.json_frame();
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_EQ(info["name"], "test");
  EXPECT_EQ(info["capabilities"], Json::array({"time"}));
  const Json ad = c.json_frame();
  ASSERT_EQ(ad["op"], "advertise");
  ASSERT_EQ(ad["channels"].size(), 2u);
  EXPECT_EQ(ad["channels"][1]["id"], 2);
  EXPECT_EQ(ad["channels"][1]["topic"], "/b");
  EXPECT_EQ(ad["channels"][1]["encoding"], "cdr");
  EXPECT_EQ(ad["channels"][1]["schemaName"], "erc::msg::B");
  EXPECT_EQ(ad["channels"][1]["schemaEncoding"], "omgidl");
  EXPECT_EQ(ad["channels"][1]["schema"], "struct B { long x; };");
}

TEST(FoxgloveServer, RefusesClientsWithoutTheSubprotocol) {
  Server server(any_port(), two_channels());
  RawClient c(server.port(), "");
  EXPECT_FALSE(c.upgraded()) << c.head();
}

// Returns once the server has taken the subscription (it answers nothing to one).
void wait_subscribed(const Server& server, std::size_t channel) {
  for (int i = 0; i < 200 && !server.subscribed(channel); ++i) ::usleep(5000);
  ASSERT_TRUE(server.subscribed(channel));
}

TEST(FoxgloveServer, SendsAChannelsMessagesToItsSubscribersOnly) {
  Server server(any_port(), two_channels());
  RawClient c(server.port());
  c.json_frame();
  c.json_frame();
  c.send_text(R"({"op":"subscribe","subscriptions":[{"id":7,"channelId":2}]})");
  wait_subscribed(server, 1);
  EXPECT_FALSE(server.subscribed(0));
  server.publish(0, 5, "not for us");
  server.publish(1, 123456789, std::string("\x01\x02\x03", 3));
  const std::optional<Frame> f = c.frame();
  ASSERT_TRUE(f);
  ASSERT_EQ(f->opcode, 2);
  ASSERT_EQ(f->payload.size(), 1u + 4 + 8 + 3);
  EXPECT_EQ(f->payload[0], 0x01);                 // message data
  EXPECT_EQ(le_at(f->payload, 1, 4), 7u);         // our subscription
  EXPECT_EQ(le_at(f->payload, 5, 8), 123456789u);  // the time
  EXPECT_EQ(f->payload.substr(13), std::string("\x01\x02\x03", 3));
  server.time(42);
  const std::optional<Frame> t = c.frame();
  ASSERT_TRUE(t);
  EXPECT_EQ(t->payload[0], 0x02);
  EXPECT_EQ(le_at(t->payload, 1, 8), 42u);
  // Unsubscribed: nothing more; a request for a channel that does not exist: a status.
  c.send_text(R"({"op":"unsubscribe","subscriptionIds":[7]})");
  for (int i = 0; i < 200 && server.subscribed(1); ++i) ::usleep(5000);
  EXPECT_FALSE(server.subscribed(1));
  c.send_text(R"({"op":"subscribe","subscriptions":[{"id":8,"channelId":9}]})");
  const Json status = c.json_frame();
  EXPECT_EQ(status["op"], "status");
  EXPECT_EQ(status["message"], "no channel 9");
  server.publish(1, 6, "late");
  EXPECT_FALSE(c.frame(300));
}

// A client that stops reading: publishing goes on, its queue keeps the newest messages, the
// oldest are dropped and counted; when it reads again it gets the newest ones, in order.
TEST(FoxgloveServer, AClientThatStopsReadingLosesItsOldestMessages) {
  ServerOptions o = any_port();
  o.queue_messages = 100;
  o.send_buffer_bytes = 64 << 10;
  Server server(o, two_channels());
  RawClient c(server.port());
  c.json_frame();
  c.json_frame();
  c.send_text(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":1}]})");
  wait_subscribed(server, 0);
  const std::string filler(4000, 'x');
  constexpr int kMessages = 20000;  // 80 MB: far more than the socket and the queue hold
  for (int i = 0; i < kMessages; ++i) server.publish(0, static_cast<std::uint64_t>(i), filler);
  ::usleep(100000);
  const ServerStats st = server.stats();
  EXPECT_EQ(st.clients, 1u);
  EXPECT_GT(st.dropped, static_cast<std::uint64_t>(kMessages / 2));
  // Reading again: times only increase and end with the newest; fewer than all came, so older
  // ones were left out (whether before or among those it got depends on the threads' timing).
  std::uint64_t last = 0, received = 0;
  while (const std::optional<Frame> f = c.frame(500)) {
    const std::uint64_t t = le_at(f->payload, 5, 8);
    if (received > 0) EXPECT_GT(t, last);
    last = t;
    ++received;
  }
  EXPECT_EQ(last, static_cast<std::uint64_t>(kMessages - 1));
  EXPECT_LT(received, static_cast<std::uint64_t>(kMessages));
  EXPECT_EQ(received, server.stats().sent);
  EXPECT_EQ(server.stats().sent + server.stats().dropped, static_cast<std::uint64_t>(kMessages));
}

TEST(FoxgloveServer, Addresses) {
  EXPECT_EQ(parse_address("8765").address, "127.0.0.1");
  EXPECT_EQ(parse_address("8765").port, 8765);
  EXPECT_EQ(parse_address("0.0.0.0:9000").address, "0.0.0.0");
  EXPECT_EQ(parse_address("0.0.0.0:9000").port, 9000);
  for (const char* bad : {"abc", "1.2.3:80", "127.0.0.1:99999", ":80", "127.0.0.1:", "host:80"}) {
    try {
      parse_address(bad);
      ADD_FAILURE() << bad << " was taken";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()), std::string("--foxglove: expected [ADDR:]PORT, found ") + bad);
    }
  }
  Server server(any_port(), two_channels());
  ServerOptions taken;
  taken.port = server.port();
  EXPECT_FALSE(can_listen(taken));
  try {
    Server second(taken, two_channels());
    ADD_FAILURE() << "a second server listened on the same port";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("cannot listen on 127.0.0.1:" + std::to_string(server.port()) + ": ", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace erc::foxglove
