# An easy open field: five robots in a pentagon go 8 m along x, nothing in the way.
name: open-field
seed: 1
robots:
  radius_m: 0.3
  starts: [[-3.0, 3.0, 0.0], [-3.7, 5.0, 0.0], [-4.6, 4.0, 0.0], [-4.6, 2.0, 0.0], [-3.7, 1.0, 0.0]]
task:
  shape: offsets
  offsets:
    - [1.0, 0.0, 0.0]
    - [0.309, 0.951, 0.0]
    - [-0.809, 0.588, 0.0]
    - [-0.809, -0.588, 0.0]
    - [0.309, -0.951, 0.0]
controller:
  name: external:example
  v_ref_mps: 1.0
  u_ref: [1, 0, 0]
  example_gain: 1.0                  # the example controller's own parameter
sensing:
  range_m: 3.0
limits:
  v_max_mps: 2.0
  u_max_mps2: 2.0
map:
  arena: {x: [-10, 10], y: [-5, 12]}
  obstacles: []
goal: {x: 5.0}
time: {step_s: 0.05, limit_s: 30.0}
run:
  clock: lockstep
  update: simultaneous
