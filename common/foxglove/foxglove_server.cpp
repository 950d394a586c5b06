#include "common/foxglove/foxglove_server.h"

#define ASIO_STANDALONE
#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include <atomic>
#include <chrono>
#include <deque>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>

namespace erc::foxglove {
namespace {

using WsServer = websocketpp::server<websocketpp::config::asio>;
using Handle = websocketpp::connection_hdl;
using Json = nlohmann::json;

constexpr const char* kSubprotocol = "foxglove.websocket.v1";
constexpr std::uint8_t kMessageData = 0x01;  // binary opcodes, server to client
constexpr std::uint8_t kTime = 0x02;
// How often queued messages are handed on while a client's socket is full.
constexpr auto kPumpPeriod = std::chrono::milliseconds(10);

void put_le(std::string& out, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}

}  // namespace

ServerOptions parse_address(const std::string& text, const std::string& option) {
  ServerOptions o;
  const auto colon = text.rfind(':');
  const std::string port = colon == std::string::npos ? text : text.substr(colon + 1);
  if (colon != std::string::npos) o.address = text.substr(0, colon);
  const auto bad = [&] { return std::invalid_argument(option + ": expected [ADDR:]PORT, found " + text); };
  asio::error_code ec;
  asio::ip::make_address(o.address, ec);
  if (ec || port.empty() || port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos) throw bad();
  const int p = std::stoi(port);
  if (p > 65535) throw bad();
  o.port = static_cast<std::uint16_t>(p);
  return o;
}

bool can_listen(const ServerOptions& options) {
  asio::io_context io;
  asio::ip::tcp::acceptor acceptor(io);
  asio::error_code ec;
  const asio::ip::tcp::endpoint at(asio::ip::make_address(options.address, ec), options.port);
  if (ec) return false;
  acceptor.open(at.protocol(), ec);
  if (!ec) acceptor.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) acceptor.bind(at, ec);
  return !ec;
}

struct Server::Impl {
  struct Client {
    std::map<std::uint32_t, std::size_t> channel_of;        // subscription id -> channel
    std::map<std::size_t, std::set<std::uint32_t>> subscriptions;  // channel -> subscription ids
    std::deque<std::string> queue;                            // frames not yet handed to the socket
  };

  ServerOptions options;
  std::vector<Channel> channels;
  WsServer ws;
  std::uint16_t port = 0;
  mutable std::mutex mutex;  // clients, stats
  std::map<Handle, Client, std::owner_less<Handle>> clients;
  ServerStats stats;
  std::atomic<bool> pump_posted{false};
  std::unique_ptr<asio::steady_timer> timer;
  std::thread thread;

  void on_open(Handle h) {
    Json info = {{"op", "serverInfo"}, {"name", options.name}, {"capabilities", {"time"}},
                 {"supportedEncodings", Json::array()}, {"metadata", Json::object()},
                 {"sessionId", std::to_string(std::chrono::system_clock::now().time_since_epoch().count())}};
    Json advertise = {{"op", "advertise"}, {"channels", Json::array()}};
    for (std::size_t i = 0; i < channels.size(); ++i) {
      const Channel& c = channels[i];
      advertise["channels"].push_back({{"id", i + 1}, {"topic", c.topic}, {"encoding", c.encoding},
                                       {"schemaName", c.schema_name}, {"schema", c.schema},
                                       {"schemaEncoding", c.schema_encoding}});
    }
    websocketpp::lib::error_code ec;
    ws.send(h, info.dump(), websocketpp::frame::opcode::text, ec);
    if (!ec) ws.send(h, advertise.dump(), websocketpp::frame::opcode::text, ec);
    std::lock_guard<std::mutex> lock(mutex);
    clients[h];
    ++stats.connected;
    stats.clients = clients.size();
  }

  void on_close(Handle h) {
    std::lock_guard<std::mutex> lock(mutex);
    clients.erase(h);
    stats.clients = clients.size();
  }

  // A client's request: subscribe or unsubscribe; anything else is answered with a status.
  void on_message(Handle h, WsServer::message_ptr message) {
    std::string problem;
    try {
      if (message->get_opcode() != websocketpp::frame::opcode::text) throw std::runtime_error("binary requests are not supported");
      const Json request = Json::parse(message->get_payload());
      const std::string op = request.at("op").get<std::string>();
      std::lock_guard<std::mutex> lock(mutex);
      const auto found = clients.find(h);
      if (found == clients.end()) return;
      Client& client = found->second;
      if (op == "subscribe") {
        for (const Json& s : request.at("subscriptions")) {
          const auto id = s.at("id").get<std::uint32_t>();
          const auto channel_id = s.at("channelId").get<std::size_t>();
          if (channel_id < 1 || channel_id > channels.size()) {
            problem = "no channel " + std::to_string(channel_id);
            continue;
          }
          if (client.channel_of.count(id)) {
            problem = "subscription " + std::to_string(id) + " exists";
            continue;
          }
          client.channel_of[id] = channel_id - 1;
          client.subscriptions[channel_id - 1].insert(id);
        }
      } else if (op == "unsubscribe") {
        for (const Json& j : request.at("subscriptionIds")) {
          const auto id = j.get<std::uint32_t>();
          const auto it = client.channel_of.find(id);
          if (it == client.channel_of.end()) continue;
          client.subscriptions[it->second].erase(id);
          client.channel_of.erase(it);
        }
      } else {
        problem = "operation " + op + " is not supported";
      }
    } catch (const std::exception& e) {
      problem = std::string("bad request: ") + e.what();
    }
    if (!problem.empty()) {
      websocketpp::lib::error_code ec;
      ws.send(h, Json({{"op", "status"}, {"level", 1}, {"message", problem}}).dump(), websocketpp::frame::opcode::text, ec);
    }
  }

