// The start gate: a Fast DDS ChainingTransport around a participant's UDPv4 transport that holds
// what arrives while the participant is being created and hands it on once it exists.
//
// Why: Fast DDS 2.9.1 enables a participant by first announcing it (BuiltinProtocols::enable,
// called from RTPSParticipantImpl::enable) and only then registering its receivers; until then
// ReceiverResource::OnDataReceived drops every datagram. Peers that already run answer a new
// participant at once (their announcement, and their discovery writers' heartbeats), and those
// answers arrive within a millisecond: inside that window. The new participant then learns of
// each of them only at its next periodic announcement, and their endpoints' first heartbeats are
// lost too, so the discovery readers ask again after their fixed 70 ms. In a capture of the
// paper's 5-robot start the world missed 4 of the 5 agents' answers this way.
#pragma once

#include <cstdint>
#include <memory>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/rtps/transport/ChainingTransportDescriptor.h>

namespace erc::dds {

// Shared by a participant and its gated transports. Closed until open(): datagrams are kept in
// arrival order, at most kHeldBytes of them (as much as the profiles' socket receive buffer;
// further ones are dropped, as a full socket would).
class StartGate {
 public:
  static constexpr std::size_t kHeldBytes = 4 * 1024 * 1024;
  StartGate();
  ~StartGate();
  StartGate(const StartGate&) = delete;
  StartGate& operator=(const StartGate&) = delete;

  // Hands every kept datagram on, in order, from the calling thread; from then on datagrams go
  // straight through. Call once the participant's creation has returned (its receivers exist).
  void open();
  bool is_open() const;
  // Datagrams kept before open() (for tests and the log).
  std::uint64_t held_count() const;

  struct State;
  std::shared_ptr<State> state() const { return state_; }

 private:
  std::shared_ptr<State> state_;
};

struct StartGateDescriptor : public eprosima::fastdds::rtps::ChainingTransportDescriptor {
  StartGateDescriptor(std::shared_ptr<eprosima::fastdds::rtps::TransportDescriptorInterface> low_level,
                      std::shared_ptr<StartGate::State> gate);
  eprosima::fastdds::rtps::TransportInterface* create_transport() const override;

  std::shared_ptr<StartGate::State> gate;
};

// Wraps every UDP transport of `qos` (wrapped ones too: the fault transport) in the gate; the
// others (shared memory) stay as they are.
void install_start_gate(eprosima::fastdds::dds::DomainParticipantQos& qos, const StartGate& gate);

}  // namespace erc::dds
