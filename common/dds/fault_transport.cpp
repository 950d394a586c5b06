#include "common/dds/fault_transport.h"

#include "common/dds/chained_transport.h"
#include "common/participant_ids.h"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <queue>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

namespace erc::dds {

namespace rtps = eprosima::fastdds::rtps;
using eprosima::fastrtps::rtps::Locator_t;
using eprosima::fastrtps::rtps::octet;
using Clock = std::chrono::steady_clock;

LinkFaults::LinkFaults(faults::NetworkFaults faults, int self,
                       std::function<std::optional<int>(std::uint32_t)> endpoint_of,
                       std::function<double()> sim_now_s, double time_scale)
    : self_(self),
      endpoint_of_(std::move(endpoint_of)),
      sim_now_s_(std::move(sim_now_s)),
      time_scale_(time_scale),
      model_(std::move(faults)) {}

std::optional<LinkFaults::DatagramFate> LinkFaults::on_datagram(std::uint32_t sender, const std::uint8_t* data,
                                                                std::size_t size) {
  const std::optional<int> from = endpoint_of_(sender);
  if (!from || *from == self_) return std::nullopt;
  const double now_s = sim_now_s_();
  DatagramFate d{{}, *from, false, rtps_samples(data, size)};
  std::lock_guard<std::mutex> lock(mutex_);
  d.fate = model_.decide(*from, self_, now_s, size);
  const bool message = messages_.is_message(d.samples);  // learns from every datagram
  d.counted = message && now_s > 0.0;  // not the start-up's handshake
  if (d.counted) counts_[{*from, self_}].count(d.fate);
  for (double& delay : d.fate.delay_s) delay /= time_scale_;
  return d;
}

bool LinkFaults::on_arrival(const DatagramFate& d) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!newest_.overtaken(d.samples)) return false;
  if (d.counted) counts_.at({d.from, self_}).overtake(d.fate);
  return true;
}

void LinkFaults::replace(faults::NetworkFaults faults) {
  faults::FaultModel next(std::move(faults));  // validates before anything changes
  std::lock_guard<std::mutex> lock(mutex_);
  model_ = std::move(next);
}

std::map<std::pair<int, int>, faults::LinkCounts> LinkFaults::counts() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counts_;
}

std::optional<std::uint32_t> rtps_sender_identity(const std::uint8_t* data, std::size_t size) {
  // Header: "RTPS", version (2), vendor id (2), GUID prefix (12), which carries the identity
  // (common/participant_ids.h: plain or a secure swarm's certificate prefix).
  if (size < 20 || std::memcmp(data, "RTPS", 4) != 0) return std::nullopt;
  return ids::identity_in_prefix(data + 8);
}

namespace {

// Submessage ids (RTPS 2.3, 9.4.5.1.1).
constexpr std::uint8_t kPad = 0x01, kHeartbeat = 0x07, kInfoTs = 0x09, kInfoSrc = 0x0c, kData = 0x15,
                       kSecPrefix = 0x31, kSrtpsPrefix = 0x33;

std::uint32_t read_u32(const std::uint8_t* p, bool little_endian) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(p[little_endian ? i : 3 - i]) << (8 * i);
  return v;
}

}  // namespace

RtpsSamples rtps_samples(const std::uint8_t* data, std::size_t size) {
  RtpsSamples out;
  if (!rtps_sender_identity(data, size)) return out;
  constexpr std::size_t kHeaderBytes = 20;  // "RTPS", version, vendor id, GUID prefix (bytes 8-19)
  std::array<std::uint8_t, 12> prefix{};
  std::copy_n(data + 8, prefix.size(), prefix.begin());
  std::size_t at = kHeaderBytes;
  while (size - at >= 4) {
    // id, flags (bit 0: little endian), octetsToNextHeader.
    const std::uint8_t id = data[at];
    const bool little = (data[at + 1] & 0x01) != 0;
    const std::size_t declared = little ? data[at + 2] | data[at + 3] << 8 : data[at + 2] << 8 | data[at + 3];
    const std::uint8_t* body = data + at + 4;
    const std::size_t rest = size - at - 4;
    // 0: the last submessage, up to the end of the message (PAD and INFO_TS may be empty).
    const std::size_t length = declared == 0 && id != kPad && id != kInfoTs ? rest : declared;
    if (length > rest) break;
    const auto writer_at = [&](std::size_t offset) {
      RtpsWriter w{prefix, {}};
      std::copy_n(body + offset, w.entity.size(), w.entity.begin());
      return w;
    };
    if (id == kData && length >= 20) {
      // extraFlags (2), octetsToInlineQos (2), readerId (4), writerId (4), writerSN: high
      // int32, low uint32.
      const std::uint64_t high = read_u32(body + 12, little), low = read_u32(body + 16, little);
      out.data.push_back({writer_at(8), static_cast<std::int64_t>(high << 32 | low)});
    } else if (id == kHeartbeat && length >= 8) {
      out.heartbeats.push_back(writer_at(4));  // readerId (4), writerId (4), firstSN, lastSN, count
    } else if (id == kSecPrefix || id == kSrtpsPrefix) {
      out.encrypted = true;
    } else if (id == kInfoSrc && length >= 20) {
      std::copy_n(body + 8, prefix.size(), prefix.begin());  // unused (4), version, vendor id, prefix
    }
    at += 4 + length;
  }
  return out;
}

