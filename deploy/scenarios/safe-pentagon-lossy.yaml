# safe-pentagon on a lossy, late network: 20 % loss and 100 +- 20 ms on every robot-robot link
# (the fault-injection envelope's reference point; README, Fault injection).
name: safe-pentagon-lossy
preset: safe  # deploy/presets.yaml: v_ref 1.3, the safety and liveness additions on
seed: 1
robots:
  radius_m: 0.3
  starts: [[-18.0, 3.0, 0.0], [-18.1, 5.0, 0.0], [-18.2, 4.0, 0.0], [-18.3, 2.0, 0.0], [-18.4, 1.0, 0.0]]
task:
  # The pentagon of radius 1, (cos(2 pi i/5), sin(2 pi i/5), 0), listed with the bits numpy's
  # vectorised sin and cos give (the C library's differ in the last bit): with them every preset
  # reproduces the published implementation's figures exactly (see published-pentagon.yaml).
  shape: offsets
  offsets:
    - [1.0, 0.0, 0.0]
    - [0.30901699437494751, 0.95105651629515364, 0.0]
    - [-0.80901699437494745, 0.58778525229247314, 0.0]
    - [-0.80901699437494767, -0.58778525229247292, 0.0]
    - [0.30901699437494728, -0.95105651629515375, 0.0]
controller:
  name: erc
  u_ref: [1, 0, 0]
  d_ref_m: 1.0
  lambda: 8.0
  alert_radius_m: 0.9
  k_f: 1.0
  k_t: 1.0
  k_o: 8.0
  k_i: 8.0
  obstacle_term_scale: 0.5
  inter_agent_term_scale: 2.0
  random_gain: 0.02
  # Paper: true, sensing, true. Published implementation: false, unlimited, false.
  apply_kappa: true
  width_range: sensing
  inter_agent_peer_velocity: true
  # The speed cap's constants (the preset turns the cap on).
  speed_cap_margin_m: 0.1
  speed_cap_decel_fraction: 0.9      # of u_max
sensing:
  range_m: 3.0
limits:
  v_max_mps: 2.0
  u_max_mps2: 2.0
map:
  arena: {x: [-20, 25], y: [0, 6.5]}
  obstacles:
    - {name: forest-1, polygon: [[-5, 3], [-5.5, 3.5], [-4.5, 4], [-4, 3]], z: [-1, 3]}
    - {name: forest-2, polygon: [[-10, 0.7], [-9.5, 1.5], [-8.5, 1.9], [-9, 0.7]], z: [-1, 3]}
    - {name: forest-3, polygon: [[-12, 5], [-11.5, 4.5], [-10.5, 4.7], [-11.5, 5.5]], z: [-1, 3]}
    - {name: forest-4, polygon: [[-3, 0.5], [-2.5, 1], [-1.5, 1.2], [-2, 0.1]], z: [-1, 3]}
    - {name: passage-lower, polygon: [[0, 0], [5, 3], [15, 3], [20, 0]], z: [-1, 3]}
    - {name: passage-upper, polygon: [[0, 6.5], [10, 4], [15, 4], [20, 6.5]], z: [-1, 3]}
goal: {x: 22.0}
time: {step_s: 0.05, limit_s: 60.0}
run:
  clock: lockstep
  update: simultaneous
faults:
  seed: 1
  network:
    - {from: [0, 1, 2, 3, 4], to: [0, 1, 2, 3, 4], loss: 0.2, delay_ms: 100, jitter_ms: 20}
