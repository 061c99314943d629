name: arm3
description: "Arm 3: a 3-link planar arm (links 1.0, 0.8, 0.6) among four obstacles within its reach, as the paper's 3-link manipulator; the base joint is continuous."
robot:
  kind: planar_arm
  base: [0, 0]
  link_shape: box
  links:
    - {length: 1.0, width: 0.1}
    - {length: 0.8, width: 0.1}
    - {length: 0.6, width: 0.1}
# Joint angles in radians: the base joint turns all the way round (0..2π), the others −π..π.
bounds: [[0, 6.283185307179586], [-3.141592653589793, 3.141592653589793], [-3.141592653589793, 3.141592653589793]]
continuous: [true, false, false]
obstacles:
  - {type: box, size: [0.5, 0.5, 2], pose: {xyz: [1.5, 1.0, 0]}}
  - {type: cylinder, radius: 0.35, pose: {xyz: [-1.4, 0.9, 0]}}
  - {type: box, size: [0.5, 0.3, 2], pose: {xyz: [0.3, -1.7, 0], rpy: [0, 0, 0.4]}}
  - {type: cylinder, radius: 0.25, pose: {xyz: [-1.2, -1.4, 0]}}
collision:
  resolution: 0.05
oracle:
  nodes_per_axis: 50          # the paper's resolution for the 3-link arm
  connectivity: full
  paths: 20000
  targets_per_source: 100
  shards: 2
  resample_step: 0.1
  # Paths keep 0.25 rad (two grid cells) from obstacles and joint limits: imitated grazing paths
  # put many steps inside an obstacle (benchmarks/swap_arm3.md).
  clearance: 0.25
planner:
  max_steps: 200
  # Other routes where the path is long, each giving up past 5 repairs, which keep the repaired share
  # under 3% (benchmarks/routes_arms.md), and only over 1.15 times the straight distance: at 1.1 some
  # 45% of the plans tried them and the median plan fell either side, from run to run; at 1.15 a third
  # do, for a median plan some 20% shorter and Table II's length 0.99968 -> 0.99996 of A*'s
  # (benchmarks/routes_arms_above.md).
  other_routes: true
  other_routes_repairs: 5
  other_routes_above: 1.15
  # One sweep of corner cuts: an arm's motion checks cost some 4 µs each, and 8 sweeps took the median plan
  # up a third; one sweep takes it up some 15% and the paths from 1.0001 of A*'s to 0.9995 (8: 0.9986;
  # benchmarks/corner_cuts_arm3.md).
  tighten_sweeps: 1
# Oracle-labelled data aggregation after the first training (benchmarks/aggregation_shipped.md).
aggregation: {rounds: 2, queries: 600, max_states: 1500, finetune_minutes: 4}
