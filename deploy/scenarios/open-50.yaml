# Open field, 50 robots: a rank 1.5 m apart crossing 20 m past one pole, with the safe
# preset's controller; a scale benchmark (tools/bench/scale_bench.sh). Written by
# tools/bench/open_field.py 50.
name: open-50
seed: 1
robots:
  radius_m: 0.3
  count: 50                          # a column at x = -18, spread evenly over the arena's y
task:
  shape: offsets                     # the same rank, centred
  offsets:
    - [0.0, -36.75, 0.0]
    - [0.0, -35.25, 0.0]
    - [0.0, -33.75, 0.0]
    - [0.0, -32.25, 0.0]
    - [0.0, -30.75, 0.0]
    - [0.0, -29.25, 0.0]
    - [0.0, -27.75, 0.0]
    - [0.0, -26.25, 0.0]
    - [0.0, -24.75, 0.0]
    - [0.0, -23.25, 0.0]
    - [0.0, -21.75, 0.0]
    - [0.0, -20.25, 0.0]
    - [0.0, -18.75, 0.0]
    - [0.0, -17.25, 0.0]
    - [0.0, -15.75, 0.0]
    - [0.0, -14.25, 0.0]
    - [0.0, -12.75, 0.0]
    - [0.0, -11.25, 0.0]
    - [0.0, -9.75, 0.0]
    - [0.0, -8.25, 0.0]
    - [0.0, -6.75, 0.0]
    - [0.0, -5.25, 0.0]
    - [0.0, -3.75, 0.0]
    - [0.0, -2.25, 0.0]
    - [0.0, -0.75, 0.0]
    - [0.0, 0.75, 0.0]
    - [0.0, 2.25, 0.0]
    - [0.0, 3.75, 0.0]
    - [0.0, 5.25, 0.0]
    - [0.0, 6.75, 0.0]
    - [0.0, 8.25, 0.0]
    - [0.0, 9.75, 0.0]
    - [0.0, 11.25, 0.0]
    - [0.0, 12.75, 0.0]
    - [0.0, 14.25, 0.0]
    - [0.0, 15.75, 0.0]
    - [0.0, 17.25, 0.0]
    - [0.0, 18.75, 0.0]
    - [0.0, 20.25, 0.0]
    - [0.0, 21.75, 0.0]
    - [0.0, 23.25, 0.0]
    - [0.0, 24.75, 0.0]
    - [0.0, 26.25, 0.0]
    - [0.0, 27.75, 0.0]
    - [0.0, 29.25, 0.0]
    - [0.0, 30.75, 0.0]
    - [0.0, 32.25, 0.0]
    - [0.0, 33.75, 0.0]
    - [0.0, 35.25, 0.0]
    - [0.0, 36.75, 0.0]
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
  arena: {x: [-20, 5], y: [0, 75]}
  obstacles:
    - {name: pole, cylinder: {center: [-8, 37.9, 0], radius_m: 0.2, height_m: 3}}
goal: {x: 2.0}
time: {step_s: 0.05, limit_s: 40.0}
run: {clock: lockstep, update: simultaneous, stale_command: brake}
