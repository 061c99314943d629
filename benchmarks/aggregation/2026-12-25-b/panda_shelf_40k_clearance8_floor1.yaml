name: panda_shelf
description: 'A 7-DOF Panda-like arm (this project''s panda7.urdf) on a table, reaching
  into a bookshelf in front of it: two side walls, a back panel and four boards, so
  three open compartments face the arm. Like the paper''s Baxter pick task; c-space:
  the seven joint angles within their limits.'
robot:
  kind: urdf
  file: ../../../oraclenet/envs/panda7.urdf
  tip_link: panda_hand
  tool_point:
  - 0.0
  - 0.0
  - 0.1034
  self_collision: true
  allowed_contacts:
  - - panda_link1
    - panda_link3
  - - panda_link2
    - panda_link4
  - - panda_link3
    - panda_link5
bounds:
- - -2.8973
  - 2.8973
- - -1.7628
  - 1.7628
- - -2.8973
  - 2.8973
- - -3.0718
  - -0.0698
- - -2.8973
  - 2.8973
- - -0.0175
  - 3.7525
- - -2.8973
  - 2.8973
obstacles:
- type: box
  size:
  - 2.0
  - 2.0
  - 0.05
  pose:
    xyz:
    - 0.0
    - 0.0
    - -0.026
- type: box
  size:
  - 0.02
  - 1.04
  - 1.06
  pose:
    xyz:
    - 0.71
    - 0.0
    - 0.53
- type: box
  size:
  - 0.37
  - 0.02
  - 1.06
  pose:
    xyz:
    - 0.525
    - -0.51
    - 0.53
- type: box
  size:
  - 0.37
  - 0.02
  - 1.06
  pose:
    xyz:
    - 0.525
    - 0.51
    - 0.53
- type: box
  size:
  - 0.37
  - 1.0
  - 0.02
  pose:
    xyz:
    - 0.525
    - 0.0
    - 0.15
- type: box
  size:
  - 0.37
  - 1.0
  - 0.02
  pose:
    xyz:
    - 0.525
    - 0.0
    - 0.45
- type: box
  size:
  - 0.37
  - 1.0
  - 0.02
  pose:
    xyz:
    - 0.525
    - 0.0
    - 0.75
- type: box
  size:
  - 0.37
  - 1.0
  - 0.02
  pose:
    xyz:
    - 0.525
    - 0.0
    - 1.05
collision:
  resolution: 0.05
oracle:
  kind: ompl
  ompl_planner: rrtconnect
  ompl_time_s: 1.0
  paths: 40000
  shards: 4
  resample_step: 0.1
  sphere_clearance: 0.08
  sphere_clearance_floor: 0.01
planner:
  max_steps: 800
  fallback_time_s: 5.0
  min_step_fraction: 0.3
  tighten_sweeps: 0
aggregation:
  rounds: 4
  queries: 800
  max_states: 2000
  finetune_minutes: 5
  learning_rate: 0.0002
training:
  max_minutes: 50
  epochs: 400
  patience: 20
  threads: 1
