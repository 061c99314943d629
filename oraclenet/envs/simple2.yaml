name: simple2
description: "Simple 2: five discs (cylinders seen from above), widely spaced."
bounds: [[0, 100], [0, 100]]
obstacles:
  - {type: cylinder, radius: 12, pose: {xyz: [50, 50, 0]}}
  - {type: cylinder, radius: 9, pose: {xyz: [20, 22, 0]}}
  - {type: cylinder, radius: 9, pose: {xyz: [80, 20, 0]}}
  - {type: cylinder, radius: 9, pose: {xyz: [22, 80, 0]}}
  - {type: cylinder, radius: 9, pose: {xyz: [78, 80, 0]}}
# Oracle-labelled data aggregation after the first training (benchmarks/aggregation.md).
aggregation: {rounds: 3, queries: 1500, max_states: 6000, finetune_minutes: 4}
# No corner cuts: without them this map's paths are 0.9980 of A*'s, and the cuts, which shorten A*'s
# paths more than OracleNet's (to 0.9998), took the median plan from 0.36 to 0.50 ms (benchmarks/corner_cuts.md).
planner: {tighten_sweeps: 0}
