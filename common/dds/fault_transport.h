// Network faults on real datagrams: a Fast DDS ChainingTransport around the participant's UDPv4
// transport that applies the fault model (common/fault_model.h) to every datagram it receives,
// discovery included, so a partition also stops discovery and a healed one must rediscover.
//
// Faults are applied where a datagram arrives, because only there are both ends of the link
// known: the receiver is this participant, the sender is named in the RTPS header (its GUID
// prefix, whose bytes 8-11 carry the sender's identity: common/participant_ids.h). A delayed
// datagram is kept and handed to Fast DDS later by one delivery thread per transport.
// Datagrams from participants that are no endpoint of the model (monitors, the fault tool)
// pass untouched. Shared memory and data sharing bypass every transport: faulted participants
// must have them off (the default profiles do).
//
// The link counts count the swarm's messages as the simulated runs do, one per sample: the
// datagrams with DATA of a best-effort user topic (a realtime run's states, sensors and commands)
// received once the run has begun (simulated time above 0). Discovery, the reliable control
// topics with their heartbeats and acknowledgements, and the start-up's handshake (the start,
// which the world repeats every 20 ms and the agents answer until all have it, and which the
// simulated runs let through at once) share the links and their faults but are counted nowhere:
// on the world's links they were most of the datagrams (a 20 s run of the safe pentagon: 1,100
// to 1,600 a link for about 400 samples), and counted they made the shares incomparable with the
// simulated runs'.
//
// Delays reorder datagrams, and Fast DDS's best-effort reader takes a sample only if its
// sequence number is above every one it has taken from that writer: a sample overtaken by a
// newer one is lost. The transport counts those as the model's `overtaken`, by the rule the
// simulated runs' inbox applies (agent/peer_inbox.h): it reads the DATA submessages of each
// datagram it hands on and keeps the highest sequence number handed on per writer. The
// overtaken datagram is still handed on (Fast DDS drops it). Writers that send HEARTBEATs are
// reliable: their readers take a late sample (a repair), so their DATA is never overtaken.
// A secure swarm encrypts its submessages: no DATA can be read, nothing counts as overtaken, and
// each encrypted datagram counts as a message.
#pragma once

#include <array>
#include <compare>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <utility>
#include <vector>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/rtps/transport/ChainingTransportDescriptor.h>

#include "common/fault_model.h"
#include "common/scenario.h"

namespace erc::dds {

// An RTPS writer: its participant's GUID prefix and its entity id (bytes as on the wire).
struct RtpsWriter {
  std::array<std::uint8_t, 12> prefix{};
  std::array<std::uint8_t, 4> entity{};
  auto operator<=>(const RtpsWriter&) const = default;
};

// What of a datagram's submessages decides whether it is a message of the swarm and whether it
// is overtaken: each DATA's writer and sequence number, the writers that send a HEARTBEAT in it,
// and whether any submessage is encrypted (SEC_PREFIX, SRTPS_PREFIX).
struct RtpsSamples {
  struct Data {
    RtpsWriter writer;
    std::int64_t sequence = 0;
  };
  std::vector<Data> data;
  std::vector<RtpsWriter> heartbeats;
  bool encrypted = false;
};
// Reads the submessages of the RTPS message `data` (the writers' prefix is the header's, or an
// INFO_SRC's); stops at the first one that does not fit. Nothing for a datagram that is no RTPS.
RtpsSamples rtps_samples(const std::uint8_t* data, std::size_t size);

// The highest sequence number handed on per writer, and which writers are reliable; judges
// datagrams in the order they are handed on. Not thread-safe.
class NewestSamples {
 public:
  // Whether a datagram carrying `samples` is overtaken: it has DATA of best-effort writers below
  // what was handed on from their writer before, and none above. Records what is above. DATA
  // equal to the highest is a copy (a participant's announcement is sent again with its number).
  bool overtaken(const RtpsSamples& samples);

 private:
  std::map<RtpsWriter, std::int64_t> highest_;
  std::set<RtpsWriter> reliable_;
};

// Which received datagrams are messages of the swarm: those with DATA of a user writer (not a
// builtin one: discovery) that has not been heard sending a HEARTBEAT (reliable), and the
// encrypted ones, which cannot be told apart. Judges datagrams in the order they are received,
// before their faults. Not thread-safe.
class SwarmMessages {
 public:
  bool is_message(const RtpsSamples& samples);

