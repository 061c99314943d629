name: difficult3
description: "Difficult 3: four walls with narrow gaps (6 units) at alternating ends: a switchback maze."
bounds: [[0, 100], [0, 100]]
obstacles:
  - {type: box, size: [94, 4, 2], pose: {xyz: [47, 20, 0]}}
  - {type: box, size: [94, 4, 2], pose: {xyz: [53, 40, 0]}}
  - {type: box, size: [94, 4, 2], pose: {xyz: [47, 60, 0]}}
  - {type: box, size: [94, 4, 2], pose: {xyz: [53, 80, 0]}}
  - {type: cylinder, radius: 4, pose: {xyz: [30, 50, 0]}}
  - {type: cylinder, radius: 4, pose: {xyz: [70, 30, 0]}}
# Oracle paths keep a distance of 2 from obstacles: imitating optimal, obstacle-grazing paths puts
# many steps near a corner inside it (benchmarks/swap_difficult3.md).
oracle: {clearance: 2}
# Oracle-labelled data aggregation after the first training (benchmarks/aggregation.md).
aggregation: {rounds: 3, queries: 1500, max_states: 6000, finetune_minutes: 4}
# Where a path is long for its ends, also the network's one-way rollouts, and the shortest path
# kept: on the maps where the bidirectional paths miss issue 9's length targets (benchmarks/routes_maps.md).
planner: {other_routes: true}