bool SwarmMessages::is_message(const RtpsSamples& samples) {
  for (const RtpsWriter& w : samples.heartbeats) reliable_.insert(w);
  // The entity kind's two high bits: 00 user-defined, 11 builtin (RTPS 2.3, 9.3.1.2).
  const auto best_effort_user = [&](const RtpsSamples::Data& d) {
    return (d.writer.entity[3] & 0xc0) == 0 && reliable_.count(d.writer) == 0;
  };
  return samples.encrypted || std::any_of(samples.data.begin(), samples.data.end(), best_effort_user);
}

bool NewestSamples::overtaken(const RtpsSamples& samples) {
  for (const RtpsWriter& w : samples.heartbeats) {
    if (reliable_.insert(w).second) highest_.erase(w);
  }
  bool newer = false, older = false;
  for (const RtpsSamples::Data& d : samples.data) {
    if (reliable_.count(d.writer) != 0) continue;
    const auto [it, first] = highest_.try_emplace(d.writer, d.sequence);
    if (first || d.sequence > it->second) {
      it->second = d.sequence;
      newer = true;
    } else if (d.sequence < it->second) {
      older = true;
    }
  }
  return older && !newer;
}

namespace {

class FaultTransport : public ChainedTransport {
 public:
  FaultTransport(const FaultTransportDescriptor& descriptor)
      : ChainedTransport(descriptor),
        faults_(descriptor.faults),
        delivery_([this] { deliver_loop(); }) {}

  ~FaultTransport() override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    delivery_.join();
  }

