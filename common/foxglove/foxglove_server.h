// A server of the Foxglove WebSocket protocol (subprotocol foxglove.websocket.v1): what the
// Foxglove app connects to for a live view. It advertises a fixed set of channels, takes clients'
// subscriptions, and sends each message to every client subscribed to its channel, with the
// server's time. No DDS: the caller publishes bytes.
//
// A slow or vanished client never slows the caller: publish() only queues, a client's queue is
// bounded (the oldest message dropped first, counted), and the sending happens on the server's
// own thread, at most send_buffer_bytes ahead of what the client has read.
//
// Plain C++17 in its interface; websocketpp (Debian's 0.8.2, over standalone asio) is private to
// the implementation, whose headers do not compile as C++20.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace erc::foxglove {

struct Channel {
  std::string topic;
  std::string encoding;         // of the messages: "cdr", "json"
  std::string schema_name;
  std::string schema_encoding;  // "omgidl", "jsonschema"
  std::string schema;           // the schema's text
};

struct ServerOptions {
  std::string address = "127.0.0.1";  // never another address unless asked
  std::uint16_t port = 8765;          // 0: any free port (port() says which)
  std::string name = "erc";
  std::size_t queue_messages = 2000;         // per client
  std::size_t send_buffer_bytes = 1 << 20;  // per client, handed to the socket and not yet sent
};

struct ServerStats {
  std::size_t clients = 0;        // connected now
  std::uint64_t connected = 0;    // since the start
  std::uint64_t sent = 0;         // messages handed to clients' sockets
  std::uint64_t dropped = 0;      // messages dropped from full client queues
};

// "PORT" or "ADDR:PORT" (ADDR an IP address; 127.0.0.1 when not given), for an option named
// `option`. Throws std::invalid_argument "OPTION: expected [ADDR:]PORT, found X".
ServerOptions parse_address(const std::string& text, const std::string& option = "--foxglove");
// Whether a server could listen on `options`' address and port now (not a promise: another
// program may take it meanwhile).
bool can_listen(const ServerOptions& options);

class Server {
 public:
  // Listens at once; throws std::runtime_error "cannot listen on ADDR:PORT: why".
  Server(ServerOptions options, std::vector<Channel> channels);
  ~Server();  // closes every connection and stops
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  std::uint16_t port() const;

  // Thread-safe; never waits for a client. `channel`: an index into the channels given.
  void publish(std::size_t channel, std::uint64_t time_ns, std::string_view payload);
  // The server's clock (simulated time), to every client.
  void time(std::uint64_t time_ns);
  // Whether any client is subscribed to `channel` (to skip building what nobody reads).
  bool subscribed(std::size_t channel) const;
  ServerStats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace erc::foxglove
