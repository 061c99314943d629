name: simple1
description: "Simple 1: four convex boxes, widely spaced."
bounds: [[0, 100], [0, 100]]
obstacles:
  - {type: box, size: [20, 20, 2], pose: {xyz: [25, 25, 0]}}
  - {type: box, size: [15, 25, 2], pose: {xyz: [72, 28, 0]}}
  - {type: box, size: [25, 15, 2], pose: {xyz: [28, 75, 0]}}
  - {type: box, size: [18, 18, 2], pose: {xyz: [75, 75, 0]}}
# Oracle-labelled data aggregation after the first training (benchmarks/aggregation.md).
aggregation: {rounds: 3, queries: 1500, max_states: 6000, finetune_minutes: 4}
# No corner cuts: without them this map's paths are 0.9990 of A*'s, and the cuts, which shorten A*'s
# paths more than OracleNet's (to 1.0002), took the median plan from 0.34 to 0.41 ms (benchmarks/corner_cuts.md).
planner: {tighten_sweeps: 0}
