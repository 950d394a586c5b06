// What every transport of this project that wraps Fast DDS's UDPv4 transport (a ChainingTransport:
// the fault transport, the start gate) passes through unchanged.
#pragma once

#include <chrono>

#include <fastdds/rtps/transport/ChainingTransport.h>

namespace erc::dds {

class ChainedTransport : public eprosima::fastdds::rtps::ChainingTransport {
 public:
  using eprosima::fastdds::rtps::ChainingTransport::ChainingTransport;

  // The wrapped transport's own configuration, never a copy of the descriptor: the UDP transport
  // records its sockets' actual buffer sizes there at its init, and Fast DDS 2.9.1's reliable
  // writers add a heartbeat whenever they have sent more than the smallest send buffer
  // (StatefulWriter). A copy said 0: a heartbeat, and an ACKNACK back, with every sample.
  eprosima::fastdds::rtps::TransportDescriptorInterface* get_configuration() override {
    return low_level_transport_->get_configuration();
  }

  // Outgoing datagrams pass unchanged.
  bool send(eprosima::fastrtps::rtps::SenderResource* low_sender_resource, const eprosima::fastrtps::rtps::octet* buffer,
            uint32_t size, eprosima::fastrtps::rtps::LocatorsIterator* begin,
            eprosima::fastrtps::rtps::LocatorsIterator* end,
            const std::chrono::steady_clock::time_point& timeout) override {
    return low_sender_resource->send(buffer, size, begin, end, timeout);
  }
};

}  // namespace erc::dds
