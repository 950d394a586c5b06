# Controller presets: named sets of scenario settings. erc-experiment --preset NAME applies one
# after the scenario file and before the trial's own settings; a scenario's `preset: NAME` key
# puts one under the file's own keys (README, Scenarios).
# A preset with a `base:` has its base's settings, less the keys it lists in `drop:`, with its
# own `set:` changing the base's setting of the same key or adding one.
paper:
  description: the paper's algorithm as stated (kappa applied, 3 m sensing, + v_j), simultaneous update
  set: []
published:
  description: the authors' published implementation (kappa ignored, unlimited width range, no + v_j)
  set:
    - controller.apply_kappa=false
    - controller.width_range=unlimited
    - controller.inter_agent_peer_velocity=false
published-sequential:
  description: the published implementation with its sequential update (reproduces its figures)
  base: published
  set:
    - run.update=sequential
# The safe presets cruise at v_ref = 1.3 m/s. The paper gives no v_ref; the published
# implementation uses 1.0, but its sequential update makes the swarm cruise at 1.11 m/s in
# formation and up to 1.9 m/s in tailgating, and with the simultaneous update a swarm cruises at
# v_ref exactly. 1.3 was chosen on a grid (v_ref 1.25-1.45, speed-cap margin 0.1 and 0.15;
# seed 1, 100 trials, jitter and random starts, with and without the slot agreement) as the
# slowest with no contact and a mean travel time within 10 % of the paper's 35.5 s, and
# checked on 500 other trials (seed 2): README, Results. safe-at-1mps keeps the published
# v_ref = 1.0 to show what the speed costs and buys.
# The range sensor returns the other robots' bodies too (sensing.detect_robots), and ERC avoids
# them (controller.avoid_sensed_robots), so that a robot whose states do not arrive is still
# never touched; while every state arrives in lockstep this changes no run (each sensed body is
# a known peer where its state says).
# Each sensed body is tracked from one scan to the next (controller.track_sensed_robots) and
# capped by the velocity its track shows, instead of by a late peer state taken at its worst (or,
# for a body no state explains, an approach at v_max), so that swarms keep moving through
# 200-300 ms robot-robot links (docs/faults.md, Tracking the sensed bodies); without late states
# it changes no run.
# The world's watchdog brakes a robot at once when its agent misses a step
# (run.stale_command=brake) instead of holding the last command for run.command_timeout_s: a
# command is chosen to be safe for one step followed by a brake, which is what every neighbour's
# speed cap counts on; held for 0.25 s, a dead agent's last acceleration carried its robot into a
# neighbour (README, Faults). Only a missing command changes anything: runs in which every agent
# answers every step are the same.
# A robot whose own links to and from the world are late or lossy (a controller off board, over a
# radio) measures how late its commands take effect (controller.own_state_prediction steers from
# its state as of then, controller.latency_cap takes that state as uncertain): the safe-late-loop
# preset. Without faults on those links the loop is never late and they change nothing; with them
# they are not safe yet (docs/faults.md), so `safe` leaves them off.
# The liveness additions (controller.fit_trigger, controller.stall_escape, controller.pocket_escape,
# controller.wait_past_narrow) keep swarms of any size moving through narrow spaces: on the map
# suite (tools/research/results/map_suite.sh) they take the safe preset from 174 to 560 of 560
# maps; on the paper's map they change no jittered run's outcome and end the few random-start
# timeouts (docs/results.md, Liveness in narrow spaces).
safe:
  description: the project's default preset, the paper's algorithm with ERC's safety and liveness additions on
  set:
    - controller.v_ref_mps=1.3
    - controller.speed_cap=true
    - controller.peer_velocity_approach_only=true
    - controller.brake_aware_alert=true
    - controller.remember_peers=true
    - controller.extrapolate_peers=true
    - sensing.detect_robots=true
    - controller.avoid_sensed_robots=true
    - run.stale_command=brake
    - controller.fit_trigger=true
    - controller.stall_escape=true
    - controller.pocket_escape=true
    - controller.wait_past_narrow=true
    - controller.track_sensed_robots=true
safe-no-speed-cap:
  description: ablation, safe without the braking-envelope speed cap
  base: safe
  drop: [controller.speed_cap]
safe-no-approach-only:
  description: ablation, safe with the paper's full + v_j term
  base: safe
  drop: [controller.peer_velocity_approach_only]
safe-no-brake-alert:
  description: ablation, safe without the braking-aware alert radius
  base: safe
  drop: [controller.brake_aware_alert]
safe-no-sensed-robots:
  description: ablation, safe whose ERC ignores the robot bodies its sensor returns
  base: safe
  drop: [controller.avoid_sensed_robots]
safe-late-loop:
  description: safe with the late-loop settings (a robot whose own links to the world are late), not yet safe there
  base: safe
  set:
    - controller.own_state_prediction=true
    - controller.latency_cap=true
safe-late-loop-no-prediction:
  description: ablation, safe-late-loop that steers from its odometry however late its control loop is
  base: safe-late-loop
  drop: [controller.own_state_prediction]
safe-late-loop-no-latency-cap:
  description: ablation, safe-late-loop whose speed cap takes its own predicted state as certain
  base: safe-late-loop
  drop: [controller.latency_cap]
safe-no-tracking:
  description: ablation, safe whose speed cap takes late peer states at their worst instead of tracking the sensed bodies (matters only with late robot-robot links)
  base: safe
  drop: [controller.track_sensed_robots]
safe-slots:
  description: safe with the decentralized slot agreement (for random starts)
  base: safe
  set:
    - controller.slot_assignment=true
safe-at-1mps:
  description: safe at the published implementation's v_ref = 1.0 m/s
  base: safe
  drop: [controller.v_ref_mps]
safe-no-remember-peers:
  description: ablation, safe forgetting a peer unheard for 10 periods (matters only with faults)
  base: safe
  drop: [controller.remember_peers]
safe-no-extrapolation:
  description: ablation, safe steering by peers' states as received, however late (matters only with faults)
  base: safe
  drop: [controller.extrapolate_peers]
safe-no-fit-trigger:
  description: ablation, safe tailgating only when w_e <= lambda r (the paper's trigger)
  base: safe
  drop: [controller.fit_trigger]
safe-no-stall-escape:
  description: ablation, safe without the stall escape
  base: safe
  drop: [controller.stall_escape, controller.pocket_escape]
safe-no-pocket-escape:
  description: ablation, safe whose stall escape does not follow the boundary out of a pocket
  base: safe
  drop: [controller.pocket_escape]
safe-no-wait-past-narrow:
  description: ablation, safe whose formation draws a robot past a narrow space back to a straggler
  base: safe
  drop: [controller.wait_past_narrow]
safe-no-liveness:
  description: ablation, safe with no liveness addition
  base: safe
  drop: [controller.fit_trigger, controller.stall_escape, controller.pocket_escape, controller.wait_past_narrow]
