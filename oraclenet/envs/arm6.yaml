name: arm6
description: "Arm 6: a 6-link planar arm (links 0.6 down to 0.3) among five obstacles within its reach, as the paper's 6-link manipulator; the base joint is continuous."
robot:
  kind: planar_arm
  base: [0, 0]
  link_shape: box
  links:
    - {length: 0.6, width: 0.08}
    - {length: 0.5, width: 0.08}
    - {length: 0.45, width: 0.08}
    - {length: 0.4, width: 0.08}
    - {length: 0.35, width: 0.08}
    - {length: 0.3, width: 0.08}
bounds: [[0, 6.283185307179586], [-3.141592653589793, 3.141592653589793], [-3.141592653589793, 3.141592653589793], [-3.141592653589793, 3.141592653589793], [-3.141592653589793, 3.141592653589793], [-3.141592653589793, 3.141592653589793]]
continuous: [true, false, false, false, false, false]
obstacles:
  - {type: box, size: [0.5, 0.5, 2], pose: {xyz: [1.6, 1.1, 0]}}
  - {type: cylinder, radius: 0.35, pose: {xyz: [-1.5, 1.0, 0]}}
  - {type: box, size: [0.6, 0.3, 2], pose: {xyz: [0.3, -1.8, 0], rpy: [0, 0, 0.4]}}
  - {type: cylinder, radius: 0.25, pose: {xyz: [-1.3, -1.5, 0]}}
  - {type: box, size: [0.3, 0.8, 2], pose: {xyz: [2.2, -0.6, 0]}}
collision:
  resolution: 0.05
oracle:
  nodes_per_axis: 10          # the paper's resolution for the 6-link arm
  connectivity: orthogonal    # 12 neighbours a node (full: 728)
  edge_resolution: 0.32       # one check between neighbours (0.63 apart): 12 would take 7 minutes
  paths: 20000
  targets_per_source: 200
  shards: 2
  resample_step: 0.15
  # Paths keep 1.26 rad (two grid cells) from obstacles and joint limits, as arm3's and arm4's keep
  # theirs (benchmarks/swap_arm3.md, swap_arm4.md).
  clearance: 1.26
# Oracle-labelled data aggregation after the first training, as arm3's. The shipped model went on
# through more rounds from the command line, on 3,000 labelled states a round, fine-tuned at 5e-4 on
# every round's labels (benchmarks/aggregation/2026-12-21-b/README.md); then, once no round taught by
# the oracle on the base paths was kept any more, through rounds that teach them as the model already
# steps (distil_base: benchmarks/finetune_drift.md), on 8,000 states a round at 1e-4
# (benchmarks/aggregation/2026-12-23/README.md), then 12,000 a round at 1e-4 and 3e-4, where a round may
# lose held-apart queries down to 99.5% if it repairs less (benchmarks/aggregation/2026-12-23-b/README.md).
aggregation: {rounds: 2, queries: 600, max_states: 1500, finetune_minutes: 4, distil_base: true, neural_success_floor: 0.995}
planner:
  max_steps: 200
  # Other routes where the path is long, each giving up past 5 repairs, which keep the repaired share
  # under 3% (benchmarks/routes_arms.md).
  other_routes: true
  other_routes_repairs: 5
  # No corner cuts: an arm's motion checks cost some 4 µs each, and its cuts some 100 µs a path, which
  # would take its speed against RRT-Connect under 10x for a length already at A*'s (benchmarks/corner_cuts.md).
  tighten_sweeps: 0