  // Faults are applied on the receiving side only (outgoing datagrams: ChainedTransport).
  void receive(rtps::TransportReceiverInterface* next, const octet* buffer, uint32_t size,
               const Locator_t& local, const Locator_t& remote) override {
    const std::optional<std::uint32_t> sender = rtps_sender_identity(buffer, size);
    const std::optional<LinkFaults::DatagramFate> d = sender ? faults_->on_datagram(*sender, buffer, size) : std::nullopt;
    if (!d) {
      next->OnDataReceived(buffer, size, local, remote);
      return;
    }
    const Clock::time_point now = Clock::now();
    const faults::Fate& fate = d->fate;
    for (int copy = 0; copy < fate.copies; ++copy) {
      const double delay_s = fate.delay_s[static_cast<std::size_t>(copy)];
      // Only the copy that arrives first is judged: the other is a copy (Fast DDS drops it).
      std::optional<LinkFaults::DatagramFate> judge;
      if (copy == fate.first_copy()) judge = d;
      if (delay_s <= 0.0) {
        if (judge) faults_->on_arrival(*judge);
        next->OnDataReceived(buffer, size, local, remote);
        continue;
      }
      Pending p{now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(delay_s)),
                0, next, local, remote, std::vector<octet>(buffer, buffer + size), judge};
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (closed_.count(local) != 0) return;
        p.sequence = sequence_++;
        pending_.push(std::move(p));
      }
      wake_.notify_all();
    }
  }

  // Fast DDS closes a channel before it destroys the receiver behind it: from here on nothing
  // may be handed to that receiver, neither a pending datagram nor one that arrives meanwhile.
  bool CloseInputChannel(const Locator_t& locator) override {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      closed_.insert(locator);
      std::priority_queue<Pending, std::vector<Pending>, Later> kept;
      while (!pending_.empty()) {
        if (!(pending_.top().local == locator)) kept.push(pending_.top());
        pending_.pop();
      }
      pending_ = std::move(kept);
      idle_.wait(lock, [&] { return !delivering_ || !(delivering_local_ == locator); });
    }
    return ChainedTransport::CloseInputChannel(locator);
  }

 private:
  struct Pending {
    Clock::time_point due;
    std::uint64_t sequence = 0;  // equal due times keep their arrival order
    rtps::TransportReceiverInterface* next = nullptr;
    Locator_t local, remote;
    std::vector<octet> data;
    std::optional<LinkFaults::DatagramFate> judge;  // the first copy's fate; none for the other
  };
  struct Later {
    bool operator()(const Pending& a, const Pending& b) const {
      return a.due != b.due ? a.due > b.due : a.sequence > b.sequence;
    }
  };

  void deliver_loop() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stopping_) {
      if (pending_.empty()) {
        wake_.wait(lock);
        continue;
      }
      // A copy: wait_until reads its deadline again after waking, and a datagram received
      // meanwhile may have moved the queue's storage (AddressSanitizer found the reference read
      // after it was freed).
      const Clock::time_point due = pending_.top().due;
      if (Clock::now() < due) {
        wake_.wait_until(lock, due);
        continue;
      }
      Pending p = pending_.top();
      pending_.pop();
      delivering_ = true;
      delivering_local_ = p.local;
      lock.unlock();
      if (p.judge) faults_->on_arrival(*p.judge);
      // Fast DDS serializes this with its own receive thread (ReceiverResource's mutex).
      p.next->OnDataReceived(p.data.data(), static_cast<uint32_t>(p.data.size()), p.local, p.remote);
      lock.lock();
      delivering_ = false;
      idle_.notify_all();
    }
  }

  std::shared_ptr<LinkFaults> faults_;
  std::mutex mutex_;
  std::condition_variable wake_, idle_;
  std::priority_queue<Pending, std::vector<Pending>, Later> pending_;
  std::set<Locator_t> closed_;
  std::uint64_t sequence_ = 0;
  bool stopping_ = false;
  bool delivering_ = false;
  Locator_t delivering_local_;
  std::thread delivery_;  // last: starts once everything above exists
};

}  // namespace

FaultTransportDescriptor::FaultTransportDescriptor(std::shared_ptr<rtps::TransportDescriptorInterface> udp,
                                                   std::shared_ptr<LinkFaults> link_faults)
    : rtps::ChainingTransportDescriptor(std::move(udp)), faults(std::move(link_faults)) {}

rtps::TransportInterface* FaultTransportDescriptor::create_transport() const { return new FaultTransport(*this); }

void install_fault_transport(eprosima::fastdds::dds::DomainParticipantQos& qos, std::shared_ptr<LinkFaults> faults) {
  auto& transport = qos.transport();
  if (transport.use_builtin_transports) {
    throw std::invalid_argument("network faults need a participant profile with useBuiltinTransports false");
  }
  int wrapped = 0;
  for (auto& descriptor : transport.user_transports) {
    if (std::dynamic_pointer_cast<rtps::UDPv4TransportDescriptor>(descriptor)) {
      descriptor = std::make_shared<FaultTransportDescriptor>(descriptor, faults);
      ++wrapped;
    } else {
      throw std::invalid_argument("network faults need a participant profile whose transports are all UDPv4 "
                                  "(shared memory would bypass them)");
    }
  }
  if (wrapped == 0) throw std::invalid_argument("network faults need a participant profile with a UDPv4 transport");
}

std::function<std::optional<int>(std::uint32_t)> endpoint_by_identity(const Scenario& scenario) {
  std::set<int> robots;
  for (const RobotSpec& r : scenario.robots) robots.insert(r.id);
  return [robots](std::uint32_t code) -> std::optional<int> {
    const std::optional<ids::Identity> who = ids::decode(code);
    if (!who) return std::nullopt;
    if (who->role == ids::Role::kWorld) return faults::kWorld;
    if (who->role == ids::Role::kRobot && robots.count(who->robot_id)) return who->robot_id;
    return std::nullopt;
  };
}

bool wants_fault_transport(const Scenario& scenario) { return scenario.run.clock == ClockMode::kRealtime; }

}  // namespace erc::dds
