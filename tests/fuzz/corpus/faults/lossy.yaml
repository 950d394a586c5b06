faults:
  seed: 7
  network:
    - {from: [0, 1, 2, 3, 4], to: "*", loss: 0.2, delay_ms: 100, jitter_ms: 20, at_s: 1, until_s: 30}
    - {from: world, to: 2, loss: 0.5, burst_len: 4, duplicate: 0.1, bandwidth_kbps: 64}
  partitions:
    - {groups: [[0, 1], [2, 3, 4, world]], at_s: 10, until_s: 20}
  processes:
    - {robot: 2, action: restart, at_s: 12, for_s: 3}
    - {robot: world, action: kill, at_s: 50}
