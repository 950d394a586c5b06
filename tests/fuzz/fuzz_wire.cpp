// libFuzzer harness: any bytes as a serialized sample of one of the wire types (the first byte
// picks which), decoded as a reader does (Fast DDS's CDR deserialization of the generated
// type), converted to the cores' values and checked (common/sample_check.h).
#include <cstddef>
#include <cstdint>
#include <cstring>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "common/wire/wire.h"
#include "common/sample_check.h"
#include "common/scenario.h"
#include "idl/erc_msgsPubSubTypes.h"

namespace {

template <class Msg, class PubSubType>
bool decode(const std::uint8_t* data, std::size_t size, Msg& out) {
  if (size == 0) return false;  // no payload at all (and memcpy to a null buffer is undefined)
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  try {
    return type.deserialize(&payload, &out);
  } catch (...) {  // Fast CDR throws on a short buffer: the reader drops the sample
    return false;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const erc::Scenario scenario = erc::load_scenario_text("robots: {count: 5}\n", "five.yaml");
  static const erc::checks::Envelope envelope = erc::checks::Envelope::of(scenario);
  if (size < 1 || size > 1 << 16) return 0;
  const std::uint8_t which = data[0] % 7;
  ++data;
  --size;
  namespace msg = erc::msg;
  namespace wire = erc::wire;
  namespace checks = erc::checks;
  switch (which) {
    case 0: {
      msg::RobotState m;
      if (!decode<msg::RobotState, msg::RobotStatePubSubType>(data, size, m)) break;
      const wire::StateMessage s = wire::from_wire(m);
      checks::check_state(envelope, s.robot_id, s.header.step, s.odometry_step, s.body.position, s.body.velocity, s.kappa, s.leader);
      break;
    }
    case 1: {
      msg::Sensors m;
      if (!decode<msg::Sensors, msg::SensorsPubSubType>(data, size, m)) break;
      const wire::SensorsMessage o = wire::from_wire(m);
      checks::check_sensors(envelope, o.robot_id, o.header.step, o.body.position, o.body.velocity, o.range_m);
      break;
    }
    case 2: {
      msg::Command m;
      if (!decode<msg::Command, msg::CommandPubSubType>(data, size, m)) break;
      const wire::CommandMessage c = wire::from_wire(m);
      checks::check_command(envelope, c.robot_id, c.header.step, c.acceleration, c.kappa, c.leader);
      break;
    }
    case 3: {
      msg::WorldStatus m;
      if (!decode<msg::WorldStatus, msg::WorldStatusPubSubType>(data, size, m)) break;
      checks::check_status(envelope, wire::from_wire(m).header.step);
      break;
    }
    case 4: {
      msg::LinkReport m;
      if (decode<msg::LinkReport, msg::LinkReportPubSubType>(data, size, m)) wire::from_wire(m);
      break;
    }
    case 5: {
      msg::FaultControl m;
      if (!decode<msg::FaultControl, msg::FaultControlPubSubType>(data, size, m)) break;
      const wire::FaultControlMessage c = wire::from_wire(m);
      try {
        erc::read_faults_yaml(scenario, c.network_yaml, "live faults");  // as every participant does
      } catch (const erc::ScenarioError&) {
      }
      break;
    }
    case 6: {
      msg::RejectedReport m;
      if (decode<msg::RejectedReport, msg::RejectedReportPubSubType>(data, size, m)) wire::from_wire(m);
      break;
    }
  }
  return 0;
}
