// libFuzzer harness: any bytes as a hosts file, then the placement of a 12-robot swarm on it
// and every participant's place.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "common/hosts.h"
#include "common/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const erc::Scenario scenario = erc::load_scenario_text("robots: {count: 12}\n", "twelve.yaml");
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const erc::HostsFile hosts = erc::read_hosts(text, "hosts.yaml");
    const erc::Placement placement = erc::place_swarm(hosts, scenario);
    erc::world_place(hosts, placement, scenario);
    for (int id : scenario.robot_ids()) erc::robot_place(hosts, placement, scenario, id);
  } catch (const erc::ScenarioError&) {
  } catch (const std::invalid_argument&) {  // a placement that does not fit (documented)
  }
  return 0;
}
