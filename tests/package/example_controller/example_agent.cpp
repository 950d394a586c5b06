// example-agent: erc-agent with one more controller, "example" (a scenario selects it as
// controller.name: external:example). It goes the migration velocity, pulls proportionally toward
// its formation slot relative to every peer it sees, and pushes away from any peer or obstacle
// point closer than the alert radius, so that on an open field it keeps out of contact.
#include <algorithm>
#include <memory>

#include "agent/agent_main.h"
#include "agent/controller.h"

namespace {

class ExampleController final : public erc::agent::Controller {
 public:
  explicit ExampleController(erc::agent::ControllerContext ctx) : ctx_(std::move(ctx)) {}

  erc::agent::Decision compute(const erc::agent::Observation& obs) override {
    const erc::ControllerParams& p = ctx_.params;
    const erc::Vec3 own_slot = ctx_.task_offsets.at(ctx_.self_id);
    erc::Vec3 v = p.v_ref_mps * p.u_ref;
    for (const erc::agent::PeerState& peer : obs.peers) {
      // Where the peer should be relative to us, minus where it is: the formation error.
      const erc::Vec3 error = (peer.position - obs.position) - (ctx_.task_offsets.at(peer.id) - own_slot);
      v += p.k_f * error / static_cast<double>(std::max<std::size_t>(1, obs.peers.size()));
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
  // Grows from 0 at the alert radius to k_i at contact, along `away`.
  erc::Vec3 repulsion(const erc::Vec3& away, double contact_m) const {
    const double r_a = ctx_.params.alert_radius_m + contact_m;
    const double dist = away.norm();
    if (dist >= r_a || dist <= 0.0) return erc::Vec3::Zero();
    return ctx_.params.k_i * (r_a - dist) / (r_a - contact_m) * away / dist;
  }

  erc::agent::ControllerContext ctx_;
};

}  // namespace

int main(int argc, char** argv) {
  erc::agent::register_controller("example", [](const erc::agent::ControllerContext& ctx) {
    return std::make_unique<ExampleController>(ctx);
  });
  return erc::agent::agent_main(argc, argv);
}
