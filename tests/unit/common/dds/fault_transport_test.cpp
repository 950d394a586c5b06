// The fault transport against a real participant pair: one participant writes states best
// effort on loopback, the other receives them through the fault transport; the measured loss,
// delay and partition match the configured ones.
#include "common/dds/fault_transport.h"

#include <gtest/gtest.h>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <thread>
#include <vector>

#include "common/dds/dds_node.h"
#include "tests/unit/common/dds/unit_dds_domain.h"
#include "idl/erc_msgs.h"
#include "idl/erc_msgsPubSubTypes.h"

namespace erc::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

class Receiver : public fdds::DataReaderListener {
 public:
  void on_data_available(fdds::DataReader* reader) override {
    erc::msg::RobotState s;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&s, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const auto now = Clock::now().time_since_epoch();
      std::lock_guard<std::mutex> lock(mutex);
      arrivals.push_back({s.header().seq(), std::chrono::duration<double>(now).count() -
                                                static_cast<double>(s.header().stamp_ns()) * 1e-9});
    }
  }
  struct Arrival {
    std::uint64_t seq;
    double latency_s;
  };
  std::mutex mutex;
  std::vector<Arrival> arrivals;
};

struct Pair {
  // Robot 0's participant writes; robot 1's reads through `faults`. The reader knows the sender
  // from the identity in the datagrams' headers, as in a swarm.
  Pair(int domain, faults::NetworkFaults spec, std::function<double()> sim_now_s) {
    eprosima::fastrtps::LibrarySettingsAttributes lib;
    lib.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;  // both live in this process
    eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(lib);
    Scenario two;
    two.robots = {RobotSpec{0}, RobotSpec{1}};
    link = std::make_shared<LinkFaults>(std::move(spec), 1, endpoint_by_identity(two), std::move(sim_now_s), 1.0);
    writer_node = std::make_unique<Participant>(domain, unit_dds_profiles(), "robot-0",
                                                ids::robot_place(two.robot_ids(), 0));
    reader_node = std::make_unique<Participant>(domain, unit_dds_profiles(), "robot-1",
                                                ids::robot_place(two.robot_ids(), 1), "erc_loopback", link);
    writer_p = writer_node->get();
    reader_p = reader_node->get();
    type = fdds::TypeSupport(new erc::msg::RobotStatePubSubType());
    type.register_type(writer_p);
    type.register_type(reader_p);
    auto* wt = writer_p->create_topic("erc/test", type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    auto* rt = reader_p->create_topic("erc/test", type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    fdds::DataWriterQos wq = fdds::DATAWRITER_QOS_DEFAULT;
    wq.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
    wq.history().depth = 1;
    wq.data_sharing().off();
    fdds::DataReaderQos rq = fdds::DATAREADER_QOS_DEFAULT;
    rq.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
    rq.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
    rq.data_sharing().off();
    writer = writer_p->create_publisher(fdds::PUBLISHER_QOS_DEFAULT)->create_datawriter(wt, wq);
    reader = reader_p->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT)->create_datareader(rt, rq, &receiver);
  }
  // Both sides matched: the writer knows the reader and the reader the writer.
  bool matched(std::chrono::seconds limit) {
    const auto until = Clock::now() + limit;
    fdds::PublicationMatchedStatus w;
    fdds::SubscriptionMatchedStatus r;
    while (Clock::now() < until) {
      writer->get_publication_matched_status(w);
      reader->get_subscription_matched_status(r);
      if (w.current_count > 0 && r.current_count > 0) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }
  void write(std::uint64_t seq) {
    erc::msg::RobotState s;
    s.robot_id(0);
    s.header().seq(seq);
    s.header().stamp_ns(std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count());
    writer->write(&s);
  }

  std::shared_ptr<LinkFaults> link;
  std::unique_ptr<Participant> writer_node, reader_node;  // delete what was made on them
  fdds::DomainParticipant* writer_p = nullptr;
  fdds::DomainParticipant* reader_p = nullptr;
  fdds::TypeSupport type;
  fdds::DataWriter* writer = nullptr;
  fdds::DataReader* reader = nullptr;
  Receiver receiver;
};

faults::NetworkFaults robot_links(double loss, double delay_ms, double jitter_ms) {
  faults::NetworkFaults f;
  f.seed = 3;
  faults::LinkRule r;
  r.from = faults::EndpointSet::of({0});
  r.to = faults::EndpointSet::of({1});
  r.loss = loss;
  r.delay_ms = delay_ms;
  r.jitter_ms = jitter_ms;
  f.links.push_back(r);
  return f;
}

TEST(FaultTransport, SenderIdentityFromTheHeader) {
  std::uint8_t m[20] = {'R', 'T', 'P', 'S', 2, 3, 1, 15, 1, 15, 7, 7, 1, 2, 3, 4, 0x2a, 0x01, 0, 0};
  EXPECT_EQ(rtps_sender_identity(m, sizeof m), 0x12au);
  EXPECT_FALSE(rtps_sender_identity(m, 19));
  m[0] = 'X';
  EXPECT_FALSE(rtps_sender_identity(m, sizeof m));
}

// An RTPS message of the participant above, with submessages appended little endian.
struct RtpsMessage {
  // From an array: g++ 12 warns (falsely) of an uninitialized read for the list in place.
  static constexpr std::array<std::uint8_t, 20> kHeader{
      'R', 'T', 'P', 'S', 2, 3, 1, 15, 1, 15, 7, 7, 1, 2, 3, 4, 0x2a, 0x01, 0, 0};
  std::vector<std::uint8_t> bytes{kHeader.begin(), kHeader.end()};
  void submessage(std::uint8_t id, std::vector<std::uint8_t> body) {
    bytes.insert(bytes.end(), {id, 0x01, static_cast<std::uint8_t>(body.size()), static_cast<std::uint8_t>(body.size() >> 8)});
    bytes.insert(bytes.end(), body.begin(), body.end());
  }
  // DATA of writer entity {0, 0, writer, kind} (2: a user writer, 0xc2: a builtin one) with
  // sequence number `sn` and a 4-byte payload.
  void data(std::uint8_t writer, std::uint32_t sn, std::uint8_t kind = 2) {
    submessage(0x15, {0, 0, 16, 0, 0, 0, 0, 0, 0, 0, writer, kind, 0, 0, 0, 0, static_cast<std::uint8_t>(sn),
                      static_cast<std::uint8_t>(sn >> 8), 0, 0, 0, 1, 0, 0});
  }
  void heartbeat(std::uint8_t writer) {
    submessage(0x07, {0, 0, 0, 0, 0, 0, writer, 2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 9, 0, 0, 0, 1, 0, 0, 0});
  }
  RtpsSamples samples() const { return rtps_samples(bytes.data(), bytes.size()); }
};

TEST(FaultTransport, ReadsTheWriterAndSequenceOfEachData) {
  RtpsMessage m;
  m.submessage(0x09, {1, 2, 3, 4, 5, 6, 7, 8});  // INFO_TS
  m.data(3, 300);
  m.data(4, 7);
  m.heartbeat(5);
  const RtpsSamples s = m.samples();
  ASSERT_EQ(s.data.size(), 2u);
  EXPECT_EQ(s.data[0].sequence, 300);
  EXPECT_EQ(s.data[0].writer.entity, (std::array<std::uint8_t, 4>{0, 0, 3, 2}));
  EXPECT_EQ(s.data[0].writer.prefix[0], 1);
  EXPECT_EQ(s.data[1].sequence, 7);
  ASSERT_EQ(s.heartbeats.size(), 1u);
  EXPECT_EQ(s.heartbeats[0].entity[2], 5);
  // A submessage longer than what is left ends the reading; no RTPS, nothing.
  RtpsMessage cut = m;
  cut.bytes.resize(cut.bytes.size() - 3);
  EXPECT_EQ(cut.samples().data.size(), 2u);
  EXPECT_TRUE(cut.samples().heartbeats.empty());
  m.bytes[0] = 'X';
  EXPECT_TRUE(m.samples().data.empty());
}

// The rule of Fast DDS's best-effort reader: a sample below the newest taken from its writer is
// overtaken; the same number again is a copy; a reliable writer's late sample is a repair.
TEST(FaultTransport, OvertakenIsOlderThanTheNewestOfItsBestEffortWriter) {
  NewestSamples newest;
  const auto of = [](std::uint8_t writer, std::uint32_t sn) {
    RtpsMessage m;
    m.data(writer, sn);
    return m.samples();
  };
  EXPECT_FALSE(newest.overtaken(of(3, 5)));
  EXPECT_TRUE(newest.overtaken(of(3, 4)));
  EXPECT_FALSE(newest.overtaken(of(3, 5)));  // a copy
  EXPECT_FALSE(newest.overtaken(of(4, 1)));  // another writer
  EXPECT_FALSE(newest.overtaken(of(3, 6)));
  RtpsMessage both;  // one newer sample in the datagram: handed on for it
  both.data(3, 2);
  both.data(4, 2);
  EXPECT_FALSE(newest.overtaken(both.samples()));
  RtpsMessage reliable;
  reliable.heartbeat(3);
  EXPECT_FALSE(newest.overtaken(reliable.samples()));
  EXPECT_FALSE(newest.overtaken(of(3, 1)));
}

// The swarm's messages are DATA of best-effort user writers. Discovery (builtin writers),
// heartbeats, acknowledgements and the DATA of a writer heard sending heartbeats (reliable) are
// not; an encrypted datagram cannot be told apart and counts.
TEST(FaultTransport, MessagesOfTheSwarmAreBestEffortUserData) {
  SwarmMessages messages;
  const auto is_message = [&](const RtpsMessage& m) { return messages.is_message(m.samples()); };
  RtpsMessage state;
  state.data(3, 1);
  EXPECT_TRUE(is_message(state));
  RtpsMessage announcement;
  announcement.data(1, 1, 0xc2);
  EXPECT_FALSE(is_message(announcement));
  RtpsMessage heartbeat;
  heartbeat.heartbeat(4);
  EXPECT_FALSE(is_message(heartbeat));
  RtpsMessage control;  // of writer 4, reliable since its heartbeat
  control.data(4, 1);
  EXPECT_FALSE(is_message(control));
  RtpsMessage acknack;  // readerId, writerId, an empty sequence number set, count
  acknack.submessage(0x06, {0, 0, 3, 7, 0, 0, 3, 2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0});
  EXPECT_FALSE(is_message(acknack));
  RtpsMessage secure;  // SEC_PREFIX: the transformation's id and its data
  secure.submessage(0x31, {0, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0, 0, 0, 0, 0, 0});
  EXPECT_TRUE(is_message(secure));
  EXPECT_TRUE(is_message(state));
}

// The link counts are the run's messages: what comes at simulated time 0 (the start-up) or is no
// message of the swarm gets its fate but is not counted; the counts go on when the faults change.
TEST(FaultTransport, LinkCountsCountTheRunsMessages) {
  double sim_s = 0.0;
  LinkFaults link(robot_links(1.0, 0.0, 0.0), 1, [](std::uint32_t) { return std::optional<int>(0); },
                  [&] { return sim_s; }, 1.0);
  const auto fate_of = [&](const RtpsMessage& m) {
    const std::optional<LinkFaults::DatagramFate> d = link.on_datagram(0x12a, m.bytes.data(), m.bytes.size());
    EXPECT_TRUE(d);
    return d.value_or(LinkFaults::DatagramFate{});
  };
  RtpsMessage state;
  state.data(3, 1);
  RtpsMessage heartbeat;
  heartbeat.heartbeat(4);
  LinkFaults::DatagramFate d = fate_of(state);
  EXPECT_FALSE(d.fate.arrives());
  EXPECT_FALSE(d.counted);
  EXPECT_TRUE(link.counts().empty());
  sim_s = 0.05;
  d = fate_of(heartbeat);
  EXPECT_FALSE(d.fate.arrives());
  EXPECT_FALSE(d.counted);
  EXPECT_TRUE(fate_of(state).counted);
  link.replace(robot_links(0.0, 0.0, 0.0));
  RtpsMessage newer, older;
  newer.data(3, 5);
  older.data(3, 4);
  d = fate_of(newer);
  EXPECT_TRUE(d.fate.arrives());
  EXPECT_FALSE(link.on_arrival(d));
  EXPECT_TRUE(link.on_arrival(fate_of(older)));
  const faults::LinkCounts c = link.counts().at({0, 1});
  EXPECT_EQ(c.sent, 3u);
  EXPECT_EQ(c.dropped, 1u);
  EXPECT_EQ(c.delivered, 1u);
  EXPECT_EQ(c.overtaken, 1u);
}

std::vector<double> latencies(const std::vector<Receiver::Arrival>& a) {
  std::vector<double> l;
  for (const auto& x : a) l.push_back(x.latency_s);
  std::sort(l.begin(), l.end());
  return l;
}

double quantile(const std::vector<double>& sorted, double q) {
  return sorted[static_cast<std::size_t>(q * static_cast<double>(sorted.size() - 1))];
}

// Writes n states 2 ms apart and waits for the last to arrive.
std::vector<Receiver::Arrival> send_states(Pair& pair, int n) {
  EXPECT_TRUE(pair.matched(std::chrono::seconds(5)));
  for (int i = 1; i <= n; ++i) {
    pair.write(i);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  std::lock_guard<std::mutex> lock(pair.receiver.mutex);
  return pair.receiver.arrivals;
}

TEST(FaultTransport, LossAndDelayOnRealDatagrams) {
  Pair pair(unit_dds_domain(0), robot_links(0.2, 30.0, 0.0), [] { return 1.0; });
  const int n = 1000;
  const std::vector<Receiver::Arrival> a = send_states(pair, n);
  // 20 % of the data datagrams lost: 800 +- 5 sd (sd = 12.6).
  EXPECT_NEAR(static_cast<double>(a.size()), 800.0, 63.0);
  ASSERT_FALSE(a.empty());
  // Never early; late only by loopback and scheduling (a loaded machine adds some outliers).
  const std::vector<double> l = latencies(a);
  EXPECT_GE(l.front(), 0.030);
  EXPECT_LT(quantile(l, 0.5), 0.033);
  EXPECT_LT(quantile(l, 0.9), 0.040);
  // Discovery shares the link, but only the states are messages of the swarm.
  const faults::LinkCounts c = pair.link->counts().at({0, 1});
  EXPECT_EQ(c.sent, static_cast<std::uint64_t>(n));
  EXPECT_NEAR(static_cast<double>(c.dropped) / c.sent, 0.2, 0.04);
  EXPECT_EQ(c.delivered + c.dropped, c.sent);
}

// Jitter reorders datagrams, and Fast DDS 2.9.1's best-effort reader takes a sample only if it
// is newer than every sample it has seen from that writer (WriterProxy::received_change_set
// marks the ones in between lost): on a best-effort topic, reordering turns into loss. The
// transport reads each datagram's DATA and counts those as overtaken, by the simulated runs' rule.
TEST(FaultTransport, JitterReordersAndBestEffortDropsTheOvertaken) {
  Pair pair(unit_dds_domain(1), robot_links(0.0, 30.0, 10.0), [] { return 1.0; });
  const int n = 1000;
  const std::vector<Receiver::Arrival> a = send_states(pair, n);
  ASSERT_GT(a.size(), 50u);
  EXPECT_LT(a.size(), static_cast<std::size_t>(0.8 * n));
  for (std::size_t i = 1; i < a.size(); ++i) ASSERT_GT(a[i].seq, a[i - 1].seq);
  const std::vector<double> l = latencies(a);
  EXPECT_GE(l.front(), 0.020);  // 30 - 10 ms at the earliest
  EXPECT_LT(quantile(l, 0.9), 0.045);
  const faults::LinkCounts c = pair.link->counts().at({0, 1});
  EXPECT_EQ(c.dropped, 0u);  // the transport handed on everything, Fast DDS dropped the late
  EXPECT_EQ(c.delivered + c.overtaken, c.sent);
  // What the reader did not take is what the transport counted overtaken (within a few the
  // reader missed otherwise).
  EXPECT_GT(c.overtaken, static_cast<std::uint64_t>(n) - a.size() - 20);
  EXPECT_LE(c.overtaken, static_cast<std::uint64_t>(n) - a.size());
}

TEST(FaultTransport, PartitionCutsDataUntilItHeals) {
  std::atomic<double> sim_s{0.0};
  faults::NetworkFaults f;
  faults::Partition p;
  p.groups = {{0}, {1}};
  p.window = {1.0, 2.0};
  f.partitions.push_back(p);
  Pair pair(unit_dds_domain(2), f, [&] { return sim_s.load(); });
  ASSERT_TRUE(pair.matched(std::chrono::seconds(5)));
  const auto received = [&] {
    std::lock_guard<std::mutex> lock(pair.receiver.mutex);
    return pair.receiver.arrivals.size();
  };
  pair.write(1);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(received(), 1u);
  sim_s = 1.5;
  for (int i = 2; i <= 50; ++i) {
    pair.write(i);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(received(), 1u);
  sim_s = 2.5;
  pair.write(51);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(received(), 2u);
  EXPECT_GT(pair.link->counts().at({0, 1}).partitioned, 48u);
}

TEST(FaultTransport, WantedInEveryRealtimeRun) {
  Scenario s;
  for (int id = 0; id < 100; ++id) s.robots.push_back(RobotSpec{id});
  EXPECT_FALSE(wants_fault_transport(s));  // lockstep: faults in simulated time
  s.run.clock = ClockMode::kRealtime;
  EXPECT_TRUE(wants_fault_transport(s));   // for live faults too, at any swarm size
}

TEST(FaultTransport, EndpointsAreTheWorldAndTheScenariosRobots) {
  Scenario s;
  s.robots = {RobotSpec{3}, RobotSpec{70}, RobotSpec{500}};
  const auto endpoint = endpoint_by_identity(s);
  EXPECT_EQ(endpoint(ids::encode({ids::Role::kWorld})), faults::kWorld);
  EXPECT_EQ(endpoint(ids::encode({ids::Role::kRobot, 500})), 500);
  EXPECT_EQ(endpoint(ids::encode({ids::Role::kRobot, 70})), 70);
  EXPECT_FALSE(endpoint(ids::encode({ids::Role::kRobot, 4})));  // not in this swarm
  EXPECT_FALSE(endpoint(ids::encode({ids::Role::kTool})));
  EXPECT_FALSE(endpoint(0));  // a foreign participant, Fast DDS's first id
  EXPECT_FALSE(endpoint(1));
}

}  // namespace
}  // namespace erc::dds