  // Hands queued frames to the sockets that have room (on the server's thread).
  void pump() {
    pump_posted = false;
    std::lock_guard<std::mutex> lock(mutex);
    for (auto& [h, client] : clients) {
      websocketpp::lib::error_code ec;
      WsServer::connection_ptr con = ws.get_con_from_hdl(h, ec);
      if (ec || con->get_state() != websocketpp::session::state::open) continue;
      while (!client.queue.empty() && con->get_buffered_amount() < options.send_buffer_bytes) {
        con->send(client.queue.front(), websocketpp::frame::opcode::binary);
        client.queue.pop_front();
        ++stats.sent;
      }
    }
  }

  void tick() {
    timer->expires_after(kPumpPeriod);
    timer->async_wait([this](const asio::error_code& ec) {
      if (ec) return;
      pump();
      tick();
    });
  }

  void post_pump() {
    if (!pump_posted.exchange(true)) asio::post(ws.get_io_service(), [this] { pump(); });
  }

  // Under `mutex`: a frame for one client, the oldest dropped when its queue is full.
  void enqueue(Client& client, std::string frame) {
    if (client.queue.size() >= options.queue_messages) {
      client.queue.pop_front();
      ++stats.dropped;
    }
    client.queue.push_back(std::move(frame));
  }
};

Server::Server(ServerOptions options, std::vector<Channel> channels) : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.options = std::move(options);
  s.channels = std::move(channels);
  s.ws.clear_access_channels(websocketpp::log::alevel::all);
  s.ws.clear_error_channels(websocketpp::log::elevel::all);
  s.ws.init_asio();
  s.ws.set_reuse_addr(true);
  s.ws.set_validate_handler([&s](Handle h) {
    websocketpp::lib::error_code ec;
    WsServer::connection_ptr con = s.ws.get_con_from_hdl(h, ec);
    if (ec) return false;
    for (const std::string& p : con->get_requested_subprotocols()) {
      if (p == kSubprotocol) {
        con->select_subprotocol(p);
        return true;
      }
    }
    return false;  // Foxglove's clients ask for the subprotocol; others are refused
  });
  s.ws.set_open_handler([&s](Handle h) { s.on_open(h); });
  s.ws.set_close_handler([&s](Handle h) { s.on_close(h); });
  s.ws.set_fail_handler([&s](Handle h) { s.on_close(h); });
  s.ws.set_message_handler([&s](Handle h, WsServer::message_ptr m) { s.on_message(h, m); });
  const std::string where = s.options.address + ":" + std::to_string(s.options.port);
  asio::error_code ec;
  const asio::ip::address address = asio::ip::make_address(s.options.address, ec);
  if (ec) throw std::runtime_error("cannot listen on " + where + ": not an IP address");
  websocketpp::lib::error_code wec;
  s.ws.listen(asio::ip::tcp::endpoint(address, s.options.port), wec);
  if (wec) throw std::runtime_error("cannot listen on " + where + ": " + wec.message());
  s.ws.start_accept(wec);
  if (wec) throw std::runtime_error("cannot listen on " + where + ": " + wec.message());
  s.port = s.ws.get_local_endpoint(wec).port();
  s.timer = std::make_unique<asio::steady_timer>(s.ws.get_io_service());
  s.tick();
  s.thread = std::thread([&s] { s.ws.run(); });
}

Server::~Server() {
  Impl& s = *impl_;
  asio::post(s.ws.get_io_service(), [&s] {
    websocketpp::lib::error_code ec;
    s.ws.stop_listening(ec);
    s.timer->cancel();
    std::vector<Handle> open;
    {
      std::lock_guard<std::mutex> lock(s.mutex);
      for (auto& [h, client] : s.clients) open.push_back(h);
    }
    for (const Handle& h : open) s.ws.close(h, websocketpp::close::status::going_away, "the server stops", ec);
  });
  // Closing handshakes get a moment; then the loop stops whatever is left.
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  s.ws.stop();
  s.thread.join();
}

std::uint16_t Server::port() const { return impl_->port; }

void Server::publish(std::size_t channel, std::uint64_t time_ns, std::string_view payload) {
  Impl& s = *impl_;
  bool queued = false;
  {
    std::lock_guard<std::mutex> lock(s.mutex);
    for (auto& [h, client] : s.clients) {
      const auto subs = client.subscriptions.find(channel);
      if (subs == client.subscriptions.end()) continue;
      for (std::uint32_t id : subs->second) {
        std::string frame;
        frame.reserve(13 + payload.size());
        frame.push_back(static_cast<char>(kMessageData));
        put_le(frame, id, 4);
        put_le(frame, time_ns, 8);
        frame.append(payload);
        s.enqueue(client, std::move(frame));
        queued = true;
      }
    }
  }
  if (queued) s.post_pump();
}

void Server::time(std::uint64_t time_ns) {
  Impl& s = *impl_;
  std::string frame;
  frame.push_back(static_cast<char>(kTime));
  put_le(frame, time_ns, 8);
  bool queued = false;
  {
    std::lock_guard<std::mutex> lock(s.mutex);
    for (auto& [h, client] : s.clients) {
      s.enqueue(client, frame);
      queued = true;
    }
  }
  if (queued) s.post_pump();
}

bool Server::subscribed(std::size_t channel) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  for (const auto& [h, client] : impl_->clients) {
    const auto subs = client.subscriptions.find(channel);
    if (subs != client.subscriptions.end() && !subs->second.empty()) return true;
  }
  return false;
}

ServerStats Server::stats() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->stats;
}

}  // namespace erc::foxglove
