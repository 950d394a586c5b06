// The bytes a DDS writer of this project sends for a wire message: Fast CDR's encapsulation
// header (little endian, plain CDR) and the message, as the generated type supports serialize it;
// alignment padding is zero, so the same message always gives the same bytes. For recordings
// that hold the topics' payloads without DDS.
#pragma once

#include <string>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

namespace erc::wire {

template <class WireMessage>
std::string cdr_bytes(const WireMessage& m) {
  std::string bytes(WireMessage::getCdrSerializedSize(m) + 4, '\0');
  eprosima::fastcdr::FastBuffer buffer(bytes.data(), bytes.size());
  eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
  cdr.serialize_encapsulation();
  m.serialize(cdr);
  bytes.resize(cdr.getSerializedDataLength());
  return bytes;
}

}  // namespace erc::wire
