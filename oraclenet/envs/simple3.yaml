name: simple3
description: "Simple 3: a mix of boxes, discs and a convex polygon, widely spaced."
bounds: [[0, 100], [0, 100]]
obstacles:
  - {type: box, size: [30, 10, 2], pose: {xyz: [30, 20, 0]}}
  - {type: cylinder, radius: 10, pose: {xyz: [75, 35, 0]}}
  - {type: polygon, vertices: [[20, 55], [40, 50], [45, 70], [28, 80]]}
  - {type: box, size: [10, 30, 2], pose: {xyz: [70, 75, 0]}}
  - {type: cylinder, radius: 6, pose: {xyz: [50, 45, 0]}}
# Oracle paths keep a distance of 2 from obstacles: imitating optimal, obstacle-grazing paths puts
# many steps near a corner inside it (benchmarks/swap_simple3.md).
oracle: {clearance: 2}
# Oracle-labelled data aggregation after the first training (benchmarks/aggregation.md).
aggregation: {rounds: 3, queries: 1500, max_states: 6000, finetune_minutes: 4}
# Where a path is long for its ends, also the network's one-way rollouts, and the shortest path
# kept: on the maps where the bidirectional paths miss issue 9's length targets (benchmarks/routes_maps.md).
# Here on every path that is longer than the straight distance (above 1.0): only then does the mean
# reach A*'s, at a median plan of some 0.6 ms against 0.2 (benchmarks/routes_above.md).
planner: {other_routes: true, other_routes_above: 1.0}
