name: panda_shelf
description: >-
  A 7-DOF Panda-like arm (this project's panda7.urdf) on a table, reaching into a bookshelf in front of it:
  two side walls, a back panel and four boards, so three open compartments face the arm.
  Like the paper's Baxter pick task; c-space: the seven joint angles within their limits.
robot:
  kind: urdf
  file: panda7.urdf
  tip_link: panda_hand
  tool_point: [0.0, 0.0, 0.1034]  # between the fingertips
  self_collision: true
  # Links two apart whose boxes meet around the joint between them, but which cannot touch within the
  # joint limits (none did in 30,000 random configurations and all limit corners): skipping them saves checks.
  allowed_contacts:
    - [panda_link1, panda_link3]
    - [panda_link2, panda_link4]
    - [panda_link3, panda_link5]
bounds:
  - [-2.8973, 2.8973]
  - [-1.7628, 1.7628]
  - [-2.8973, 2.8973]
  - [-3.0718, -0.0698]
  - [-2.8973, 2.8973]
  - [-0.0175, 3.7525]
  - [-2.8973, 2.8973]
obstacles:
  # the table top, its surface just below the arm's base (z = -0.001)
  - {type: box, size: [2.0, 2.0, 0.05], pose: {xyz: [0.0, 0.0, -0.026]}}
  # the shelf, standing on the table in front of the arm: x 0.35 .. 0.70, y -0.5 .. 0.5, three open
  # compartments (z 0.16 .. 0.44, 0.46 .. 0.74, 0.76 .. 1.04) facing the arm
  - {type: box, size: [0.02, 1.04, 1.06], pose: {xyz: [0.71, 0.0, 0.53]}}     # back panel
  - {type: box, size: [0.37, 0.02, 1.06], pose: {xyz: [0.525, -0.51, 0.53]}}  # left wall
  - {type: box, size: [0.37, 0.02, 1.06], pose: {xyz: [0.525, 0.51, 0.53]}}   # right wall
  - {type: box, size: [0.37, 1.0, 0.02], pose: {xyz: [0.525, 0.0, 0.15]}}     # bottom board
  - {type: box, size: [0.37, 1.0, 0.02], pose: {xyz: [0.525, 0.0, 0.45]}}     # lower board
  - {type: box, size: [0.37, 1.0, 0.02], pose: {xyz: [0.525, 0.0, 0.75]}}     # upper board
  - {type: box, size: [0.37, 1.0, 0.02], pose: {xyz: [0.525, 0.0, 1.05]}}     # top
collision:
  resolution: 0.05
oracle:
  # 7 joints: a grid of useful resolution is out of reach, so RRT-Connect (as the paper's Baxter task),
  # simplified within its budget, then shortened and resampled like the grid paths.
  kind: ompl
  ompl_planner: rrtconnect
  ompl_time_s: 1.0
  paths: 4000
  shards: 2
  resample_step: 0.1
planner:
  # A rollout that has not connected after 200 steps is nearly always stuck against a board, repairing
  # most of its steps; given more, most still connect: of 5 such queries in 300 (fallback off), 3
  # connected within 400 steps and 4 within 800, each in 0.2-0.7 s, against RRT-Connect taking over.
  max_steps: 800
  # The shelf's narrow compartments: RRT-Connect, when it has to take over, sometimes needs more than
  # the default 1 s (with 1 s, 2 of 1,000 benchmark queries went unsolved).
  fallback_time_s: 5.0
  # Where the network is unsure of its way it creeps: the slowest of Table II's queries took 318 steps,
  # most of them a tenth to a half of the 0.1 it was trained to take. A step shorter than 0.3 of that
  # is lengthened to it, along the network's own direction (not past the head it aims at). Side by side
  # on Table II's 488 queries that need the network, and 472 others: the slowest plan 67.0 -> 50.9 ms and
  # 115.6 -> 44.5 ms (the longest rollout 318 -> 215 and 793 -> 300 steps), with the median, repaired
  # share, no-repair success and lengths as they were; 0.4 did worse (benchmarks/min_step.md).
  min_step_fraction: 0.3
  # No corner cuts: each of their checks is an FCL-checked 7-DOF motion, dozens a path (benchmarks/corner_cuts.md).
  tighten_sweeps: 0
# Oracle-labelled data aggregation after the first training, as the shipped model went through it; each
# round fine-tunes on every round's labels at 2e-4 (the training's is 3e-3): a round on its own labels
# alone, or at 1e-3 from a trained model, made it worse (benchmarks/aggregation/2026-12-21/README.md).
# The shipped model went on through rounds 6 to 10 from the command line, on 3,000 labelled states a
# round (benchmarks/aggregation/2026-12-21-b/README.md).
aggregation: {rounds: 4, queries: 800, max_states: 2000, finetune_minutes: 5, learning_rate: 2.0e-4}
