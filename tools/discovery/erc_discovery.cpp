// erc-discovery: one of a swarm's two discovery servers (--discovery server). A Fast DDS
// participant in SERVER mode on the swarm's domain: every other participant of the swarm is its
// client and learns from it the endpoints it has to match, instead of announcing itself to
// every port of every address. Server 0 runs on the world's host, its backup 1 on another host
// (the same one on a single host); each knows the other, and a client uses both, so discovery
// goes on while one of them is down. Runs until SIGINT or SIGTERM.
#include <CLI/CLI.hpp>

#include <unistd.h>

#include <atomic>
#include <csignal>
#include <thread>

#include <spdlog/spdlog.h>

#include <fastdds/rtps/common/Locator.h>
#include <fastrtps/utils/IPLocator.h>

#include "common/dds/dds_node.h"
#include "common/hosts.h"
#include "common/cli/command_line.h"
#include "common/cli/swarm_options.h"
#include "common/log.h"
#include "idl/erc_msgsPubSubTypes.h"

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

// Opens the server's output channel to every discovery port a client of the swarm can have, on
// every address of the swarm, before any client comes. Fast DDS 2.9.1 (Debian's keeps its
// assertions) aborts a send to a locator it has no output channel for
// (OutputTrafficManager.hpp:87), and a server's periodic announcement can go to a client the
// server's discovery database has just taken in before the thread that took its announcement
// has opened the channel (PDPServerListener: the database first, the matching and the channel
// after); measured in README.md, Benchmarks, the start-up stress. The channels are opened by a
// writer whose remote locators they are; it has no reader and never writes, so it sends nothing.
void open_channels_to_clients(erc::dds::Participant& server, int domain, const std::vector<std::string>& addresses) {
  namespace fdds = eprosima::fastdds::dds;
  using eprosima::fastrtps::rtps::IPLocator;
  using eprosima::fastrtps::rtps::Locator_t;
  fdds::DataWriterQos qos = fdds::DATAWRITER_QOS_DEFAULT;
  for (const std::string& address : addresses) {
    for (int slot = 0; slot < erc::ids::kPortSlots; ++slot) {
      Locator_t locator;
      locator.kind = LOCATOR_KIND_UDPv4;
      IPLocator::setIPv4(locator, address);
      locator.port = static_cast<std::uint32_t>(erc::ids::discovery_port(domain, slot));
      qos.endpoint().remote_locator_list.push_back(locator);
    }
  }
  fdds::Topic* topic = server.topic<erc::msg::WorldStatusPubSubType>("erc/discovery/client_channels");
  if (server.publisher()->create_datawriter(topic, qos) == nullptr) {
    throw erc::dds::DdsError("cannot open the discovery server's channels to its clients");
  }
}

// The addresses the swarm's participants listen on: every host's, or on one host this server's
// own (every participant has the same profile).
std::vector<std::string> swarm_addresses(erc::dds::Participant& server, const std::string& hosts_file) {
  std::vector<std::string> addresses;
  if (!hosts_file.empty()) {
    for (const erc::Host& h : erc::load_hosts(hosts_file).hosts) addresses.push_back(h.address);
    return addresses;
  }
  for (const auto& locator : server.get()->get_qos().wire_protocol().builtin.metatrafficUnicastLocatorList) {
    addresses.push_back(eprosima::fastrtps::rtps::IPLocator::toIPv4string(locator));
  }
  return addresses;
}
}  // namespace

static int run(int argc, char** argv) {
  CLI::App app{
      "erc-discovery: a discovery server of a swarm run with --discovery server (server 0, or its backup 1)\n"
      "or --discovery single-server (server 0 alone). Start them before the swarm; every process of the swarm\n"
      "is their client."};
  erc::cli::SwarmFlags swarm;
  int index = 0;
  erc::log::Level log_level = erc::log::Level::info;
  erc::cli::add_swarm_options(app, swarm, erc::cli::kHosts | erc::cli::kServerDiscovery);
  app.add_option("--index", index, "0: the server, 1: its backup (0: on the world's host, 1: on the first other host)")
      ->check(CLI::Range(0, erc::ids::kServerSlots - 1));
  erc::cli::add_log_level_option(app, log_level);
  if (const auto rc = erc::cli::parse_command_line(app, argc, argv)) return *rc;
  erc::log::setup("erc-discovery " + std::to_string(index), log_level);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    const int domain = swarm.domain;
    const erc::ids::Place place = erc::server_place_on(swarm.hosts_file, domain, index, swarm.discovery_mode());
    if (!erc::ids::port_slot_free(domain, place.port_slot)) {
      const int port = erc::ids::discovery_port(domain, place.port_slot);
      spdlog::error("DDS domain {}: the ports of discovery server {} ({}-{}) are taken on this host: "
                    "does another server run on this domain?",
                    domain, index, port, port + 1);
      return 2;
    }
    erc::dds::Participant server(domain, swarm.dds_profiles, "erc-discovery-" + std::to_string(index), place);
    open_channels_to_clients(server, domain, swarm_addresses(server, swarm.hosts_file));
    const erc::ids::ServerLocation at = erc::ids::server_location(domain, index, place.address);
    spdlog::info("discovery server {} of DDS domain {} listening on {}:{}", index, domain, at.address, at.port);
    while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  return 0;
}

// Past the participants' end, without Fast DDS's 100 ms at static teardown (dds_node.h).
int main(int argc, char** argv) { erc::dds::exit_process(run(argc, argv)); }
