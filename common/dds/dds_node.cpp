#include "common/dds/dds_node.h"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <random>
#include <set>

#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/log/StdoutErrConsumer.hpp>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <spdlog/spdlog.h>

#include "common/dds/fault_transport.h"
#include "common/dds/start_gate.h"

namespace erc::dds {

std::uint64_t new_incarnation() {
  std::random_device rd;
  std::uint64_t v = 0;
  while (v == 0) v = (static_cast<std::uint64_t>(rd()) << 32) ^ rd();
  return v;
}

namespace {
std::atomic<std::int64_t> g_clock_offset_ns{0};
}  // namespace

void set_wall_clock_offset_s(double offset_s) { g_clock_offset_ns = static_cast<std::int64_t>(offset_s * 1e9); }

std::int64_t wall_clock_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
             .count() +
         g_clock_offset_ns.load();
}

wire::Header HeaderStamper::next(std::int64_t step) { return wire::Header{incarnation_, ++seq_, step, wall_clock_ns()}; }

void exit_process(int code) {
  eprosima::fastdds::dds::Log::Flush();
  spdlog::apply_all([](const std::shared_ptr<spdlog::logger>& logger) { logger->flush(); });
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  std::_Exit(code);
}

namespace {

// Fast DDS's own warnings and errors go to stderr, as every program's log does (its default
// consumer writes them to stdout, into the JSON some programs print there).
void log_to_stderr() {
  namespace log = eprosima::fastdds::dds;
  log::Log::ClearConsumers();
  log::Log::RegisterConsumer(std::make_unique<log::StdoutErrConsumer>());
}

void load_profiles_once(const std::string& file) {
  static std::mutex mutex;
  static std::set<std::string> loaded;
  std::lock_guard<std::mutex> lock(mutex);
  if (loaded.empty()) log_to_stderr();
  if (loaded.count(file)) return;
  if (fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(file) !=
      ReturnCode_t::RETCODE_OK) {
    throw DdsError(file + ": cannot load DDS profiles (missing or invalid XML)");
  }
  loaded.insert(file);
}

// A discovery server's prefix is fixed by its identity alone (its clients must know it before
// they hear from it): "ERCDS" after the vendor id, then the identity.
eprosima::fastrtps::rtps::GuidPrefix_t server_prefix(std::uint32_t identity) {
  eprosima::fastrtps::rtps::GuidPrefix_t prefix;
  const std::uint8_t bytes[12] = {0x01, 0x0f, 'E', 'R', 'C', 'D', 'S', 0x00,
                                  static_cast<std::uint8_t>(identity), static_cast<std::uint8_t>(identity >> 8),
                                  static_cast<std::uint8_t>(identity >> 16), static_cast<std::uint8_t>(identity >> 24)};
  std::copy(std::begin(bytes), std::end(bytes), prefix.value);
  return prefix;
}

// Fast DDS's layout of a GUID prefix (vendor, host, process, participant), with the identity
// where Fast DDS puts the participant id. Bytes 4-7 are the process id's low 16 bits and 16
// random bits per participant, as Fast DDS does per process: a restarted robot (same identity)
// is a new participant.
eprosima::fastrtps::rtps::GuidPrefix_t guid_prefix(std::uint32_t identity) {
  if (const auto who = ids::decode(identity); who && who->role == ids::Role::kServer) return server_prefix(identity);
  eprosima::fastrtps::rtps::GuidPrefix_t prefix;
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  const std::size_t host_hash = std::hash<std::string>{}(host);
  const auto pid = static_cast<std::uint32_t>(::getpid());
  std::random_device random;
  const auto nonce = static_cast<std::uint16_t>(random());
  const std::uint8_t bytes[12] = {0x01, 0x0f,  // eProsima's vendor id
                                  static_cast<std::uint8_t>(host_hash), static_cast<std::uint8_t>(host_hash >> 8),
                                  static_cast<std::uint8_t>(pid), static_cast<std::uint8_t>(pid >> 8),
                                  static_cast<std::uint8_t>(nonce), static_cast<std::uint8_t>(nonce >> 8),
                                  static_cast<std::uint8_t>(identity), static_cast<std::uint8_t>(identity >> 8),
                                  static_cast<std::uint8_t>(identity >> 16), static_cast<std::uint8_t>(identity >> 24)};
  std::copy(std::begin(bytes), std::end(bytes), prefix.value);
  return prefix;
}

template <class Locators>
void set_address(Locators& list, const std::string& address) {
  for (auto& locator : list) {
    if (locator.kind == LOCATOR_KIND_UDPv4) eprosima::fastrtps::rtps::IPLocator::setIPv4(locator, address);
  }
}

bool uses_servers(const ids::Place& place) { return !place.servers.empty() || place.serves >= 0; }

// Server discovery: a client lists the servers, a server the other server, and is a SERVER.
// Returns whether the place uses the servers (false: simple discovery, nothing changed).
bool seat_discovery(fdds::DomainParticipantQos& qos, const ids::Place& place) {
  using eprosima::fastrtps::rtps::DiscoveryProtocol_t;
  if (!uses_servers(place)) return false;
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  discovery.discoveryProtocol = place.serves >= 0 ? DiscoveryProtocol_t::SERVER : DiscoveryProtocol_t::CLIENT;
  // A server keeps Fast DDS's default (450 ms) whatever the profile says for clients: its first ping of the
  // other server comes one period after it starts, and Fast DDS 2.9.1 asserts in it
  // (DiscoveryDataBase::server_acked_by_my_servers) when the server's own announcement is not in
  // its database yet. With 50 ms, 9 of 20 starts of 100 robots aborted a server that way.
  if (place.serves >= 0) {
    discovery.discoveryServer_client_syncperiod = eprosima::fastrtps::rtps::DiscoverySettings().discoveryServer_client_syncperiod;
  }
  discovery.m_DiscoveryServers.clear();
  for (const ids::ServerLocation& server : place.servers) {
    eprosima::fastrtps::rtps::Locator_t locator;
    locator.kind = LOCATOR_KIND_UDPv4;
    eprosima::fastrtps::rtps::IPLocator::setIPv4(locator, server.address);
    locator.port = static_cast<std::uint32_t>(server.port);
    if (server.identity == place.identity) {
      // A server must listen on its port exactly (Fast DDS refuses one moved to a free port).
      qos.wire_protocol().builtin.metatrafficUnicastLocatorList.clear();
      qos.wire_protocol().builtin.metatrafficUnicastLocatorList.push_back(locator);
      continue;
    }
    eprosima::fastdds::rtps::RemoteServerAttributes remote;
    remote.guidPrefix = server_prefix(server.identity);
    remote.metatrafficUnicastLocatorList.push_back(locator);
    discovery.m_DiscoveryServers.push_back(remote);
  }
  // Clients and servers announce to the servers only, never to the initial peers' ranges.
  qos.wire_protocol().builtin.initialPeersList.clear();
  return true;
}

// The UDPv4 transports of the profile get the place's initial peers' range (peers expand to
// port slots 0..range-1 of each address) and, on several hosts, the place's address in place of
// the profile's: the one interface bound, both unicast locators, and every host's address as an
// initial peer. The transport descriptors are copied (the profile's own stay as loaded).
void seat(fdds::DomainParticipantQos& qos, const ids::Place& place) {
  const bool servers = seat_discovery(qos, place);
  for (auto& descriptor : qos.transport().user_transports) {
    if (auto udp = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(descriptor)) {
      auto copy = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(*udp);
      copy->maxInitialPeersRange = static_cast<std::uint32_t>(place.peers_range);
      if (!place.address.empty()) copy->interfaceWhiteList = {place.address};
      descriptor = copy;
    }
  }
  if (place.address.empty()) return;
  auto& builtin = qos.wire_protocol().builtin;
  set_address(builtin.metatrafficUnicastLocatorList, place.address);
  set_address(qos.wire_protocol().default_unicast_locator_list, place.address);
  builtin.initialPeersList.clear();
  if (servers) return;
  for (const std::string& peer : place.peer_addresses) {
    eprosima::fastrtps::rtps::Locator_t locator;
    locator.kind = LOCATOR_KIND_UDPv4;
    eprosima::fastrtps::rtps::IPLocator::setIPv4(locator, peer);
    builtin.initialPeersList.push_back(locator);
  }
}

// Fast DDS's built-in DDS Security plugins: PKI-DH authentication, permissions, AES-GCM-GMAC.
void enable_security(fdds::DomainParticipantQos& qos, const security::Files& files) {
  auto& properties = qos.properties().properties();
  const auto set = [&](const std::string& key, const std::string& value) { properties.emplace_back(key, value); };
  // Fast DDS takes file:// URIs only.
  const auto file = [](const std::string& path) { return "file://" + std::filesystem::absolute(path).string(); };
  set("dds.sec.auth.plugin", "builtin.PKI-DH");
  set("dds.sec.auth.builtin.PKI-DH.identity_ca", file(files.identity_ca));
  set("dds.sec.auth.builtin.PKI-DH.identity_certificate", file(files.certificate));
  set("dds.sec.auth.builtin.PKI-DH.private_key", file(files.private_key));
  set("dds.sec.access.plugin", "builtin.Access-Permissions");
  set("dds.sec.access.builtin.Access-Permissions.permissions_ca", file(files.permissions_ca));
  set("dds.sec.access.builtin.Access-Permissions.governance", file(files.governance));
  set("dds.sec.access.builtin.Access-Permissions.permissions", file(files.permissions));
  set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

void check_domain(int domain_id) {
  try {
    ids::check_domain(domain_id);
  } catch (const std::invalid_argument& e) {
    throw DdsError(e.what());
  }
}

}  // namespace

int free_tool_slot(int domain_id) {
  check_domain(domain_id);
  for (int slot : ids::tool_slots()) {
    if (ids::port_slot_free(domain_id, slot)) return slot;
  }
  const std::vector<int> slots = ids::tool_slots();
  throw DdsError("every tool port slot of DDS domain " + std::to_string(domain_id) + " on this host is taken (" +
                 std::to_string(slots.size()) + " monitors or tools already run, ports " +
                 std::to_string(ids::discovery_port(domain_id, slots.back())) + "-" +
                 std::to_string(ids::discovery_port(domain_id, slots.front()) + 1) + "): stop one");
}

Participant::Participant(int domain_id, const std::string& profiles_file, const std::string& name,
                         const ids::Place& place, const std::string& participant_profile,
                         std::shared_ptr<LinkFaults> faults, const security::Files* secure) {
  check_domain(domain_id);
  // Taken ports are not fatal: Fast DDS then moves the participant to the next free ones, and its
  // peers still find it (it announces itself to them). In a domain whose ports lie in the
  // ephemeral range, any program's outgoing socket may hold one for a while.
  if (!ids::port_slot_free(domain_id, place.port_slot)) {
    const int port = ids::discovery_port(domain_id, place.port_slot);
    spdlog::warn("{}: its UDP ports {}-{} on DDS domain {} are taken{}; Fast DDS moves it to the next free ones", name, port,
                 port + 1, domain_id,
                 ids::in_ephemeral_range(port) ? " (they lie in the ephemeral range: domains 0-100 keep clear of it)"
                                               : " (another swarm on this domain and host?)");
  }
  load_profiles_once(profiles_file);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  // Never fall back to the library's default QoS: it multicasts on every interface.
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(participant_profile, qos) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("no DDS participant profile " + participant_profile + " in " + profiles_file);
  }
  qos.wire_protocol().participant_id = place.port_slot;
  qos.wire_protocol().prefix = guid_prefix(place.identity);
  seat(qos, place);
  if (faults) install_fault_transport(qos, std::move(faults));
  if (secure) enable_security(qos, *secure);
  qos.name(name);
  // What peers answer while Fast DDS is still enabling the participant waits at the gate
  // (common/dds/start_gate.h) instead of being dropped. Not with the discovery servers: there it
  // sped up no start (5 robots: 0.94 s either way) and slowed the 100-robot one (5 of 6 pairs).
  StartGate gate;
  if (!uses_servers(place)) install_start_gate(qos, gate);
  participant_ = factory->create_participant(domain_id, qos);
  if (participant_ == nullptr) {
    throw DdsError("cannot create DDS participant '" + name + "' on domain " +
                   std::to_string(domain_id) + " with profile " + participant_profile + " from " +
                   profiles_file);
  }
  gate.open();
  spdlog::debug("{}: {} datagrams held while the participant was created", name, gate.held_count());
  secure_ = secure != nullptr;
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    factory->delete_participant(participant_);
    throw DdsError("cannot create DDS publisher/subscriber for '" + name + "'");
  }
}

