# Controller presets for erc-experiment (--preset NAME): named sets of scenario overrides, applied
# after the scenario file and before the trial's own settings.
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
  set:
    - controller.apply_kappa=false
    - controller.width_range=unlimited
    - controller.inter_agent_peer_velocity=false
    - run.update=sequential
safe:
  description: the project's default preset, the paper's algorithm with ERC's safety additions on
  set:
    - controller.speed_cap=true
    - controller.peer_velocity_approach_only=true
    - controller.brake_aware_alert=true
safe-no-speed-cap:
  description: ablation, safe without the braking-envelope speed cap
  set:
    - controller.peer_velocity_approach_only=true
    - controller.brake_aware_alert=true
safe-no-approach-only:
  description: ablation, safe with the paper's full + v_j term
  set:
    - controller.speed_cap=true
    - controller.brake_aware_alert=true
safe-no-brake-alert:
  description: ablation, safe without the braking-aware alert radius
  set:
    - controller.speed_cap=true
    - controller.peer_velocity_approach_only=true
safe-slots:
  description: safe with the decentralized slot agreement (for random starts)
  set:
    - controller.speed_cap=true
    - controller.peer_velocity_approach_only=true
    - controller.brake_aware_alert=true
    - controller.slot_assignment=true
