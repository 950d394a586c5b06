// example-agent: erc-agent with one more controller, "example" (a scenario selects it as
// controller.name: external:example), with a parameter of its own, controller.example_gain. It
// goes the migration velocity, pulls toward its formation slot relative to every peer it sees
// and pushes away from any peer or obstacle point closer than kReachM, both in proportion to
// example_gain, so that on an open field it keeps out of contact.
#include <algorithm>
#include <memory>

#include "agent/agent_main.h"
#include "agent/controller.h"
#include "common/controller_keys.h"

namespace {

// The example's own parameters: the keys of its controller section besides name, v_ref_mps and
// u_ref, described with the project's key machinery (checked, written back, listed).
struct ExampleParams {
  double example_gain = 1.0;
};

// How far beyond contact the push reaches.
constexpr double kReachM = 0.9;

class ExampleController final : public erc::agent::Controller {
 public:
  explicit ExampleController(erc::agent::ControllerContext ctx)
      : ctx_(std::move(ctx)), gain_(ctx_.own_params<ExampleParams>().example_gain) {}

  erc::agent::Decision compute(const erc::agent::Observation& obs) override {
    const erc::Vec3 own_slot = ctx_.task_offsets.at(ctx_.self_id);
    erc::Vec3 v = ctx_.params.v_ref_mps * ctx_.params.u_ref;
    for (const erc::agent::PeerState& peer : obs.peers) {
      // Where the peer should be relative to us, minus where it is: the formation error.
      const erc::Vec3 error = (peer.position - obs.position) - (ctx_.task_offsets.at(peer.id) - own_slot);
      v += gain_ * error / static_cast<double>(std::max<std::size_t>(1, obs.peers.size()));
      v += repulsion(obs.position - peer.position, 2.0 * ctx_.radius_m);
    }
    for (const erc::Vec3& point : obs.obstacle_points) v += repulsion(obs.position - point, ctx_.radius_m);
    erc::agent::Decision d;
    d.mode = erc::Mode::kNone;
    d.desired_velocity = v;
    erc::Vec3 a = (v - obs.velocity) / ctx_.step_s;
    if (a.norm() > ctx_.u_max_mps2) a *= ctx_.u_max_mps2 / a.norm();
    d.acceleration = a;
    return d;
  }

 private:
  // Grows from 0 at kReachM beyond contact to 8 gain at contact, along `away`.
  erc::Vec3 repulsion(const erc::Vec3& away, double contact_m) const {
    const double reach = kReachM + contact_m;
    const double dist = away.norm();
    if (dist >= reach || dist <= 0.0) return erc::Vec3::Zero();
    return 8.0 * gain_ * (reach - dist) / (reach - contact_m) * away / dist;
  }

  erc::agent::ControllerContext ctx_;
  double gain_;
};

}  // namespace

int main(int argc, char** argv) {
  erc::agent::register_controller(
      "example",
      [](const erc::agent::ControllerContext& ctx) { return std::make_unique<ExampleController>(ctx); },
      erc::controller_table<ExampleParams>({erc::keys::number("example_gain", erc::param(&ExampleParams::example_gain),
                                                              erc::yaml::within(0.0, 10.0),
                                                              "the example's formation pull and push")}));
  return erc::agent::agent_main(argc, argv);
}