Participant::~Participant() {
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

namespace {
template <class Qos>
void set_partition_names(Qos& qos, const std::vector<std::string>& names) {
  qos.partition().clear();
  for (const std::string& name : names) qos.partition().push_back(name.c_str());
}
}  // namespace

fdds::Publisher* Participant::publisher_in(const std::vector<std::string>& names) {
  fdds::PublisherQos qos = fdds::PUBLISHER_QOS_DEFAULT;
  set_partition_names(qos, names);
  fdds::Publisher* p = participant_->create_publisher(qos);
  if (p == nullptr) throw DdsError("cannot create a DDS publisher in partitions");
  return p;
}

fdds::Subscriber* Participant::subscriber_in(const std::vector<std::string>& names) {
  fdds::SubscriberQos qos = fdds::SUBSCRIBER_QOS_DEFAULT;
  set_partition_names(qos, names);
  fdds::Subscriber* s = participant_->create_subscriber(qos);
  if (s == nullptr) throw DdsError("cannot create a DDS subscriber in partitions");
  return s;
}

fdds::Subscriber* Participant::any_partition_subscriber() {
  if (secure_) return subscriber_;
  if (any_subscriber_ == nullptr) any_subscriber_ = subscriber_in(kAnyPartitions);
  return any_subscriber_;
}

fdds::Publisher* Participant::any_partition_publisher() {
  if (secure_) return publisher_;
  if (any_publisher_ == nullptr) any_publisher_ = publisher_in(kAnyPartitions);
  return any_publisher_;
}

void set_partitions(fdds::Subscriber* subscriber, const std::vector<std::string>& names) {
  fdds::SubscriberQos qos = subscriber->get_qos();
  set_partition_names(qos, names);
  if (subscriber->set_qos(qos) != ReturnCode_t::RETCODE_OK) throw DdsError("Fast DDS refused a subscriber's new partitions");
}

fdds::Topic* Participant::topic_impl(const std::string& name, fdds::TypeSupport& type) {
  if (fdds::TopicDescription* existing = participant_->lookup_topicdescription(name)) {
    return static_cast<fdds::Topic*>(existing);
  }
  if (participant_->find_type(type.get_type_name()).empty() &&
      type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("cannot register type " + type.get_type_name());
  }
  fdds::Topic* t = participant_->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (t == nullptr) throw DdsError("cannot create topic " + name);
  return t;
}

// At debug level each match and unmatch is a line with its time of day: who found whom, when,
// in a start that takes long.
void MatchCounter::on_publication_matched(fdds::DataWriter* w,
                                          const fdds::PublicationMatchedStatus& s) {
  matched_ = s.current_count;
  spdlog::debug("writer on {} matched {} reader(s) ({:+d})", w->get_topic()->get_name(), s.current_count,
                s.current_count_change);
}

void MatchCounter::on_subscription_matched(fdds::DataReader* r,
                                           const fdds::SubscriptionMatchedStatus& s) {
  matched_ = s.current_count;
  spdlog::debug("reader on {} matched {} writer(s) ({:+d})", r->get_topicdescription()->get_name(), s.current_count,
                s.current_count_change);
}

}  // namespace erc::dds