 private:
  std::set<RtpsWriter> reliable_;
};

// The model of one participant's incoming links, shared by its transport and its node (which
// reads the counts and may change the faults while the run goes on). Thread-safe.
class LinkFaults {
 public:
  // self: this participant's endpoint (faults::kWorld or a robot id). endpoint_of: the endpoint
  // of a sender's identity code, or nullopt for one that is not on the model's links.
  // sim_now_s: the run's simulated time now (the model's windows are in simulated time).
  // time_scale: simulated seconds per wall second (a delay of d simulated seconds waits
  // d / time_scale on the wall clock).
  LinkFaults(faults::NetworkFaults faults, int self,
             std::function<std::optional<int>(std::uint32_t identity)> endpoint_of,
             std::function<double()> sim_now_s, double time_scale);

  // The fate of the RTPS message `data` from the participant whose identity code is `sender`,
  // counted when it is a message of the swarm (SwarmMessages) and the run has begun; nullopt when
  // the sender is not on the model's links. The delays are in wall seconds.
  struct DatagramFate {
    faults::Fate fate;
    int from = 0;
    bool counted = false;
    RtpsSamples samples;  // read once, where it is received
  };
  std::optional<DatagramFate> on_datagram(std::uint32_t sender, const std::uint8_t* data, std::size_t size);
  // The first copy (faults::Fate::first_copy) of the datagram on_datagram decided as `d` is
  // handed to Fast DDS now: true when it is overtaken, counted as such if it was counted.
  bool on_arrival(const DatagramFate& d);

  // Replaces the faults from now on (live control); the link streams start again from the seed.
  void replace(faults::NetworkFaults faults);
  std::map<std::pair<int, int>, faults::LinkCounts> counts() const;
  int self() const { return self_; }

 private:
  const int self_;
  const std::function<std::optional<int>(std::uint32_t)> endpoint_of_;
  const std::function<double()> sim_now_s_;
  const double time_scale_;
  mutable std::mutex mutex_;
  faults::FaultModel model_;
  // Kept when the faults change: the counts since the start, what was heard and taken.
  std::map<std::pair<int, int>, faults::LinkCounts> counts_;
  SwarmMessages messages_;
  NewestSamples newest_;
};

// The fault model's endpoint of a sender's identity code: faults::kWorld for the world, the id of
// one of the scenario's robots; nullopt for anything else (monitors, tools, foreign participants).
std::function<std::optional<int>(std::uint32_t identity)> endpoint_by_identity(const Scenario& scenario);
// Whether a participant of `scenario` gets the fault transport: in realtime runs, always (planned
// faults, and live ones erc-fault may set); lockstep runs apply faults in simulated time.
bool wants_fault_transport(const Scenario& scenario);

// The sender's identity code in an RTPS message's header (its GUID prefix's bytes 8-11), or
// nullopt if `data` is no RTPS message.
std::optional<std::uint32_t> rtps_sender_identity(const std::uint8_t* data, std::size_t size);

// Put in DomainParticipantQos::transport().user_transports in place of the UDPv4 descriptor it
// wraps (Fast DDS 2.9.1's XML cannot name a chaining transport).
struct FaultTransportDescriptor : public eprosima::fastdds::rtps::ChainingTransportDescriptor {
  FaultTransportDescriptor(std::shared_ptr<eprosima::fastdds::rtps::TransportDescriptorInterface> udp,
                           std::shared_ptr<LinkFaults> faults);
  eprosima::fastdds::rtps::TransportInterface* create_transport() const override;

  std::shared_ptr<LinkFaults> faults;
};

// Wraps every UDPv4 transport of `qos` (a participant's, from the XML profiles) in the fault
// transport. Throws std::invalid_argument if the participant has no UDPv4 transport or has a
// transport that would bypass faults (shared memory, builtin transports).
void install_fault_transport(eprosima::fastdds::dds::DomainParticipantQos& qos, std::shared_ptr<LinkFaults> faults);

}  // namespace erc::dds
