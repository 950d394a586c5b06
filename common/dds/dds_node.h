// The DDS edge: participants created from the project's XML profiles, typed writers and
// readers that hand samples to a callback. Nothing else in the project includes Fast DDS.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "common/participant_ids.h"
#include "common/wire/wire.h"
#include "common/security/security.h"

namespace erc::dds {

namespace fdds = eprosima::fastdds::dds;

class LinkFaults;  // fault_transport.h

class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Topic names of the wire contract (idl/README.md).
inline constexpr const char* kStateTopic = "erc/state";
// In a plain swarm a robot's states go in a DDS partition of their own, and an agent's state
// reader lists the partitions of the other robots (with a communication range,
// sensing.comm_range_m, of those near it: a state reaches only those). Readers that want every
// robot (monitors, tools) list kAnyPartitions.
inline std::string state_partition(int robot_id) { return "r" + std::to_string(robot_id); }
inline const std::vector<std::string> kAnyPartitions = {"", "*"};  // "": writers in no partition
// A subscriber with no robot near lists this one, which no writer uses (an empty list would be
// the default partition).
inline constexpr const char* kNoPartition = "-";
// A robot's sensors (odometry, scan, radio) go in one sample a step on a topic of its own,
// "erc/sensors/<id>": each agent then receives only its own. (A content filter on one shared topic
// was measured 3x slower in lockstep, a shared topic read by everyone 1.3x slower; odometry and
// scan as two samples cost a sample, its datagram and its share of heartbeats per robot and step.)
inline constexpr const char* kSensorsTopic = "erc/sensors";
inline std::string robot_topic(const char* base, int robot_id) {
  return std::string(base) + "/" + std::to_string(robot_id);
}
inline constexpr const char* kCommandTopic = "erc/command";
inline constexpr const char* kWorldStatusTopic = "erc/world_status";
// The world's status again, but only when what the agents act on changes: the phase (the end),
// the outcome, the robots lost. Agents read this one: the status of every step, sent to every
// agent, was a seventh of a 100-robot lockstep step (datagram, heartbeat, acknowledgement).
inline constexpr const char* kWorldEventsTopic = "erc/world_events";

// Random per process start; never 0.
std::uint64_t new_incarnation();
// CLOCK_REALTIME in nanoseconds, for message stamps.
std::int64_t wall_clock_ns();
// Shifts this process's wall_clock_ns() (tests: a host whose clock is off).
void set_wall_clock_offset_s(double offset_s);

// Stamps headers: the writer's incarnation, its next seq, the step, the wall clock.
class HeaderStamper {
 public:
  explicit HeaderStamper(std::uint64_t incarnation) : incarnation_(incarnation) {}
  wire::Header next(std::int64_t step);

 private:
  std::uint64_t incarnation_;
  std::uint64_t seq_ = 0;
};

// Ends the process with `code` once its participants are gone: flushes Fast DDS's log, spdlog
// and the standard streams, then skips the static destructors, where Fast DDS 2.9.1's
// DomainParticipantFactory sleeps 100 ms before it stops its log thread (every process of a
// lockstep run paid it at exit). Call it from main with what main would return.
[[noreturn]] void exit_process(int code);

// The first tool slot (common/participant_ids.h) whose ports on `domain_id` are free on this
// host (monitors, erc-fault). Throws DdsError when all are taken.
int free_tool_slot(int domain_id);

class Participant {
 public:
  // Loads `profiles_file` (once per process) and creates a participant from
  // `participant_profile` on `domain_id` in `place` (common/participant_ids.h): its ports, its
  // identity, its initial peers' range. Throws DdsError with the reason, also when the place's
  // ports are taken (another swarm on the domain).
  // With `faults`, every datagram it receives passes the fault transport (fault_transport.h).
  // With `secure`, it authenticates with the member's certificate and enforces the swarm's
  // governance and permissions (common/security/security.h); security::join first.
  Participant(int domain_id, const std::string& profiles_file, const std::string& name, const ids::Place& place,
              const std::string& participant_profile = "erc_loopback", std::shared_ptr<LinkFaults> faults = nullptr,
              const security::Files* secure = nullptr);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  // The topic `name` of type T (a fastddsgen PubSubType), registered once.
  template <class PubSubType>
  fdds::Topic* topic(const std::string& name) {
    fdds::TypeSupport type(new PubSubType());
    return topic_impl(name, type);
  }
  fdds::Publisher* publisher() const { return publisher_; }
  fdds::Subscriber* subscriber() const { return subscriber_; }
  // A publisher or subscriber of its own in the DDS partitions `names` (the default ones are in
  // none): a writer in partitions reaches only the readers of a subscriber that lists one of them
  // ("*" matches any name, "" the writers in none). Owned by the participant.
  fdds::Publisher* publisher_in(const std::vector<std::string>& names);
  fdds::Subscriber* subscriber_in(const std::vector<std::string>& names);
  // For readers of every robot's states (monitors, tools): a subscriber in kAnyPartitions, made
  // once; in a secure swarm the default one (its permissions grant the default partition only,
  // and its agents keep their states there).
  fdds::Subscriber* any_partition_subscriber();
  // For writers that must reach every reader of a topic, whatever partitions it lists (the rogue
  // tool: an attacker is not held to a partition); in a secure swarm the default publisher.
  fdds::Publisher* any_partition_publisher();
  fdds::DomainParticipant* get() const { return participant_; }
  // Whether this participant wrote a received sample (its own come back to its readers).
  bool wrote(const fdds::SampleInfo& info) const {
    return info.sample_identity.writer_guid().guidPrefix == participant_->guid().guidPrefix;
  }

