// The start gate: what a transport receives before the gate opens is held, then handed on in
// arrival order (also what arrives while the held ones are handed on); and, with real
// participants, a new participant finds a running peer from that peer's immediate answer, not
// from its next periodic announcement.
#include "common/dds/start_gate.h"

#include <gtest/gtest.h>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/transport/ChainingTransport.h>
#include <fastdds/rtps/transport/TransportReceiverInterface.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "common/dds/dds_node.h"
#include "common/participant_ids.h"
#include "common/scenario.h"
#include "idl/erc_msgsPubSubTypes.h"
#include "tests/unit/common/dds/unit_dds_domain.h"

namespace erc::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastdds::rtps;
using eprosima::fastrtps::rtps::Locator_t;
using eprosima::fastrtps::rtps::octet;
using Clock = std::chrono::steady_clock;

// Records the first byte of each datagram handed on; optionally feeds one more datagram into
// the transport while the first is being handed on (one that arrives during the flush).
class Recorder : public rtps::TransportReceiverInterface {
 public:
  void OnDataReceived(const octet* data, uint32_t size, const Locator_t&, const Locator_t&) override {
    if (size > 0) seen.push_back(data[0]);
    if (inject_into != nullptr) {
      rtps::ChainingTransport* t = inject_into;
      inject_into = nullptr;
      const octet late = 9;
      t->receive(this, &late, 1, Locator_t(), Locator_t());
    }
  }
  std::vector<int> seen;
  rtps::ChainingTransport* inject_into = nullptr;
};

std::unique_ptr<rtps::ChainingTransport> gated_transport(const StartGate& gate) {
  StartGateDescriptor d(std::make_shared<rtps::UDPv4TransportDescriptor>(), gate.state());
  return std::unique_ptr<rtps::ChainingTransport>(static_cast<rtps::ChainingTransport*>(d.create_transport()));
}

void feed(rtps::ChainingTransport& t, Recorder& r, octet first_byte) {
  t.receive(&r, &first_byte, 1, Locator_t(), Locator_t());
}

TEST(StartGate, HoldsUntilOpenThenHandsOnInOrder) {
  StartGate gate;
  auto t = gated_transport(gate);
  Recorder r;
  feed(*t, r, 1);
  feed(*t, r, 2);
  feed(*t, r, 3);
  EXPECT_TRUE(r.seen.empty());
  EXPECT_FALSE(gate.is_open());
  EXPECT_EQ(gate.held_count(), 3u);
  r.inject_into = t.get();  // a datagram arrives while the first held one is handed on
  gate.open();
  EXPECT_TRUE(gate.is_open());
  EXPECT_EQ(r.seen, (std::vector<int>{1, 2, 3, 9}));
  feed(*t, r, 4);  // open: straight through
  EXPECT_EQ(r.seen, (std::vector<int>{1, 2, 3, 9, 4}));
  EXPECT_EQ(gate.held_count(), 4u);
}

TEST(StartGate, KeepsAtMostItsLimit) {
  StartGate gate;
  auto t = gated_transport(gate);
  Recorder r;
  std::vector<octet> datagram(1024);
  const std::size_t fit = StartGate::kHeldBytes / datagram.size();
  for (std::size_t i = 0; i < fit + 10; ++i) {
    datagram[0] = static_cast<octet>(i % 200);
    t->receive(&r, datagram.data(), static_cast<uint32_t>(datagram.size()), Locator_t(), Locator_t());
  }
  gate.open();
  EXPECT_EQ(r.seen.size(), fit);  // the first ones, the rest dropped
  EXPECT_EQ(r.seen.front(), 0);
  EXPECT_EQ(r.seen.back(), static_cast<int>((fit - 1) % 200));
}

TEST(StartGate, AClosedChannelGetsNothingThatWasHeld) {
  StartGate gate;
  auto t = gated_transport(gate);
  Recorder r;
  feed(*t, r, 1);
  t->CloseInputChannel(Locator_t());  // (never opened: the low-level transport just says no)
  gate.open();
  EXPECT_TRUE(r.seen.empty());
}

// A peer that announces itself once at its start and then only every 5 s: a participant that
// misses its answer would find it only at that next announcement.
fdds::DomainParticipant* quiet_peer(int domain, const ids::Place& place) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile("erc_loopback", qos) != ReturnCode_t::RETCODE_OK) return nullptr;
  qos.wire_protocol().participant_id = place.port_slot;
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  discovery.leaseDuration = eprosima::fastrtps::Duration_t(30, 0);
  discovery.leaseDuration_announcementperiod = eprosima::fastrtps::Duration_t(5, 0);
  discovery.initial_announcements.count = 1;
  return factory->create_participant(domain, qos);
}

TEST(StartGate, ANewParticipantFindsARunningPeerAtOnce) {
  eprosima::fastrtps::LibrarySettingsAttributes lib;
  lib.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;  // both live in this process
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(lib);
  const int domain = unit_dds_domain(20);
  Scenario two;
  two.robots = {RobotSpec{0}, RobotSpec{1}};
  ASSERT_EQ(fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(unit_dds_profiles()),
            ReturnCode_t::RETCODE_OK);
  fdds::DomainParticipant* peer = quiet_peer(domain, ids::robot_place(two.robot_ids(), 0));
  ASSERT_NE(peer, nullptr);
  fdds::TypeSupport type(new erc::msg::RobotStatePubSubType());
  type.register_type(peer);
  auto* peer_topic = peer->create_topic("erc/gate_test", type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  fdds::DataWriterQos wq = fdds::DATAWRITER_QOS_DEFAULT;
  wq.data_sharing().off();
  fdds::DataWriter* writer = peer->create_publisher(fdds::PUBLISHER_QOS_DEFAULT)->create_datawriter(peer_topic, wq);
  ASSERT_NE(writer, nullptr);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // its one early announcement is past

  const auto start = Clock::now();
  double matched_after_s = -1.0;
  {
    Participant fresh(domain, unit_dds_profiles(), "robot-1", ids::robot_place(two.robot_ids(), 1));
    type.register_type(fresh.get());
    auto* topic = fresh.get()->create_topic("erc/gate_test", type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    fdds::DataReaderQos rq = fdds::DATAREADER_QOS_DEFAULT;
    rq.data_sharing().off();
    fdds::DataReader* reader = fresh.subscriber()->create_datareader(topic, rq);
    ASSERT_NE(reader, nullptr);
    fdds::SubscriptionMatchedStatus status;
    while (Clock::now() - start < std::chrono::seconds(4)) {
      reader->get_subscription_matched_status(status);
      if (status.current_count > 0) {
        matched_after_s = std::chrono::duration<double>(Clock::now() - start).count();
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    fresh.get()->delete_contained_entities();
  }
  peer->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(peer);
  // The peer's next announcement is 5 s away: finding it within 1 s takes its immediate answer.
  EXPECT_GE(matched_after_s, 0.0) << "no match within 4 s";
  EXPECT_LT(matched_after_s, 1.0);
}

}  // namespace
}  // namespace erc::dds
