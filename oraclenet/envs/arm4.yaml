name: arm4
description: "Arm 4: a 4-link planar arm (links 0.8, 0.7, 0.6, 0.5) among five obstacles within its reach, as the paper's 4-link manipulator; the base joint is continuous."
robot:
  kind: planar_arm
  base: [0, 0]
  link_shape: box
  links:
    - {length: 0.8, width: 0.1}
    - {length: 0.7, width: 0.1}
    - {length: 0.6, width: 0.1}
    - {length: 0.5, width: 0.1}
bounds: [[0, 6.283185307179586], [-3.141592653589793, 3.141592653589793], [-3.141592653589793, 3.141592653589793], [-3.141592653589793, 3.141592653589793]]
continuous: [true, false, false, false]
obstacles:
  - {type: box, size: [0.5, 0.5, 2], pose: {xyz: [1.6, 1.1, 0]}}
  - {type: cylinder, radius: 0.35, pose: {xyz: [-1.5, 1.0, 0]}}
  - {type: box, size: [0.6, 0.3, 2], pose: {xyz: [0.3, -1.8, 0], rpy: [0, 0, 0.4]}}
  - {type: cylinder, radius: 0.25, pose: {xyz: [-1.3, -1.5, 0]}}
  - {type: box, size: [0.3, 0.8, 2], pose: {xyz: [2.2, -0.6, 0]}}
collision:
  resolution: 0.05
oracle:
  nodes_per_axis: 40          # the paper's resolution for the 4-link arm
  connectivity: orthogonal    # 8 neighbours a node: 80 (full) would be 200 M edges
  edge_resolution: 0.08       # one check between neighbours (0.157 apart): the grid in about a minute
  paths: 20000
  targets_per_source: 200
  shards: 2
  resample_step: 0.1
  # Paths keep 0.63 rad (four grid cells) from obstacles and joint limits: two cells (0.31 rad) had
  # lifted no-repair success from 37% to 53% on 300 queries, four from 53% to 78% (benchmarks/swap_arm4.md).
  clearance: 0.63
# Oracle-labelled data aggregation after the first training, as arm3's and arm6's. The shipped model went
# on through rounds 2 to 12 from the command line, on 2,000 labelled states a round, fine-tuned at 5e-4 on
# every round's labels (benchmarks/aggregation/2026-12-22/README.md).
aggregation: {rounds: 2, queries: 600, max_states: 1500, finetune_minutes: 4}
planner:
  max_steps: 200
  # Other routes where the path is long, each giving up past 5 repairs, which keep the repaired share
  # under 3% (benchmarks/routes_arms.md), and only over 1.15 times the straight distance: at 1.1 nearly
  # half the plans tried them, which put the median plan among them; at 1.15 a third do, the median
  # plan is a quarter shorter, and the paths over 1.10 x A*'s are as many (benchmarks/routes_arms_above.md).
  other_routes: true
  other_routes_repairs: 5
  other_routes_above: 1.15
  # No corner cuts: an arm's motion checks cost some 4 µs each, and its cuts some 100 µs a path, which
  # would take its speed against RRT-Connect under 10x for a length already at A*'s (benchmarks/corner_cuts.md).
  tighten_sweeps: 0
