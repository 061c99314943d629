name: difficult4
description: "Difficult 4: nested non-convex rooms: an outer C and an inner C with openings on opposite sides, and doors 6 units wide."
bounds: [[0, 100], [0, 100]]
obstacles:
  - type: polygon   # outer C, opening on the right
    vertices: [[15, 15], [85, 15], [85, 21], [21, 21], [21, 79], [85, 79], [85, 85], [15, 85]]
  - type: polygon   # inner C, opening on the left
    vertices: [[30, 30], [70, 30], [70, 70], [30, 70], [30, 64], [64, 64], [64, 36], [30, 36]]
  - {type: box, size: [4, 20, 2], pose: {xyz: [78, 50, 0]}}
  - {type: box, size: [12, 4, 2], pose: {xyz: [92, 50, 0]}}
# Oracle paths keep a distance of 2 from obstacles: imitating optimal, obstacle-grazing paths puts
# many steps near a corner inside it (benchmarks/swap_difficult4.md).
oracle: {clearance: 2}
# Oracle-labelled data aggregation after the first training (benchmarks/aggregation.md).
aggregation: {rounds: 3, queries: 1500, max_states: 6000, finetune_minutes: 4}
# Where a path is long for its ends, also the network's one-way rollouts, and the shortest path
# kept: on the maps where the bidirectional paths miss issue 9's length targets (benchmarks/routes_maps.md).
# On every path longer than the straight distance: with the corner cuts, 1.0000 of A*'s against 1.0001
# at 1.1, where four in five paths tried them already, for some 8% on the median plan (benchmarks/routes_corners.md).
planner: {other_routes: true, other_routes_above: 1.0}