 private:
  fdds::Topic* topic_impl(const std::string& name, fdds::TypeSupport& type);

  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  fdds::Subscriber* any_subscriber_ = nullptr;
  fdds::Publisher* any_publisher_ = nullptr;
  bool secure_ = false;
};

// Moves `subscriber`'s readers to the partitions `names`: Fast DDS matches them anew with the
// writers of those (and unmatches the others). Throws DdsError when Fast DDS refuses.
void set_partitions(fdds::Subscriber* subscriber, const std::vector<std::string>& names);

// Counts matched peers of an endpoint.
class MatchCounter : public fdds::DataWriterListener, public fdds::DataReaderListener {
 public:
  int matched() const { return matched_.load(); }

 protected:
  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& s) override;
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& s) override;

 private:
  std::atomic<int> matched_{0};
};

template <class Msg, class PubSubType>
class Writer {
 public:
  // In `publisher` (one of p's), or in p's default one.
  Writer(Participant& p, const std::string& topic_name, const std::string& profile, fdds::Publisher* publisher = nullptr)
      : publisher_(publisher != nullptr ? publisher : p.publisher()) {
    fdds::Topic* t = p.template topic<PubSubType>(topic_name);
    writer_ = publisher_->create_datawriter_with_profile(t, profile, &listener_, fdds::StatusMask::publication_matched());
    if (writer_ == nullptr) {
      throw DdsError("cannot create writer on " + topic_name + " with profile " + profile);
    }
  }
  ~Writer() {
    writer_->set_listener(nullptr);
    publisher_->delete_datawriter(writer_);
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  bool write(Msg& msg) { return writer_->write(&msg); }
  // Reliable writers: waits until every matched reader has acknowledged what was written (a
  // last sample written just before the writer goes away would otherwise be lost).
  bool wait_for_acknowledgments(double timeout_s) {
    const auto ns = static_cast<std::int64_t>(timeout_s * 1e9);
    return writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(ns / 1000000000),
                                                                           static_cast<std::uint32_t>(ns % 1000000000))) ==
           ReturnCode_t::RETCODE_OK;
  }
  int matched() const { return listener_.matched(); }

 private:
  fdds::Publisher* publisher_;
  MatchCounter listener_;
  fdds::DataWriter* writer_ = nullptr;
};

// Hands every valid sample to `on_sample`, on Fast DDS's receive thread.
template <class Msg, class PubSubType>
class Reader : public MatchCounter {
 public:
  using Callback = std::function<void(const Msg&, const fdds::SampleInfo&)>;

  // In `subscriber` (one of p's), or in p's default one.
  Reader(Participant& p, const std::string& topic_name, const std::string& profile, Callback cb,
         fdds::Subscriber* subscriber = nullptr)
      : subscriber_(subscriber != nullptr ? subscriber : p.subscriber()), callback_(std::move(cb)) {
    fdds::Topic* t = p.template topic<PubSubType>(topic_name);
    reader_ = subscriber_->create_datareader_with_profile(
        t, profile, this,
        fdds::StatusMask::data_available() << fdds::StatusMask::subscription_matched());
    if (reader_ == nullptr) {
      throw DdsError("cannot create reader on " + topic_name + " with profile " + profile);
    }
  }
  ~Reader() override {
    reader_->set_listener(nullptr);
    subscriber_->delete_datareader(reader_);
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

 protected:
  void on_data_available(fdds::DataReader* reader) override {
    Msg msg;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) callback_(msg, info);
    }
  }

 private:
  fdds::Subscriber* subscriber_;
  Callback callback_;
  fdds::DataReader* reader_ = nullptr;
};

}  // namespace erc::dds
