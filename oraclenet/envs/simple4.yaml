name: simple4
description: "Simple 4: five rotated boxes, widely spaced."
bounds: [[0, 100], [0, 100]]
obstacles:
  - {type: box, size: [25, 8, 2], pose: {xyz: [25, 30, 0], rpy: [0, 0, 0.785]}}
  - {type: box, size: [25, 8, 2], pose: {xyz: [75, 30, 0], rpy: [0, 0, -0.785]}}
  - {type: box, size: [14, 14, 2], pose: {xyz: [50, 55, 0], rpy: [0, 0, 0.4]}}
  - {type: box, size: [30, 8, 2], pose: {xyz: [25, 80, 0], rpy: [0, 0, -0.3]}}
  - {type: box, size: [8, 25, 2], pose: {xyz: [80, 78, 0], rpy: [0, 0, 0.3]}}
# Oracle paths keep a distance of 2 from obstacles: imitating optimal, obstacle-grazing paths puts
# many steps near a corner inside it (benchmarks/swap_simple4.md).
oracle: {clearance: 2}
# Oracle-labelled data aggregation after the first training (benchmarks/aggregation.md).
aggregation: {rounds: 3, queries: 1500, max_states: 6000, finetune_minutes: 4}
# Where a path is long for its ends, also the network's one-way rollouts, and the shortest path
# kept: on the maps where the bidirectional paths miss issue 9's length targets (benchmarks/routes_maps.md).
# Here on every path that is longer than the straight distance (above 1.0): only then does the mean
# reach A*'s, at a median plan of some 0.6 ms against 0.2 (benchmarks/routes_above.md).
planner: {other_routes: true, other_routes_above: 1.0}
