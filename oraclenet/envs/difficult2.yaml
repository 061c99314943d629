name: difficult2
description: "Difficult 2: three non-convex U and L shaped traps whose mouths face different ways."
bounds: [[0, 100], [0, 100]]
obstacles:
  - type: polygon   # a U opening upwards
    vertices: [[10, 15], [45, 15], [45, 45], [38, 45], [38, 22], [17, 22], [17, 45], [10, 45]]
  - type: polygon   # a U opening to the left
    vertices: [[55, 10], [90, 10], [90, 45], [55, 45], [55, 38], [83, 38], [83, 17], [55, 17]]
  - type: polygon   # an L
    vertices: [[15, 60], [22, 60], [22, 83], [50, 83], [50, 90], [15, 90]]
  - type: polygon   # a U opening downwards
    vertices: [[58, 58], [92, 58], [92, 90], [85, 90], [85, 65], [65, 65], [65, 90], [58, 90]]
# Oracle paths keep a distance of 2 from obstacles: imitating optimal, obstacle-grazing paths puts
# many steps near a corner inside it (benchmarks/swap_difficult2.md).
oracle: {clearance: 2}
# Oracle-labelled data aggregation after the first training (benchmarks/aggregation.md).
aggregation: {rounds: 3, queries: 1500, max_states: 6000, finetune_minutes: 4}
# Where a path is long for its ends, also the network's one-way rollouts, and the shortest path
# kept: on the maps where the bidirectional paths miss issue 9's length targets (benchmarks/routes_maps.md).
planner: {other_routes: true}
