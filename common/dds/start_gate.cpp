#include "common/dds/start_gate.h"

#include "common/dds/chained_transport.h"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>

#include <atomic>
#include <deque>
#include <mutex>
#include <vector>

namespace erc::dds {

namespace rtps = eprosima::fastdds::rtps;
using eprosima::fastrtps::rtps::Locator_t;
using eprosima::fastrtps::rtps::octet;

struct StartGate::State {
  struct Held {
    rtps::TransportReceiverInterface* next;
    Locator_t local, remote;
    std::vector<octet> data;
  };
  std::atomic<bool> open{false};
  std::mutex mutex;
  std::deque<Held> held;
  std::size_t held_bytes = 0;
  std::uint64_t held_count = 0;

  // false: kept (or dropped, the queue full); the caller hands nothing on.
  bool pass(rtps::TransportReceiverInterface* next, const octet* data, uint32_t size, const Locator_t& local,
            const Locator_t& remote) {
    if (open.load(std::memory_order_acquire)) return true;
    std::lock_guard<std::mutex> lock(mutex);
    if (open.load(std::memory_order_relaxed)) return true;
    if (held_bytes + size <= kHeldBytes) {
      held.push_back({next, local, remote, std::vector<octet>(data, data + size)});
      held_bytes += size;
      ++held_count;
    }
    return false;
  }

  void open_now() {
    std::unique_lock<std::mutex> lock(mutex);
    // One at a time, the lock released while Fast DDS takes each: datagrams that arrive meanwhile
    // join the queue behind, so the order stays that of arrival.
    while (!held.empty()) {
      Held h = std::move(held.front());
      held.pop_front();
      held_bytes -= h.data.size();
      lock.unlock();
      h.next->OnDataReceived(h.data.data(), static_cast<uint32_t>(h.data.size()), h.local, h.remote);
      lock.lock();
    }
    open.store(true, std::memory_order_release);
  }

  // The channel's receiver is about to go: nothing kept may reach it.
  void forget(const Locator_t& local) {
    std::lock_guard<std::mutex> lock(mutex);
    std::erase_if(held, [&](const Held& h) {
      if (!(h.local == local)) return false;
      held_bytes -= h.data.size();
      return true;
    });
  }
};

StartGate::StartGate() : state_(std::make_shared<State>()) {}
StartGate::~StartGate() = default;
void StartGate::open() { state_->open_now(); }
bool StartGate::is_open() const { return state_->open.load(); }
std::uint64_t StartGate::held_count() const {
  std::lock_guard<std::mutex> lock(state_->mutex);
  return state_->held_count;
}

namespace {

class StartGateTransport : public ChainedTransport {
 public:
  explicit StartGateTransport(const StartGateDescriptor& descriptor)
      : ChainedTransport(descriptor), gate_(descriptor.gate) {}

  void receive(rtps::TransportReceiverInterface* next, const octet* buffer, uint32_t size, const Locator_t& local,
               const Locator_t& remote) override {
    if (gate_->pass(next, buffer, size, local, remote)) next->OnDataReceived(buffer, size, local, remote);
  }

  bool CloseInputChannel(const Locator_t& locator) override {
    gate_->forget(locator);
    return ChainedTransport::CloseInputChannel(locator);
  }

 private:
  std::shared_ptr<StartGate::State> gate_;
};

}  // namespace

StartGateDescriptor::StartGateDescriptor(std::shared_ptr<rtps::TransportDescriptorInterface> low_level,
                                         std::shared_ptr<StartGate::State> g)
    : rtps::ChainingTransportDescriptor(std::move(low_level)), gate(std::move(g)) {}

rtps::TransportInterface* StartGateDescriptor::create_transport() const { return new StartGateTransport(*this); }

void install_start_gate(eprosima::fastdds::dds::DomainParticipantQos& qos, const StartGate& gate) {
  for (auto& descriptor : qos.transport().user_transports) {
    // UDPv4, or the fault transport around it.
    if (std::dynamic_pointer_cast<rtps::UDPv4TransportDescriptor>(descriptor) ||
        std::dynamic_pointer_cast<rtps::ChainingTransportDescriptor>(descriptor)) {
      descriptor = std::make_shared<StartGateDescriptor>(descriptor, gate.state());
    }
  }
}

}  // namespace erc::dds
