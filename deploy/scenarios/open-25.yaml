# Open field, 25 robots: a rank 1.5 m apart crossing 20 m past one pole, with the safe
# preset's controller; a scale benchmark (tools/bench/scale_bench.sh). Written by
# tools/bench/open_field.py 25.
name: open-25
seed: 1
robots:
  radius_m: 0.3
  count: 25                          # a column at x = -18, spread evenly over the arena's y
task:
  shape: offsets                     # the same rank, centred
  offsets:
    - [0.0, -18.00, 0.0]
    - [0.0, -16.50, 0.0]
    - [0.0, -15.00, 0.0]
    - [0.0, -13.50, 0.0]
    - [0.0, -12.00, 0.0]
    - [0.0, -10.50, 0.0]
    - [0.0, -9.00, 0.0]
    - [0.0, -7.50, 0.0]
    - [0.0, -6.00, 0.0]
    - [0.0, -4.50, 0.0]
    - [0.0, -3.00, 0.0]
    - [0.0, -1.50, 0.0]
    - [0.0, 0.00, 0.0]
    - [0.0, 1.50, 0.0]
    - [0.0, 3.00, 0.0]
    - [0.0, 4.50, 0.0]
    - [0.0, 6.00, 0.0]
    - [0.0, 7.50, 0.0]
    - [0.0, 9.00, 0.0]
    - [0.0, 10.50, 0.0]
    - [0.0, 12.00, 0.0]
    - [0.0, 13.50, 0.0]
    - [0.0, 15.00, 0.0]
    - [0.0, 16.50, 0.0]
    - [0.0, 18.00, 0.0]
controller:
  name: erc
  v_ref_mps: 1.3
  speed_cap: true
  peer_velocity_approach_only: true
  brake_aware_alert: true
  remember_peers: true
  extrapolate_peers: true
  avoid_sensed_robots: true
sensing: {range_m: 3.0, detect_robots: true}
map:
  arena: {x: [-20, 5], y: [0, 37.5]}
  obstacles:
    - {name: pole, cylinder: {center: [-8, 19.15, 0], radius_m: 0.2, height_m: 3}}
goal: {x: 2.0}
time: {step_s: 0.05, limit_s: 40.0}
run: {clock: lockstep, update: simultaneous, stale_command: brake}
