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
