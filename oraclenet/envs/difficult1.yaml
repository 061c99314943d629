name: difficult1
description: "Difficult 1: a clutter of 24 boxes with corridors of 6 to 9 units between them."
bounds: [[0, 100], [0, 100]]
obstacles:
  - {type: box, size: [11.3, 8.4, 2], pose: {xyz: [9.3, 8.6, 0]}}
  - {type: box, size: [8.3, 10.5, 2], pose: {xyz: [10.1, 29.5, 0]}}
  - {type: box, size: [8.3, 8.5, 2], pose: {xyz: [8.1, 49.7, 0]}}
  - {type: box, size: [8.6, 9.1, 2], pose: {xyz: [9.7, 71.3, 0]}}
  - {type: box, size: [10.9, 10.0, 2], pose: {xyz: [10.5, 91.8, 0]}}
  - {type: box, size: [12.3, 9.4, 2], pose: {xyz: [31.9, 8.2, 0]}}
  - {type: box, size: [9.5, 12.1, 2], pose: {xyz: [28.6, 28.5, 0]}}
  - {type: box, size: [11.2, 9.9, 2], pose: {xyz: [28.7, 50.3, 0]}}
  - {type: box, size: [8.3, 9.0, 2], pose: {xyz: [30.2, 68.3, 0]}}
  - {type: box, size: [9.6, 10.9, 2], pose: {xyz: [30.7, 89.7, 0]}}
  - {type: box, size: [12.0, 11.5, 2], pose: {xyz: [49.8, 9.2, 0]}}
  - {type: box, size: [10.6, 12.4, 2], pose: {xyz: [49.0, 30.3, 0]}}
  - {type: box, size: [12.9, 8.6, 2], pose: {xyz: [50.9, 69.2, 0]}}
  - {type: box, size: [8.8, 10.4, 2], pose: {xyz: [49.7, 91.0, 0]}}
  - {type: box, size: [11.8, 10.9, 2], pose: {xyz: [68.2, 10.7, 0]}}
  - {type: box, size: [11.5, 11.0, 2], pose: {xyz: [71.5, 29.3, 0]}}
  - {type: box, size: [12.2, 12.7, 2], pose: {xyz: [70.3, 49.8, 0]}}
  - {type: box, size: [8.3, 11.5, 2], pose: {xyz: [69.9, 70.7, 0]}}
  - {type: box, size: [12.1, 9.4, 2], pose: {xyz: [70.6, 92.0, 0]}}
  - {type: box, size: [8.1, 10.3, 2], pose: {xyz: [89.5, 10.7, 0]}}
  - {type: box, size: [8.3, 11.8, 2], pose: {xyz: [88.7, 28.5, 0]}}
  - {type: box, size: [10.0, 12.4, 2], pose: {xyz: [88.5, 49.0, 0]}}
  - {type: box, size: [10.7, 12.4, 2], pose: {xyz: [88.3, 69.8, 0]}}
  - {type: box, size: [9.4, 10.1, 2], pose: {xyz: [91.3, 91.5, 0]}}
# Oracle paths keep a distance of 2 from the boxes: imitating optimal, obstacle-grazing paths puts
# about half the steps near a corner inside it (benchmarks/clearance_difficult1.md).
oracle: {clearance: 2}
# Oracle-labelled data aggregation after the first training (benchmarks/aggregation.md).
aggregation: {rounds: 3, queries: 1500, max_states: 6000, finetune_minutes: 4}
# Where a path is long for its ends, also the network's one-way rollouts, and the shortest path
# kept: on the maps where the bidirectional paths miss issue 9's length targets (benchmarks/routes_maps.md),
# here on every path over 1.05 times its straight distance, about one in three: at 1.1 (the default)
# the paths came to 1.0010 of A*'s, at 1.05 to 0.99990-0.99998, for a median plan some 0.04 ms longer;
# 1.04 gave 0.9999 for 0.1 ms, which took the speed ratio to RRT-Connect to the edge of 10x
# (benchmarks/routes_difficult1.md).
planner: {other_routes: true, other_routes_above: 1.05}
