openapi: 3.1.0
info:
  title: OracleNet Service
  description: 'Motion planning that learns, per static environment, to imitate an optimal oracle planner

    (OracleNet, Bency, Qureshi, Yip), then answers path requests in near-fixed time.


    **Versions.** `info.version` is the package''s version. Within one major version the contract only

    grows: new operations, new optional fields, new error codes in `ErrorCode`; clients should ignore

    fields they do not know. Removing or renaming anything takes a new major version.


    **Errors.** Every error has one body, `{"error": {"code", "message", "field"}}`; `code` is one of

    `ErrorCode`, and each operation lists the codes it can answer with under each status.


    **Auth.** With `ORACLENET_API_KEY` set, the routes that create, delete or enqueue need it as a bearer

    token; without it, none does, and this document then declares no security at all.'
  version: 0.1.0
paths:
  /health:
    get:
      tags:
      - health
      summary: The process is up (HEAD too)
      description: 'Liveness: answers while the process serves, whatever Redis or the model store do.'
      operationId: health
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/HealthOut'
              examples:
                health:
                  summary: up
                  value:
                    status: ok
                    version: 0.1.0
                    uptime_s: 0.0322
  /ready:
    get:
      tags:
      - health
      summary: Redis answers and the model store is readable (503 otherwise, for load balancers)
      description: 'Readiness: each check with a short cause; the details (addresses, folders) stay in the log.'
      operationId: ready
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ReadyOut'
              examples:
                ready:
                  summary: ready
                  value:
                    ready: true
                    redis:
                      ok: true
                      detail: PING answered
                    model_store:
                      ok: true
                      detail: 3 environment folder(s)
        '503':
          description: 'not ready: the body says which check failed'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ReadyOut'
              examples:
                not_ready:
                  summary: Redis does not answer
                  value:
                    ready: false
                    redis:
                      ok: false
                      detail: Redis does not answer (ConnectionError)
                    model_store:
                      ok: true
                      detail: 3 environment folder(s)
  /environments:
    get:
      tags:
      - environments
      summary: Built-in and user environments
      description: 'Every environment this server knows, built-in first, with its robot, its c-space''s dimension and

        whether a trained model serves it (`active_version`).'
      operationId: listEnvironments
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/EnvironmentList'
              examples:
                environment_list:
                  summary: three of the environments
                  value:
                    environments:
                    - name: arm4
                      builtin: true
                      description: 'Arm 4: a 4-link planar arm (links 0.8, 0.7, 0.6, 0.5) among five obstacles within its reach, as the paper''s 4-link manipulator; the base joint is continuous.'
                      robot: planar_arm
                      dof: 4
                      trained: true
                      active_version: 20261222T011322-6e7a42-4bb60c74
                    - name: difficult3
                      builtin: true
                      description: 'Difficult 3: four walls with narrow gaps (6 units) at alternating ends: a switchback maze.'
                      robot: point
                      dof: 2
                      trained: true
                      active_version: 20261217T022839-a42d53-898e685d
                    - name: corridor
                      builtin: false
                      description: ''
                      robot: point
                      dof: 2
                      trained: false
    post:
      tags:
      - environments
      summary: Create an environment from a spec (geometry inline)
      description: 'Add a user environment: its bounds, robot (a point, a planar arm or a URDF arm), obstacles with

        their geometry inline, and the settings of its oracle, network, training and planner; or an

        occupancy map (a ROS `map_server` image or a MovingAI `.map`, in base64), whose occupied cells

        become boxes. It is checked (finite, within this server''s caps, with free space to plan in)

        before it is stored; it has no model until a `pipeline` job has trained one. `Location` names

        the new environment.'
      operationId: createEnvironment
      requestBody:
        content:
          application/json:
            schema:
              oneOf:
              - $ref: '#/components/schemas/EnvironmentSpec'
              - $ref: '#/components/schemas/EnvironmentFromMap'
              title: Body
            examples:
              environment_spec_2d:
                summary: a 40 × 40 map with one wall
                value:
                  name: corridor
                  bounds:
                  - - 0
                    - 40
                  - - 0
                    - 40
                  obstacles:
                  - type: box
                    size:
                    - 30
                    - 4
                    - 2
                    pose:
                      xyz:
                      - 15
                      - 20
                      - 0
                  oracle:
                    nodes_per_axis: 40
                    paths: 2000
                  training:
                    max_minutes: 2
              environment_from_map:
                summary: 'a MovingAI map (base64): its walls become boxes'
                value:
                  name: walled
                  occupancy:
                    format: movingai
                    data: dHlwZSBvY3RpbGUKaGVpZ2h0IDEyCndpZHRoIDE2Cm1hcAouLi4uLi4uLi4uLi4uLi4uCi4uLi4uLi4uLi4uLi4uLi4KLi4uLi4uLkBALi4uLi4uLgouLi4uLi4uQEAuLi4uLi4uCi4uLi4uLi5AQC4uLi4uLi4KLi4uLi4uLkBALi4uLi4uLgouLi4uLi4uQEAuLi4uLi4uCi4uLi4uLi5AQC4uLi4uLi4KLi4uLi4uLkBALi4uLi4uLgouLi4uLi4uQEAuLi4uLi4uCi4uLi4uLi4uLi4uLi4uLi4KLi4uLi4uLi4uLi4uLi4uLgo=
                  training:
                    max_minutes: 2
        required: true
      responses:
        '201':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/EnvironmentDetail'
              examples:
                environment_created:
                  summary: the environment as stored
                  value:
                    name: corridor
                    builtin: false
                    trained: false
                    spec_hash: 88427548bea156e6
                    world_hash: 1bbc4d3f688b9aab
                    spec:
                      name: corridor
                      description: ''
                      robot:
                        kind: point
                        radius: 0.0
                      bounds:
                      - - 0.0
                        - 40.0
                      - - 0.0
                        - 40.0
                      obstacles:
                      - type: box
                        size:
                        - 30.0
                        - 4.0
                        - 2.0
                        pose:
                          xyz:
                          - 15.0
                          - 20.0
                          - 0.0
                          rpy:
                          - 0.0
                          - 0.0
                          - 0.0
                      collision:
                        resolution: 0.5
                      oracle:
                        kind: grid
                        nodes_per_axis: 40
                        connectivity: full
                        paths: 2000
                        shards: 1
                        ompl_planner: rrtconnect
                        ompl_time_s: 1.0
                        ompl_tries: 1
                        validation_fraction: 0.2
                        shorten: true
                        resample_step: 2.0
                        seed: 0
                      network:
                        kind: mlp
                        layers: 3
                        units: 256
                        goal_offset: true
                      training:
                        epochs: 60
                        batch_size: 64
                        learning_rate: 0.003
                        patience: 8
                        max_minutes: 2.0
                        seed: 0
                        threads: 0
                      planner:
                        max_steps: 150
                        repair_tries: 40
                        fallback: rrtconnect
                        fallback_time_s: 1.0
                        rrtstar_time_s: 1.0
                        shortcut_attempts: 40
                        other_routes_above: 1.1
                        other_routes: false
                        min_step_fraction: 0.0
                      aggregation:
                        rounds: 0
                        queries: 1000
                        max_states: 4000
                        shards: 1
                        finetune_minutes: 5.0
                        learning_rate: 0.001
                        eval_queries: 100
                        stall_fraction: 0.1
                        deviation_steps: 1.0
                        seed: 1
                        distil_base: false
                    models: []
          links:
            getEnvironment:
              operationId: getEnvironment
              parameters:
                name: $response.body#/name
              description: the environment just created
            submitJob:
              operationId: submitJob
              parameters:
                name: $response.body#/name
              description: 'train it: a `pipeline` job makes its dataset, then its model'
            renderEnvironment:
              operationId: renderEnvironment
              parameters:
                name: $response.body#/name
              description: draw it
            deleteEnvironment:
              operationId: deleteEnvironment
              parameters:
                name: $response.body#/name
              description: delete it, with its datasets, models and jobs
            plan:
              operationId: plan
              requestBody:
                environment: $response.body#/name
                start:
                - $response.body#/spec/bounds/0/0
                - $response.body#/spec/bounds/1/0
                goal:
                - $response.body#/spec/bounds/0/1
                - $response.body#/spec/bounds/1/1
                planner: astar
              description: plan across it, corner to corner (a 2D environment; A* once its grid is built, OracleNet once trained)
        '409':
          description: '`ENVIRONMENT_EXISTS`: an environment of that name exists already'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
              examples:
                ENVIRONMENT_EXISTS:
                  summary: ENVIRONMENT_EXISTS
                  value:
                    error:
                      code: ENVIRONMENT_EXISTS
                      message: an environment named 'corridor' exists already
        '413':
          description: '`PAYLOAD_TOO_LARGE`: the request body is over the server''s limit'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
              examples:
                PAYLOAD_TOO_LARGE:
                  summary: PAYLOAD_TOO_LARGE
                  value:
                    error:
                      code: PAYLOAD_TOO_LARGE
                      message: request bodies are limited to 2000000 bytes
        '422':
          description: '`INVALID_SPEC`: the spec does not describe a usable environment; `VALIDATION_ERROR`: the request does not match its schema; `LIMIT_EXCEEDED`: a number above this server''s caps'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
              examples:
                INVALID_SPEC:
                  summary: INVALID_SPEC
                  value:
                    error:
                      code: INVALID_SPEC
                      message: 'none of 2000 random configurations is free: the obstacles (or the robot itself) fill the space'
                      field: obstacles
                VALIDATION_ERROR:
                  summary: VALIDATION_ERROR
                  value:
                    error:
                      code: VALIDATION_ERROR
                      message: 'start: Field required'
                      field: start
                LIMIT_EXCEEDED:
                  summary: LIMIT_EXCEEDED
                  value:
                    error:
                      code: LIMIT_EXCEEDED
                      message: paths is 5000000; at most 2000000
                      field: paths
        '429':
          description: '`QUOTA_EXCEEDED`: a quota is full: try again after `Retry-After` seconds'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
              examples:
                QUOTA_EXCEEDED:
                  summary: QUOTA_EXCEEDED
                  value:
                    error:
                      code: QUOTA_EXCEEDED
                      message: environment 'corridor' has 60 jobs not ended yet; at most 60
  /environments/{name}:
    get:
      tags:
      - environments
      summary: An environment's spec and models
      description: 'The environment''s full spec, its hashes (the spec''s, and the world''s that models are tied to),

        and every stored model version with its training figures; `active` marks the one that serves.'
      operationId: getEnvironment
      parameters:
      - name: name
        in: path
        required: true
        schema:
          type: string
          title: Name
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/EnvironmentDetail'
              examples:
                environment_detail:
                  summary: a built-in environment, with its model versions
                  value:
                    name: arm4
                    builtin: true
                    trained: true
                    spec_hash: 6a32d4b7ae521638
                    world_hash: fca05d1a3098b220
                    spec:
                      name: arm4
                      description: 'Arm 4: a 4-link planar arm (links 0.8, 0.7, 0.6, 0.5) among five obstacles within its reach, as the paper''s 4-link manipulator; the base joint is continuous.'
                      robot:
                        kind: planar_arm
                        base:
                        - 0.0
                        - 0.0
                        links:
                        - length: 0.8
                          width: 0.1
                        - length: 0.7
                          width: 0.1
                        - length: 0.6
                          width: 0.1
                        - length: 0.5
                          width: 0.1
                        link_shape: box
                      bounds:
                      - - 0.0
                        - 6.2832
                      - - -3.1416
                        - 3.1416
                      - - -3.1416
                        - 3.1416
                      - - -3.1416
                        - 3.1416
                      obstacles:
                      - type: box
                        size:
                        - 0.5
                        - 0.5
                        - 2.0
                        pose:
                          xyz:
                          - 1.6
                          - 1.1
                          - 0.0
                          rpy:
                          - 0.0
                          - 0.0
                          - 0.0
                      - type: cylinder
                        radius: 0.35
                        height: 2.0
                        pose:
                          xyz:
                          - -1.5
                          - 1.0
                          - 0.0
                          rpy:
                          - 0.0
                          - 0.0
                          - 0.0
                      - type: box
                        size:
                        - 0.6
                        - 0.3
                        - 2.0
                        pose:
                          xyz:
                          - 0.3
                          - -1.8
                          - 0.0
                          rpy:
                          - 0.0
                          - 0.0
                          - 0.4
                      - type: cylinder
                        radius: 0.25
                        height: 2.0
                        pose:
                          xyz:
                          - -1.3
                          - -1.5
                          - 0.0
                          rpy:
                          - 0.0
                          - 0.0
                          - 0.0
                      - type: box
                        size:
                        - 0.3
                        - 0.8
                        - 2.0
                        pose:
                          xyz:
                          - 2.2
                          - -0.6
                          - 0.0
                          rpy:
                          - 0.0
                          - 0.0
                          - 0.0
                      continuous:
                      - true
                      - false
                      - false
                      - false
                      collision:
                        resolution: 0.05
                      oracle:
                        kind: grid
                        nodes_per_axis: 40
                        connectivity: orthogonal
                        edge_resolution: 0.08
                        paths: 20000
                        targets_per_source: 200
                        shards: 2
                        ompl_planner: rrtconnect
                        ompl_time_s: 1.0
                        ompl_tries: 1
                        validation_fraction: 0.2
                        shorten: true
                        resample_step: 0.1
                        seed: 0
                        clearance: 0.63
                      network:
                        kind: mlp
                        layers: 3
                        units: 256
                        goal_offset: true
                      training:
                        epochs: 60
                        batch_size: 64
                        learning_rate: 0.003
                        patience: 8
                        max_minutes: 12.0
                        seed: 0
                        threads: 0
                      planner:
                        max_steps: 200
                        repair_tries: 40
                        fallback: rrtconnect
                        fallback_time_s: 1.0
                        rrtstar_time_s: 1.0
                        shortcut_attempts: 40
                        other_routes_above: 1.1
                        other_routes: true
                        other_routes_repairs: 5
                        min_step_fraction: 0.0
                      aggregation:
                        rounds: 2
                        queries: 600
                        max_states: 1500
                        shards: 1
                        finetune_minutes: 4.0
                        learning_rate: 0.001
                        eval_queries: 100
                        stall_fraction: 0.1
                        deviation_steps: 1.0
                        seed: 1
                        distil_base: false
                    models:
                    - version: 20261212T230554-84e726-70b8565f
                      active: false
                      spec_hash: 70b8565f2d71d53a
                      best_val_loss: 0.0293
                      train_time_s: 696.5042
                      epochs_run: 18
                      command: oraclenet train arm4 --threads 1
                    - version: 20261212T234420-0ccf88-80cfdca5
                      active: false
                      spec_hash: 80cfdca51a0ba373
                      best_val_loss: 0.0283
                      train_time_s: 1196.8376
                      epochs_run: 47
                      command: oraclenet train arm4 --threads 1 --max-minutes 20
                    - version: 20261216T072507-010f28-47976a2b
                      active: false
                      spec_hash: 47976a2b1437bbfe
                      best_val_loss: 0.0257
                      train_time_s: 222.9451
                      epochs_run: 11
                      command: oraclenet aggregate arm4 --rounds 2 --minutes 4 --queries 600 --max-states 1500 --threads 1
                    - version: 20261216T073413-01214c-47976a2b
                      active: false
                      spec_hash: 47976a2b1437bbfe
                      best_val_loss: 0.0275
                      train_time_s: 243.4028
                      epochs_run: 8
                      command: oraclenet aggregate arm4 --rounds 2 --minutes 4 --queries 600 --max-states 1500 --threads 1
                    - version: 20261216T174955-fd931b-348e92b5
                      active: false
                      spec_hash: 348e92b5769a6022
                      best_val_loss: 0.0274
                      train_time_s: 346.256
                      epochs_run: 6
                      command: oraclenet aggregate arm4 --rounds 2 --minutes 6 --queries 800 --max-states 2500 --threads 1
                    - version: 20261216T180559-786561-348e92b5
                      active: false
                      spec_hash: 348e92b5769a6022
                      best_val_loss: 0.0299
                      train_time_s: 309.0123
                      epochs_run: 5
                      command: oraclenet aggregate arm4 --rounds 2 --minutes 6 --queries 800 --max-states 2500 --threads 1
                    - version: 20261217T033601-4df608-d8bbdbc7
                      active: false
                      spec_hash: d8bbdbc7b49d6032
                      best_val_loss: 0.0445
                      train_time_s: 345.5925
                      epochs_run: 8
                      command: oraclenet aggregate arm4 --rounds 2 --minutes 6 --queries 800 --max-states 2500 --threads 1
                    - version: 20261217T053954-cf3c23-6a32d4b7
                      active: false
                      spec_hash: 6a32d4b7ae521638
                      best_val_loss: 0.051
                      train_time_s: 226.344
                      epochs_run: 7
                      command: oraclenet aggregate arm4 --threads 1
                    - version: 20261222T011322-6e7a42-4bb60c74
                      active: true
                      spec_hash: 4bb60c7413c966b2
                      best_val_loss: 0.0553
                      train_time_s: 301.7095
                      epochs_run: 6
                      command: oraclenet --data-dir /tmp/t4/data --models-dir /tmp/t4/models aggregate arm4 --rounds 4 --minutes 5 --queries 800 --max-states 2000 --learning-rate 5e-4 --eval-queries 300 --threads 1
        '404':
          description: '`UNKNOWN_ENVIRONMENT`: no environment of that name'
          content:
            application/json:
              examples:
                UNKNOWN_ENVIRONMENT:
                  summary: UNKNOWN_ENVIRONMENT
                  value:
                    error:
                      code: UNKNOWN_ENVIRONMENT
                      message: no environment named 'corridor'
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '422':
          description: '`VALIDATION_ERROR`: the request does not match its schema'
          content:
            application/json:
              examples:
                VALIDATION_ERROR:
                  summary: VALIDATION_ERROR
                  value:
                    error:
                      code: VALIDATION_ERROR
                      message: 'start: Field required'
                      field: start
              schema:
                $ref: '#/components/schemas/ErrorResponse'
    delete:
      tags:
      - environments
      summary: Delete a user environment with its datasets and models
      description: 'Cancel every job of the environment, then delete its spec, datasets and models. Built-in

        environments cannot be deleted (403).'
      operationId: deleteEnvironment
      parameters:
      - name: name
        in: path
        required: true
        schema:
          type: string
          title: Name
      responses:
        '204':
          description: Successful Response
        '403':
          description: '`BUILTIN_ENVIRONMENT`: built-in environments cannot be replaced or deleted'
          content:
            application/json:
              examples:
                BUILTIN_ENVIRONMENT:
                  summary: BUILTIN_ENVIRONMENT
                  value:
                    error:
                      code: BUILTIN_ENVIRONMENT
                      message: '''simple1'' is a built-in environment and cannot be deleted'
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '404':
          description: '`UNKNOWN_ENVIRONMENT`: no environment of that name'
          content:
            application/json:
              examples:
                UNKNOWN_ENVIRONMENT:
                  summary: UNKNOWN_ENVIRONMENT
                  value:
                    error:
                      code: UNKNOWN_ENVIRONMENT
                      message: no environment named 'corridor'
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '422':
          description: '`VALIDATION_ERROR`: the request does not match its schema'
          content:
            application/json:
              examples:
                VALIDATION_ERROR:
                  summary: VALIDATION_ERROR
                  value:
                    error:
                      code: VALIDATION_ERROR
                      message: 'start: Field required'
                      field: start
              schema:
                $ref: '#/components/schemas/ErrorResponse'
  /environments/{name}/render.png:
    get:
      tags:
      - environments
      summary: Draw an environment, and the planned path when start and goal are given
      description: 'A PNG of the environment: the map of a point robot''s world, or a planar arm in its workspace

        (a URDF arm in a fixed 3D view with its end-effector''s trace). Given both `start` and `goal`, the

        path `planner` finds is drawn over it, as `POST /plan` would answer it.'
      operationId: renderEnvironment
      parameters:
      - name: name
        in: path
        required: true
        schema:
          type: string
          title: Name
      - name: start
        in: query
        required: false
        schema:
          anyOf:
          - type: string
            maxLength: 512
          - type: 'null'
          description: comma-separated, e.g. 10,10
          title: Start
        description: comma-separated, e.g. 10,10
      - name: goal
        in: query
        required: false
        schema:
          anyOf:
          - type: string
            maxLength: 512
          - type: 'null'
          description: comma-separated, e.g. 90,90
          title: Goal
        description: comma-separated, e.g. 90,90
      - name: planner
        in: query
        required: false
        schema:
          type: string
          pattern: ^(oraclenet|astar|rrtstar|rrtconnect)$
          default: oraclenet
          title: Planner
      responses:
        '200':
          description: a PNG drawing
          content:
            image/png: {}
        '404':
          description: '`UNKNOWN_ENVIRONMENT`: no environment of that name'
          content:
            application/json:
              examples:
                UNKNOWN_ENVIRONMENT:
                  summary: UNKNOWN_ENVIRONMENT
                  value:
                    error:
                      code: UNKNOWN_ENVIRONMENT
                      message: no environment named 'corridor'
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '409':
          description: '`MODEL_NOT_TRAINED`: the environment has no trained model yet: submit a pipeline; `GRID_NOT_BUILT`: A* needs the environment''s grid, which a dataset job builds'
          content:
            application/json:
              examples:
                MODEL_NOT_TRAINED:
                  summary: MODEL_NOT_TRAINED
                  value:
                    error:
                      code: MODEL_NOT_TRAINED
                      message: 'environment ''corridor'' has no trained model yet: submit a `pipeline` job, or use planner `astar`'
                GRID_NOT_BUILT:
                  summary: GRID_NOT_BUILT
                  value:
                    error:
                      code: GRID_NOT_BUILT
                      message: 'environment ''corridor'' has no A* grid yet: it is built by a `dataset` or `pipeline` job'
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '422':
          description: '`PLANNER_UNAVAILABLE`: the planner does not apply to this environment (A* needs a grid oracle); `START_STATE_INVALID`: the start is not a configuration of this c-space (size, bounds, NaN); `GOAL_STATE_INVALID`: the goal is not a configuration of this c-space (size, bounds, NaN); `START_STATE_IN_COLLISION`: the start is in collision; `GOAL_STATE_IN_COLLISION`: the goal is in collision; `PLANNING_FAILED`: the planner found no path (e.g. start and goal in different components); `VALIDATION_ERROR`: the request does not match its schema'
          content:
            application/json:
              examples:
                PLANNER_UNAVAILABLE:
                  summary: PLANNER_UNAVAILABLE
                  value:
                    error:
                      code: PLANNER_UNAVAILABLE
                      message: 'A* plans on a grid oracle''s grid, and environment ''panda_shelf'' has an OMPL oracle: use planner `oraclenet`, `rrtconnect` or `rrtstar`'
                      field: planner
                START_STATE_INVALID:
                  summary: START_STATE_INVALID
                  value:
                    error:
                      code: START_STATE_INVALID
                      message: start has 3 values; this c-space has 2
                GOAL_STATE_INVALID:
                  summary: GOAL_STATE_INVALID
                  value:
                    error:
                      code: GOAL_STATE_INVALID
                      message: 'goal [120.0, 50.0] is outside the bounds [[0.0, 100.0], [0.0, 100.0]]: axis 0 (a joint, for an arm) is 120.0, beyond its limits [0.0, 100.0]'
                START_STATE_IN_COLLISION:
                  summary: START_STATE_IN_COLLISION
                  value:
                    error:
                      code: START_STATE_IN_COLLISION
                      message: start [0.3, 0.5, -0.4, 0.2] is in collision
                GOAL_STATE_IN_COLLISION:
                  summary: GOAL_STATE_IN_COLLISION
                  value:
                    error:
                      code: GOAL_STATE_IN_COLLISION
                      message: goal [50.0, 50.0] is in collision
                PLANNING_FAILED:
                  summary: PLANNING_FAILED
                  value:
                    error:
                      code: PLANNING_FAILED
                      message: 'astar found no path: start and goal are not connected on the grid'
                VALIDATION_ERROR:
                  summary: VALIDATION_ERROR
                  value:
                    error:
                      code: VALIDATION_ERROR
                      message: 'start: Field required'
                      field: start
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '503':
          description: '`ARTIFACT_INVALID`: a stored model or dataset cannot be read'
          content:
            application/json:
              examples:
                ARTIFACT_INVALID:
                  summary: ARTIFACT_INVALID
                  value:
                    error:
                      code: ARTIFACT_INVALID
                      message: model 20261216T091322-a937b3-b0243407 of 'corridor' does not load
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '504':
          description: '`TIMED_OUT`: no path within the deadline (`timeout_ms`, or the environment''s default)'
          content:
            application/json:
              examples:
                TIMED_OUT:
                  summary: TIMED_OUT
                  value:
                    error:
                      code: TIMED_OUT
                      message: no path within 5 ms (deadline reached)
              schema:
                $ref: '#/components/schemas/ErrorResponse'
  /environments/{name}/jobs:
    post:
      tags:
      - jobs
      summary: Queue dataset generation, training, a benchmark, or a pipeline (dataset then train)
      description: 'Queue work on an environment''s rq workers. A `pipeline` runs the oracle''s dataset (as shards),

        merges it, trains the network and runs the spec''s data-aggregation rounds; the answer, and

        `Location`, are its last job, whose `depends_on` leads back through the others. One dataset,

        training or pipeline per environment at a time (409 `JOB_CONFLICT` names the running one).

        A finished job run again changes nothing: the same inputs never make a second model.'
      operationId: submitJob
      parameters:
      - name: name
        in: path
        required: true
        schema:
          type: string
          title: Name
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/JobRequest'
            examples:
              job_request_pipeline:
                summary: dataset, training and aggregation rounds
                value:
                  kind: pipeline
              job_request_benchmark:
                summary: Table I's columns over 200 queries
                value:
                  kind: benchmark
                  queries: 200
      responses:
        '202':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/JobOut'
              examples:
                job_deferred:
                  summary: 'a pipeline''s answer: its last job, waiting for those it depends on'
                  value:
                    id: 3efaf505-1ef3-44f0-9f6a-523a5262d284
                    kind: train
                    env: corridor
                    status: deferred
                    stage: queued
                    progress: 0.0
                    depends_on:
                    - b4be0930-d2b9-41d0-9649-ac03fbdff9a4
                job_queued:
                  summary: 'queued: the pipeline''s first job'
                  value:
                    id: aafa21a0-242f-4e45-bf9e-b36daf922000
                    kind: dataset_shard
                    env: corridor
                    status: queued
                    stage: queued
                    progress: 0.0
                    enqueued_at: '2026-12-25T00:18:33.841723+00:00'
                    depends_on: []
          links:
            getJob:
              operationId: getJob
              parameters:
                job_id: $response.body#/id
              description: poll the job (for a pipeline, its last stage) until it has ended
            cancelJob:
              operationId: cancelJob
              parameters:
                job_id: $response.body#/id
              description: cancel it while it waits, or stop it while it runs
            deleteJob:
              operationId: deleteJob
              parameters:
                job_id: $response.body#/id
              description: forget it
        '404':
          description: '`UNKNOWN_ENVIRONMENT`: no environment of that name'
          content:
            application/json:
              examples:
                UNKNOWN_ENVIRONMENT:
                  summary: UNKNOWN_ENVIRONMENT
                  value:
                    error:
                      code: UNKNOWN_ENVIRONMENT
                      message: no environment named 'corridor'
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '409':
          description: '`MODEL_NOT_TRAINED`: the environment has no trained model yet: submit a pipeline; `JOB_CONFLICT`: the environment already has a dataset, training or pipeline under way'
          content:
            application/json:
              examples:
                MODEL_NOT_TRAINED:
                  summary: MODEL_NOT_TRAINED
                  value:
                    error:
                      code: MODEL_NOT_TRAINED
                      message: 'environment ''corridor'' has no trained model yet: submit a `pipeline` job, or use planner `astar`'
                JOB_CONFLICT:
                  summary: JOB_CONFLICT
                  value:
                    error:
                      code: JOB_CONFLICT
                      message: '''corridor'' already has a dataset, training or pipeline under way (job 6f1c2a8e-3b7d-4e52-9a10-2c4d5e6f7a8b); wait for it or cancel it'
                      field: kind
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '413':
          description: '`PAYLOAD_TOO_LARGE`: the request body is over the server''s limit'
          content:
            application/json:
              examples:
                PAYLOAD_TOO_LARGE:
                  summary: PAYLOAD_TOO_LARGE
                  value:
                    error:
                      code: PAYLOAD_TOO_LARGE
                      message: request bodies are limited to 2000000 bytes
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '422':
          description: '`VALIDATION_ERROR`: the request does not match its schema; `LIMIT_EXCEEDED`: a number above this server''s caps'
          content:
            application/json:
              examples:
                VALIDATION_ERROR:
                  summary: VALIDATION_ERROR
                  value:
                    error:
                      code: VALIDATION_ERROR
                      message: 'start: Field required'
                      field: start
                LIMIT_EXCEEDED:
                  summary: LIMIT_EXCEEDED
                  value:
                    error:
                      code: LIMIT_EXCEEDED
                      message: paths is 5000000; at most 2000000
                      field: paths
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '429':
          description: '`QUOTA_EXCEEDED`: a quota is full: try again after `Retry-After` seconds'
          content:
            application/json:
              examples:
                QUOTA_EXCEEDED:
                  summary: QUOTA_EXCEEDED
                  value:
                    error:
                      code: QUOTA_EXCEEDED
                      message: environment 'corridor' has 60 jobs not ended yet; at most 60
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '503':
          description: '`QUEUE_UNAVAILABLE`: Redis (the job queue) does not answer'
          content:
            application/json:
              examples:
                QUEUE_UNAVAILABLE:
                  summary: QUEUE_UNAVAILABLE
                  value:
                    error:
                      code: QUEUE_UNAVAILABLE
                      message: Redis does not answer (ConnectionError)
              schema:
                $ref: '#/components/schemas/ErrorResponse'
  /jobs:
    get:
      tags:
      - jobs
      summary: Recent jobs, newest first
      description: Jobs of every environment, newest first, `limit` a page; `next_before` fetches the next.
      operationId: listJobs
      parameters:
      - name: limit
        in: query
        required: false
        schema:
          type: integer
          maximum: 500
          minimum: 1
          default: 50
          title: Limit
      - name: before
        in: query
        required: false
        schema:
          anyOf:
          - type: number
            maximum: 100000000000.0
            minimum: 0
          - type: 'null'
          description: the previous page's `next_before`
          title: Before
        description: the previous page's `next_before`
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/JobList'
              examples:
                job_list:
                  summary: the newest two jobs
                  value:
                    jobs:
                    - id: 8134146b-78f3-4111-87d7-fe651a3775e7
                      kind: benchmark
                      env: corridor
                      status: failed
                      stage: starting
                      progress: 0.0
                      message: benchmark of corridor
                      error: 'oraclenet.errors.ArtifactError: the active model 20261225T001845-d1895f-88427548 of ''corridor'' is missing'
                      enqueued_at: '2026-12-25T00:18:45.730100+00:00'
                      started_at: '2026-12-25T00:18:45.740721+00:00'
                      ended_at: '2026-12-25T00:18:45.750803+00:00'
                      depends_on: []
                    - id: 9869a81a-9445-44e2-8fd0-5cb8809ea41c
                      kind: benchmark
                      env: corridor
                      status: canceled
                      stage: queued
                      progress: 0.0
                      error: canceled before it ran
                      enqueued_at: '2026-12-25T00:18:45.712702+00:00'
                      depends_on: []
                    next_before: 1798157925.713
        '422':
          description: '`VALIDATION_ERROR`: the request does not match its schema'
          content:
            application/json:
              examples:
                VALIDATION_ERROR:
                  summary: VALIDATION_ERROR
                  value:
                    error:
                      code: VALIDATION_ERROR
                      message: 'start: Field required'
                      field: start
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '503':
          description: '`QUEUE_UNAVAILABLE`: Redis (the job queue) does not answer'
          content:
            application/json:
              examples:
                QUEUE_UNAVAILABLE:
                  summary: QUEUE_UNAVAILABLE
                  value:
                    error:
                      code: QUEUE_UNAVAILABLE
                      message: Redis does not answer (ConnectionError)
              schema:
                $ref: '#/components/schemas/ErrorResponse'
  /jobs/{job_id}:
    get:
      tags:
      - jobs
      summary: Status, stage, progress, loss, ETA, result or error of a job
      description: 'A job as it stands: `deferred` while the jobs it depends on run, `queued`, `started` (with

        stage, progress, loss and ETA as it trains), then `finished` with its result, or `failed`,

        `canceled` or `stopped` with its cause in `error`.'
      operationId: getJob
      parameters:
      - name: job_id
        in: path
        required: true
        schema:
          type: string
          title: Job Id
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/JobOut'
              examples:
                job_queued:
                  summary: 'queued: the pipeline''s first job'
                  value:
                    id: aafa21a0-242f-4e45-bf9e-b36daf922000
                    kind: dataset_shard
                    env: corridor
                    status: queued
                    stage: queued
                    progress: 0.0
                    enqueued_at: '2026-12-25T00:18:33.841723+00:00'
                    depends_on: []
                job_deferred:
                  summary: 'a pipeline''s answer: its last job, waiting for those it depends on'
                  value:
                    id: 3efaf505-1ef3-44f0-9f6a-523a5262d284
                    kind: train
                    env: corridor
                    status: deferred
                    stage: queued
                    progress: 0.0
                    depends_on:
                    - b4be0930-d2b9-41d0-9649-ac03fbdff9a4
                job_started:
                  summary: 'training: stage, epoch, loss and ETA'
                  value:
                    id: 3efaf505-1ef3-44f0-9f6a-523a5262d284
                    kind: train
                    env: corridor
                    status: started
                    stage: train
                    progress: 0.5
                    loss: 0.0203
                    val_loss: 0.0185
                    epoch: 30
                    epochs: 60
                    eta_s: 4.877
                    message: epoch 30
                    enqueued_at: '2026-12-25T00:18:34.116565+00:00'
                    started_at: '2026-12-25T00:18:34.121081+00:00'
                    depends_on:
                    - b4be0930-d2b9-41d0-9649-ac03fbdff9a4
                job_finished:
                  summary: finished, with its result
                  value:
                    id: 3efaf505-1ef3-44f0-9f6a-523a5262d284
                    kind: train
                    env: corridor
                    status: finished
                    stage: done
                    progress: 1.0
                    loss: 0.0103
                    val_loss: 0.013
                    epoch: 60
                    epochs: 60
                    eta_s: 0.0
                    message: model 20261225T001845-d1895f-88427548
                    result:
                      environment: corridor
                      version: 20261225T001845-d1895f-88427548
                      best_val_loss: 0.013
                      metrics:
                        best_val_loss: 0.013
                        best_epoch: 60
                        epochs_run: 60
                        stopped: epochs
                        train_time_s: 9.9218
                        train_sequences: 480
                        val_sequences: 120
                        parameters: 133890
                        threads: 1
                      dataset_generated: false
                      elapsed_s: 11.5229
                    enqueued_at: '2026-12-25T00:18:34.116565+00:00'
                    started_at: '2026-12-25T00:18:34.121475+00:00'
                    ended_at: '2026-12-25T00:18:45.645466+00:00'
                    depends_on:
                    - b4be0930-d2b9-41d0-9649-ac03fbdff9a4
                job_failed:
                  summary: failed, with its cause
                  value:
                    id: 8134146b-78f3-4111-87d7-fe651a3775e7
                    kind: benchmark
                    env: corridor
                    status: failed
                    stage: starting
                    progress: 0.0
                    message: benchmark of corridor
                    error: 'oraclenet.errors.ArtifactError: the active model 20261225T001845-d1895f-88427548 of ''corridor'' is missing'
                    enqueued_at: '2026-12-25T00:18:45.730100+00:00'
                    started_at: '2026-12-25T00:18:45.740721+00:00'
                    ended_at: '2026-12-25T00:18:45.750803+00:00'
                    depends_on: []
                job_canceled:
                  summary: canceled before it ran
                  value:
                    id: 9869a81a-9445-44e2-8fd0-5cb8809ea41c
                    kind: benchmark
                    env: corridor
                    status: canceled
                    stage: queued
                    progress: 0.0
                    error: canceled before it ran
                    enqueued_at: '2026-12-25T00:18:45.712702+00:00'
                    depends_on: []
        '404':
          description: '`UNKNOWN_JOB`: no job of that id (or it was deleted)'
          content:
            application/json:
              examples:
                UNKNOWN_JOB:
                  summary: UNKNOWN_JOB
                  value:
                    error:
                      code: UNKNOWN_JOB
                      message: no job with id '6f1c2a8e-3b7d-4e52-9a10-2c4d5e6f7a8b'
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '422':
          description: '`VALIDATION_ERROR`: the request does not match its schema'
          content:
            application/json:
              examples:
                VALIDATION_ERROR:
                  summary: VALIDATION_ERROR
                  value:
                    error:
                      code: VALIDATION_ERROR
                      message: 'start: Field required'
                      field: start
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '503':
          description: '`QUEUE_UNAVAILABLE`: Redis (the job queue) does not answer'
          content:
            application/json:
              examples:
                QUEUE_UNAVAILABLE:
                  summary: QUEUE_UNAVAILABLE
                  value:
                    error:
                      code: QUEUE_UNAVAILABLE
                      message: Redis does not answer (ConnectionError)
              schema:
                $ref: '#/components/schemas/ErrorResponse'
    delete:
      tags:
      - jobs
      summary: 'Forget a job: cancel or stop it if it has not ended, then delete its record (then 404)'
      description: 'Cancel or stop the job if it has not ended, then delete its record: `getJob` answers 404 after.'
      operationId: deleteJob
      parameters:
      - name: job_id
        in: path
        required: true
        schema:
          type: string
          title: Job Id
      responses:
        '204':
          description: Successful Response
        '404':
          description: '`UNKNOWN_JOB`: no job of that id (or it was deleted)'
          content:
            application/json:
              examples:
                UNKNOWN_JOB:
                  summary: UNKNOWN_JOB
                  value:
                    error:
                      code: UNKNOWN_JOB
                      message: no job with id '6f1c2a8e-3b7d-4e52-9a10-2c4d5e6f7a8b'
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '422':
          description: '`VALIDATION_ERROR`: the request does not match its schema'
          content:
            application/json:
              examples:
                VALIDATION_ERROR:
                  summary: VALIDATION_ERROR
                  value:
                    error:
                      code: VALIDATION_ERROR
                      message: 'start: Field required'
                      field: start
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '503':
          description: '`QUEUE_UNAVAILABLE`: Redis (the job queue) does not answer'
          content:
            application/json:
              examples:
                QUEUE_UNAVAILABLE:
                  summary: QUEUE_UNAVAILABLE
                  value:
                    error:
                      code: QUEUE_UNAVAILABLE
                      message: Redis does not answer (ConnectionError)
              schema:
                $ref: '#/components/schemas/ErrorResponse'
  /jobs/{job_id}/cancel:
    post:
      tags:
      - jobs
      summary: Cancel a queued job or stop a running one (it stays readable, as canceled or stopped)
      description: 'Cancel a job that waits, or stop one that runs; the jobs that depend on it end too, with the

        cause. A job that has already ended answers 409 `JOB_NOT_CANCELLABLE`.'
      operationId: cancelJob
      parameters:
      - name: job_id
        in: path
        required: true
        schema:
          type: string
          title: Job Id
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/JobOut'
              examples:
                job_canceled:
                  summary: canceled before it ran
                  value:
                    id: 9869a81a-9445-44e2-8fd0-5cb8809ea41c
                    kind: benchmark
                    env: corridor
                    status: canceled
                    stage: queued
                    progress: 0.0
                    error: canceled before it ran
                    enqueued_at: '2026-12-25T00:18:45.712702+00:00'
                    depends_on: []
        '404':
          description: '`UNKNOWN_JOB`: no job of that id (or it was deleted)'
          content:
            application/json:
              examples:
                UNKNOWN_JOB:
                  summary: UNKNOWN_JOB
                  value:
                    error:
                      code: UNKNOWN_JOB
                      message: no job with id '6f1c2a8e-3b7d-4e52-9a10-2c4d5e6f7a8b'
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '409':
          description: '`JOB_NOT_CANCELLABLE`: the job has already ended'
          content:
            application/json:
              examples:
                JOB_NOT_CANCELLABLE:
                  summary: JOB_NOT_CANCELLABLE
                  value:
                    error:
                      code: JOB_NOT_CANCELLABLE
                      message: job 6f1c2a8e-3b7d-4e52-9a10-2c4d5e6f7a8b has already ended (finished)
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '422':
          description: '`VALIDATION_ERROR`: the request does not match its schema'
          content:
            application/json:
              examples:
                VALIDATION_ERROR:
                  summary: VALIDATION_ERROR
                  value:
                    error:
                      code: VALIDATION_ERROR
                      message: 'start: Field required'
                      field: start
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '503':
          description: '`QUEUE_UNAVAILABLE`: Redis (the job queue) does not answer'
          content:
            application/json:
              examples:
                QUEUE_UNAVAILABLE:
                  summary: QUEUE_UNAVAILABLE
                  value:
                    error:
                      code: QUEUE_UNAVAILABLE
                      message: Redis does not answer (ConnectionError)
              schema:
                $ref: '#/components/schemas/ErrorResponse'
  /plan:
    post:
      tags:
      - planning
      summary: Plan a path between two configurations
      description: 'Plan from `start` to `goal` in a built-in or user environment. The default planner, OracleNet,

        rolls the environment''s trained network out from both ends, repairs waypoints that land in

        collision, and rewires the stitched path; `stats` says how much of the answer was the network''s

        (`direct` when one straight motion sufficed, `fallback` when RRT-Connect had to finish it).

        `astar`, `rrtstar` and `rrtconnect` plan the same query with the oracle and the sampling planners.

        With `Accept: image/png` the answer is the path drawn over the environment (2D and planar arms).'
      operationId: plan
      parameters:
      - name: accept
        in: header
        required: false
        schema:
          anyOf:
          - type: string
          - type: 'null'
          title: Accept
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/PlanRequest'
            examples:
              plan_2d_request:
                summary: a point robot on the paper's difficult3 map
                value:
                  environment: difficult3
                  start:
                  - 5
                  - 5
                  goal:
                  - 95
                  - 95
              plan_arm_request:
                summary: the planar 4-link arm, in joint space (radians)
                value:
                  environment: arm4
                  start:
                  - 0.3
                  - 1.2
                  - -0.4
                  - 0.2
                  goal:
                  - 3.5
                  - -0.6
                  - 0.8
                  - -0.3
              plan_routes_request:
                summary: simple1, which takes no other routes unasked, asked for them
                value:
                  environment: simple1
                  start:
                  - 48
                  - 94
                  goal:
                  - 15
                  - 67
                  options:
                    other_routes: true
              plan_user_request:
                summary: on a user environment, once its pipeline has trained it
                value:
                  environment: corridor
                  start:
                  - 5
                  - 35
                  goal:
                  - 5
                  - 5
      responses:
        '200':
          description: 'the plan as JSON, or drawn as PNG with `Accept: image/png`'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/PlanOut'
              examples:
                plan_2d_response:
                  summary: its plan
                  value:
                    path:
                    - - 5.0
                      - 5.0
                    - - 95.5539
                      - 17.5875
                    - - 94.2084
                      - 23.5483
                    - - 68.3474
                      - 35.8082
                    - - 4.949
                      - 37.0675
                    - - 4.4281
                      - 41.7978
                    - - 66.7005
                      - 51.7475
                    - - 93.979
                      - 57.5392
                    - - 95.4865
                      - 59.1111
                    - - 94.5929
                      - 63.2851
                    - - 4.4825
                      - 77.3151
                    - - 5.5265
                      - 83.2372
                    - - 95.0
                      - 95.0
                    success: true
                    length: 479.1731
                    planner: oraclenet
                    stats:
                      steps: 403
                      proposals: 506
                      repairs: 0
                      collision_checks: 2618
                      waypoints_before_rewire: 208
                      neural_success: true
                      fallback: false
                      timed_out: false
                      direct: false
                      rollouts: 3
                      route: bidirectional
                    timings:
                      validate_s: 0.0001
                      rollout_s: 0.0465
                      rewire_s: 0.0408
                      routes_s: 0.0055
                      total_s: 0.0929
                    message: ''
                plan_arm_response:
                  summary: its plan
                  value:
                    path:
                    - - 0.3
                      - 1.2
                      - -0.4
                      - 0.2
                    - - 1.2748
                      - 1.3874
                      - 1.5451
                      - 0.0016
                    - - 1.7314
                      - 1.1325
                      - 1.6233
                      - -0.0593
                    - - 2.2703
                      - 0.7026
                      - 1.516
                      - -0.1315
                    - - 2.3697
                      - 0.6085
                      - 1.4731
                      - -0.1449
                    - - 3.5
                      - -0.6
                      - 0.8
                      - -0.3
                    success: true
                    length: 5.3635
                    planner: oraclenet
                    stats:
                      steps: 146
                      proposals: 175
                      repairs: 0
                      collision_checks: 765
                      waypoints_before_rewire: 60
                      neural_success: true
                      fallback: false
                      timed_out: false
                      direct: false
                      rollouts: 3
                      route: from_start
                    timings:
                      validate_s: 0.0001
                      rollout_s: 0.0008
                      rewire_s: 0.001
                      routes_s: 0.002
                      total_s: 0.0039
                    message: ''
                plan_routes_response:
                  summary: 'its plan, from the one-way rollout from the goal: shorter'
                  value:
                    path:
                    - - 48.0
                      - 94.0
                    - - 15.2541
                      - 83.4519
                    - - 15.0
                      - 67.0
                    success: true
                    length: 50.8568
                    planner: oraclenet
                    stats:
                      steps: 48
                      proposals: 63
                      repairs: 3
                      collision_checks: 312
                      waypoints_before_rewire: 32
                      neural_success: true
                      fallback: false
                      timed_out: false
                      direct: false
                      rollouts: 3
                      route: from_start
                    timings:
                      validate_s: 0.0001
                      rollout_s: 0.0008
                      rewire_s: 0.0004
                      routes_s: 0.0006
                      total_s: 0.0019
                    message: ''
                plan_user_response:
                  summary: its plan
                  value:
                    path:
                    - - 5.0
                      - 35.0
                    - - 30.0816
                      - 22.0748
                    - - 30.1489
                      - 17.7919
                    - - 29.4731
                      - 17.4239
                    - - 5.0225
                      - 5.0106
                    - - 5.0
                      - 5.0
                    success: true
                    length: 60.7151
                    planner: oraclenet
                    stats:
                      steps: 18
                      proposals: 36
                      repairs: 3
                      collision_checks: 194
                      waypoints_before_rewire: 38
                      neural_success: true
                      fallback: false
                      timed_out: false
                      direct: false
                      rollouts: 1
                      route: bidirectional
                    timings:
                      validate_s: 0.0001
                      rollout_s: 0.0006
                      rewire_s: 0.0002
                      total_s: 0.0008
                    message: ''
            image/png: {}
        '404':
          description: '`UNKNOWN_ENVIRONMENT`: no environment of that name'
          content:
            application/json:
              examples:
                UNKNOWN_ENVIRONMENT:
                  summary: UNKNOWN_ENVIRONMENT
                  value:
                    error:
                      code: UNKNOWN_ENVIRONMENT
                      message: no environment named 'corridor'
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '406':
          description: '`NOT_ACCEPTABLE`: the Accept header names no type this route produces'
          content:
            application/json:
              examples:
                NOT_ACCEPTABLE:
                  summary: NOT_ACCEPTABLE
                  value:
                    error:
                      code: NOT_ACCEPTABLE
                      message: this route answers application/json or image/png
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '409':
          description: '`MODEL_NOT_TRAINED`: the environment has no trained model yet: submit a pipeline; `GRID_NOT_BUILT`: A* needs the environment''s grid, which a dataset job builds'
          content:
            application/json:
              examples:
                MODEL_NOT_TRAINED:
                  summary: MODEL_NOT_TRAINED
                  value:
                    error:
                      code: MODEL_NOT_TRAINED
                      message: 'environment ''corridor'' has no trained model yet: submit a `pipeline` job, or use planner `astar`'
                GRID_NOT_BUILT:
                  summary: GRID_NOT_BUILT
                  value:
                    error:
                      code: GRID_NOT_BUILT
                      message: 'environment ''corridor'' has no A* grid yet: it is built by a `dataset` or `pipeline` job'
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '413':
          description: '`PAYLOAD_TOO_LARGE`: the request body is over the server''s limit'
          content:
            application/json:
              examples:
                PAYLOAD_TOO_LARGE:
                  summary: PAYLOAD_TOO_LARGE
                  value:
                    error:
                      code: PAYLOAD_TOO_LARGE
                      message: request bodies are limited to 2000000 bytes
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '422':
          description: '`PLANNER_UNAVAILABLE`: the planner does not apply to this environment (A* needs a grid oracle); `START_STATE_INVALID`: the start is not a configuration of this c-space (size, bounds, NaN); `GOAL_STATE_INVALID`: the goal is not a configuration of this c-space (size, bounds, NaN); `START_STATE_IN_COLLISION`: the start is in collision; `GOAL_STATE_IN_COLLISION`: the goal is in collision; `PLANNING_FAILED`: the planner found no path (e.g. start and goal in different components); `VALIDATION_ERROR`: the request does not match its schema'
          content:
            application/json:
              examples:
                PLANNER_UNAVAILABLE:
                  summary: PLANNER_UNAVAILABLE
                  value:
                    error:
                      code: PLANNER_UNAVAILABLE
                      message: 'A* plans on a grid oracle''s grid, and environment ''panda_shelf'' has an OMPL oracle: use planner `oraclenet`, `rrtconnect` or `rrtstar`'
                      field: planner
                START_STATE_INVALID:
                  summary: START_STATE_INVALID
                  value:
                    error:
                      code: START_STATE_INVALID
                      message: start has 3 values; this c-space has 2
                GOAL_STATE_INVALID:
                  summary: GOAL_STATE_INVALID
                  value:
                    error:
                      code: GOAL_STATE_INVALID
                      message: 'goal [120.0, 50.0] is outside the bounds [[0.0, 100.0], [0.0, 100.0]]: axis 0 (a joint, for an arm) is 120.0, beyond its limits [0.0, 100.0]'
                START_STATE_IN_COLLISION:
                  summary: START_STATE_IN_COLLISION
                  value:
                    error:
                      code: START_STATE_IN_COLLISION
                      message: start [0.3, 0.5, -0.4, 0.2] is in collision
                GOAL_STATE_IN_COLLISION:
                  summary: GOAL_STATE_IN_COLLISION
                  value:
                    error:
                      code: GOAL_STATE_IN_COLLISION
                      message: goal [50.0, 50.0] is in collision
                PLANNING_FAILED:
                  summary: PLANNING_FAILED
                  value:
                    error:
                      code: PLANNING_FAILED
                      message: 'astar found no path: start and goal are not connected on the grid'
                VALIDATION_ERROR:
                  summary: VALIDATION_ERROR
                  value:
                    error:
                      code: VALIDATION_ERROR
                      message: 'start: Field required'
                      field: start
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '503':
          description: '`ARTIFACT_INVALID`: a stored model or dataset cannot be read'
          content:
            application/json:
              examples:
                ARTIFACT_INVALID:
                  summary: ARTIFACT_INVALID
                  value:
                    error:
                      code: ARTIFACT_INVALID
                      message: model 20261216T091322-a937b3-b0243407 of 'corridor' does not load
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '504':
          description: '`TIMED_OUT`: no path within the deadline (`timeout_ms`, or the environment''s default)'
          content:
            application/json:
              examples:
                TIMED_OUT:
                  summary: TIMED_OUT
                  value:
                    error:
                      code: TIMED_OUT
                      message: no path within 5 ms (deadline reached)
              schema:
                $ref: '#/components/schemas/ErrorResponse'
  /plan/batch:
    post:
      tags:
      - planning
      summary: Plan many queries in one environment at once
      description: Each query is answered in `results`, in order, with its plan or the error code it would have got alone; the batch itself fails only for what concerns all of it (an unknown environment, no trained model, too many queries). OracleNet steps every query's branches through one network call per step.
      operationId: planBatch
      requestBody:
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/PlanBatchRequest'
            examples:
              plan_batch_request:
                summary: two queries on difficult3
                value:
                  environment: difficult3
                  queries:
                  - start:
                    - 5
                    - 5
                    goal:
                    - 95
                    - 95
                  - start:
                    - 5
                    - 95
                    goal:
                    - 95
                    - 5
        required: true
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/PlanBatchOut'
              examples:
                plan_batch_response:
                  summary: each query's plan, in order
                  value:
                    results:
                    - ok: true
                      plan:
                        path:
                        - - 5.0
                          - 5.0
                        - - 95.5539
                          - 17.5875
                        - - 94.2084
                          - 23.5483
                        - - 68.3474
                          - 35.8082
                        - - 4.949
                          - 37.0675
                        - - 4.4281
                          - 41.7978
                        - - 33.6905
                          - 46.4732
                        - - 94.2978
                          - 57.8716
                        - - 95.4865
                          - 59.1111
                        - - 94.5929
                          - 63.2851
                        - - 4.4825
                          - 77.3151
                        - - 5.5265
                          - 83.2372
                        - - 95.0
                          - 95.0
                        success: true
                        length: 479.0671
                        planner: oraclenet
                        stats:
                          steps: 403
                          proposals: 506
                          repairs: 0
                          collision_checks: 2543
                          waypoints_before_rewire: 208
                          neural_success: true
                          fallback: false
                          timed_out: false
                          direct: false
                          rollouts: 3
                          route: bidirectional
                        timings:
                          validate_s: 0.0002
                          rollout_s: 0.0018
                          rewire_s: 0.0006
                          routes_s: 0.0032
                          total_s: 0.0058
                        message: ''
                      status: 200
                    - ok: true
                      plan:
                        path:
                        - - 5.0
                          - 95.0
                        - - 5.9135
                          - 76.3438
                        - - 95.418
                          - 62.2107
                        - - 93.7166
                          - 56.3194
                        - - 64.6117
                          - 48.5271
                        - - 4.5223
                          - 42.5933
                        - - 5.7328
                          - 36.6545
                        - - 77.232
                          - 34.0273
                        - - 95.6108
                          - 22.388
                        - - 95.0
                          - 5.0
                        success: true
                        length: 322.6972
                        planner: oraclenet
                        stats:
                          steps: 378
                          proposals: 456
                          repairs: 0
                          collision_checks: 2048
                          waypoints_before_rewire: 158
                          neural_success: true
                          fallback: false
                          timed_out: false
                          direct: false
                          rollouts: 3
                          route: bidirectional
                        timings:
                          validate_s: 0.0002
                          rollout_s: 0.0018
                          rewire_s: 0.0009
                          routes_s: 0.0029
                          total_s: 0.0058
                        message: ''
                      status: 200
                    succeeded: 2
                    time_s: 0.0327
        '404':
          description: '`UNKNOWN_ENVIRONMENT`: no environment of that name'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
              examples:
                UNKNOWN_ENVIRONMENT:
                  summary: UNKNOWN_ENVIRONMENT
                  value:
                    error:
                      code: UNKNOWN_ENVIRONMENT
                      message: no environment named 'corridor'
        '409':
          description: '`MODEL_NOT_TRAINED`: the environment has no trained model yet: submit a pipeline; `GRID_NOT_BUILT`: A* needs the environment''s grid, which a dataset job builds'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
              examples:
                MODEL_NOT_TRAINED:
                  summary: MODEL_NOT_TRAINED
                  value:
                    error:
                      code: MODEL_NOT_TRAINED
                      message: 'environment ''corridor'' has no trained model yet: submit a `pipeline` job, or use planner `astar`'
                GRID_NOT_BUILT:
                  summary: GRID_NOT_BUILT
                  value:
                    error:
                      code: GRID_NOT_BUILT
                      message: 'environment ''corridor'' has no A* grid yet: it is built by a `dataset` or `pipeline` job'
        '413':
          description: '`PAYLOAD_TOO_LARGE`: the request body is over the server''s limit'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
              examples:
                PAYLOAD_TOO_LARGE:
                  summary: PAYLOAD_TOO_LARGE
                  value:
                    error:
                      code: PAYLOAD_TOO_LARGE
                      message: request bodies are limited to 2000000 bytes
        '422':
          description: '`PLANNER_UNAVAILABLE`: the planner does not apply to this environment (A* needs a grid oracle); `VALIDATION_ERROR`: the request does not match its schema; `LIMIT_EXCEEDED`: a number above this server''s caps'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
              examples:
                PLANNER_UNAVAILABLE:
                  summary: PLANNER_UNAVAILABLE
                  value:
                    error:
                      code: PLANNER_UNAVAILABLE
                      message: 'A* plans on a grid oracle''s grid, and environment ''panda_shelf'' has an OMPL oracle: use planner `oraclenet`, `rrtconnect` or `rrtstar`'
                      field: planner
                VALIDATION_ERROR:
                  summary: VALIDATION_ERROR
                  value:
                    error:
                      code: VALIDATION_ERROR
                      message: 'start: Field required'
                      field: start
                LIMIT_EXCEEDED:
                  summary: LIMIT_EXCEEDED
                  value:
                    error:
                      code: LIMIT_EXCEEDED
                      message: paths is 5000000; at most 2000000
                      field: paths
        '503':
          description: '`ARTIFACT_INVALID`: a stored model or dataset cannot be read'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
              examples:
                ARTIFACT_INVALID:
                  summary: ARTIFACT_INVALID
                  value:
                    error:
                      code: ARTIFACT_INVALID
                      message: model 20261216T091322-a937b3-b0243407 of 'corridor' does not load
components:
  schemas:
    AggregationSettings:
      properties:
        rounds:
          type: integer
          maximum: 10.0
          minimum: 0.0
          title: Rounds
          default: 0
        queries:
          type: integer
          maximum: 100000.0
          minimum: 1.0
          title: Queries
          default: 1000
        max_states:
          type: integer
          maximum: 100000.0
          minimum: 1.0
          title: Max States
          default: 4000
        shards:
          type: integer
          maximum: 64.0
          minimum: 1.0
          title: Shards
          default: 1
        finetune_minutes:
          type: number
          maximum: 120.0
          exclusiveMinimum: 0.0
          title: Finetune Minutes
          default: 5.0
        learning_rate:
          type: number
          exclusiveMaximum: 1.0
          exclusiveMinimum: 0.0
          title: Learning Rate
          default: 0.001
        eval_queries:
          type: integer
          maximum: 10000.0
          minimum: 10.0
          title: Eval Queries
          default: 100
        stall_fraction:
          type: number
          exclusiveMaximum: 1.0
          exclusiveMinimum: 0.0
          title: Stall Fraction
          default: 0.1
        deviation_steps:
          type: number
          maximum: 100.0
          exclusiveMinimum: 0.0
          title: Deviation Steps
          default: 1.0
        seed:
          type: integer
          title: Seed
          default: 1
        distil_base:
          type: boolean
          title: Distil Base
          default: false
        neural_success_floor:
          anyOf:
          - type: number
            maximum: 1.0
            minimum: 0.0
          - type: 'null'
          title: Neural Success Floor
      additionalProperties: false
      type: object
      title: AggregationSettings
      description: 'Oracle-labelled data aggregation (DAgger: Ross, Gordon and Bagnell, 2011), `rounds` times after the

        first training. Each round rolls the current model out on `queries` fresh random queries (in `shards`

        parallel jobs), keeps the states where a branch''s proposal collided, stalled, or left the oracle''s

        path, labels up to `max_states` of them with the oracle''s path from the state to the branch''s target

        (shortened and resampled as the dataset''s paths are), adds them to the training data, and fine-tunes

        the model from its own weights for `finetune_minutes` at `learning_rate`. Each round''s figures, on

        `eval_queries` held-apart queries that no straight motion solves, go in the model''s record.'
    BatchItemOut:
      properties:
        ok:
          type: boolean
          title: Ok
        plan:
          anyOf:
          - $ref: '#/components/schemas/PlanOut'
          - type: 'null'
        error:
          anyOf:
          - $ref: '#/components/schemas/ErrorDetail'
          - type: 'null'
        status:
          type: integer
          title: Status
          description: the status this query alone would have answered with
      additionalProperties: false
      type: object
      required:
      - ok
      - status
      title: BatchItemOut
      description: 'One query''s answer: its plan, or the error it would have got alone (with the HTTP status).'
    BatchQuery:
      properties:
        start:
          items:
            type: number
          type: array
          maxItems: 64
          title: Start
        goal:
          items:
            type: number
          type: array
          maxItems: 64
          title: Goal
        seed:
          anyOf:
          - type: integer
            maximum: 4294967295.0
            minimum: 0.0
          - type: 'null'
          title: Seed
          description: 'this query''s seed (default: options.seed)'
      additionalProperties: false
      type: object
      required:
      - start
      - goal
      title: BatchQuery
    BoxObstacle:
      properties:
        type:
          type: string
          const: box
          title: Type
          default: box
        size:
          prefixItems:
          - type: number
            maximum: 1000000.0
            exclusiveMinimum: 0.0
          - type: number
            maximum: 1000000.0
            exclusiveMinimum: 0.0
          - type: number
            maximum: 1000000.0
            exclusiveMinimum: 0.0
          type: array
          maxItems: 3
          minItems: 3
          title: Size
        pose:
          $ref: '#/components/schemas/Pose'
          default:
            xyz:
            - 0.0
            - 0.0
            - 0.0
            rpy:
            - 0.0
            - 0.0
            - 0.0
      additionalProperties: false
      type: object
      required:
      - size
      title: BoxObstacle
    Check:
      properties:
        ok:
          type: boolean
          title: Ok
        detail:
          type: string
          title: Detail
      additionalProperties: false
      type: object
      required:
      - ok
      - detail
      title: Check
    CollisionSettings:
      properties:
        resolution:
          type: number
          maximum: 1000000.0
          exclusiveMinimum: 0.0
          title: Resolution
          default: 0.5
      additionalProperties: false
      type: object
      title: CollisionSettings
      description: '`resolution` is the largest c-space step between checked configurations along a segment.


        Robots whose swept volume FCL can check exactly (the point robot) check segments exactly, which is

        at least as strict as any resolution.'
    CylinderObstacle:
      properties:
        type:
          type: string
          const: cylinder
          title: Type
          default: cylinder
        radius:
          type: number
          maximum: 1000000.0
          exclusiveMinimum: 0.0
          title: Radius
        height:
          type: number
          maximum: 1000000.0
          exclusiveMinimum: 0.0
          title: Height
          default: 2.0
        pose:
          $ref: '#/components/schemas/Pose'
          default:
            xyz:
            - 0.0
            - 0.0
            - 0.0
            rpy:
            - 0.0
            - 0.0
            - 0.0
      additionalProperties: false
      type: object
      required:
      - radius
      title: CylinderObstacle
      description: A cylinder along its local z axis; in 2D it is a disc of `radius`.
    EnvironmentDetail:
      properties:
        name:
          type: string
          title: Name
        builtin:
          type: boolean
          title: Builtin
        trained:
          type: boolean
          title: Trained
        spec_hash:
          type: string
          title: Spec Hash
        world_hash:
          type: string
          title: World Hash
        spec:
          $ref: '#/components/schemas/EnvironmentSpec'
        models:
          items:
            $ref: '#/components/schemas/ModelVersion'
          type: array
          title: Models
      additionalProperties: false
      type: object
      required:
      - name
      - builtin
      - trained
      - spec_hash
      - world_hash
      - spec
      - models
      title: EnvironmentDetail
    EnvironmentFromMap:
      properties:
        name:
          type: string
          pattern: ^[a-z0-9][a-z0-9_-]{0,62}$
          title: Name
        description:
          type: string
          maxLength: 2000
          title: Description
          default: ''
        occupancy:
          $ref: '#/components/schemas/OccupancySource'
        robot_radius:
          type: number
          maximum: 1000.0
          minimum: 0.0
          title: Robot Radius
          default: 0.0
        oracle:
          anyOf:
          - additionalProperties: true
            type: object
          - type: 'null'
          title: Oracle
          description: oracle settings, over the import's defaults
        training:
          anyOf:
          - additionalProperties: true
            type: object
          - type: 'null'
          title: Training
        network:
          anyOf:
          - additionalProperties: true
            type: object
          - type: 'null'
          title: Network
        planner:
          anyOf:
          - additionalProperties: true
            type: object
          - type: 'null'
          title: Planner
        aggregation:
          anyOf:
          - additionalProperties: true
            type: object
          - type: 'null'
          title: Aggregation
      additionalProperties: false
      type: object
      required:
      - name
      - occupancy
      title: EnvironmentFromMap
      description: 'An environment made from an occupancy map: its occupied cells merged into boxes, its bounds the

        map''s, a point robot; the other settings as in a spec (defaults where left out).'
    EnvironmentList:
      properties:
        environments:
          items:
            $ref: '#/components/schemas/EnvironmentSummary'
          type: array
          title: Environments
      additionalProperties: false
      type: object
      required:
      - environments
      title: EnvironmentList
    EnvironmentSpec:
      properties:
        name:
          type: string
          pattern: ^[a-z0-9][a-z0-9_-]{0,62}$
          title: Name
        description:
          type: string
          maxLength: 2000
          title: Description
          default: ''
        robot:
          oneOf:
          - $ref: '#/components/schemas/PointRobot'
          - $ref: '#/components/schemas/PlanarArmRobot'
          - $ref: '#/components/schemas/SerialArmRobot'
          title: Robot
          description: 'default: a point robot of radius 0'
          discriminator:
            propertyName: kind
            mapping:
              planar_arm: '#/components/schemas/PlanarArmRobot'
              point: '#/components/schemas/PointRobot'
              urdf: '#/components/schemas/SerialArmRobot'
        bounds:
          items:
            prefixItems:
            - type: number
            - type: number
            type: array
            maxItems: 2
            minItems: 2
          type: array
          maxItems: 32
          minItems: 1
          title: Bounds
        obstacles:
          items:
            oneOf:
            - $ref: '#/components/schemas/BoxObstacle'
            - $ref: '#/components/schemas/SphereObstacle'
            - $ref: '#/components/schemas/CylinderObstacle'
            - $ref: '#/components/schemas/PolygonObstacle'
            - $ref: '#/components/schemas/MeshObstacle'
            discriminator:
              propertyName: type
              mapping:
                box: '#/components/schemas/BoxObstacle'
                cylinder: '#/components/schemas/CylinderObstacle'
                mesh: '#/components/schemas/MeshObstacle'
                polygon: '#/components/schemas/PolygonObstacle'
                sphere: '#/components/schemas/SphereObstacle'
          type: array
          maxItems: 2000
          title: Obstacles
        continuous:
          anyOf:
          - items:
              type: boolean
            type: array
          - type: 'null'
          title: Continuous
        collision:
          $ref: '#/components/schemas/CollisionSettings'
          default:
            resolution: 0.5
        oracle:
          $ref: '#/components/schemas/OracleSettings'
          default:
            kind: grid
            nodes_per_axis: 100
            connectivity: full
            paths: 20000
            shards: 1
            ompl_planner: rrtconnect
            ompl_time_s: 1.0
            ompl_tries: 1
            validation_fraction: 0.2
            shorten: true
            resample_step: 2.0
            seed: 0
        network:
          $ref: '#/components/schemas/NetworkSettings'
          default:
            kind: mlp
            layers: 3
            units: 256
            goal_offset: true
        training:
          $ref: '#/components/schemas/TrainingSettings'
          default:
            epochs: 60
            batch_size: 64
            learning_rate: 0.003
            patience: 8
            max_minutes: 12.0
            seed: 0
            threads: 0
        planner:
          $ref: '#/components/schemas/PlannerSettings'
          default:
            max_steps: 150
            repair_tries: 40
            fallback: rrtconnect
            fallback_time_s: 1.0
            rrtstar_time_s: 1.0
            shortcut_attempts: 40
            tighten_sweeps: 8
            other_routes_above: 1.1
            other_routes: false
            min_step_fraction: 0.0
        aggregation:
          $ref: '#/components/schemas/AggregationSettings'
          default:
            rounds: 0
            queries: 1000
            max_states: 4000
            shards: 1
            finetune_minutes: 5.0
            learning_rate: 0.001
            eval_queries: 100
            stall_fraction: 0.1
            deviation_steps: 1.0
            seed: 1
            distil_base: false
      additionalProperties: false
      type: object
      required:
      - name
      - bounds
      title: EnvironmentSpec
    EnvironmentSummary:
      properties:
        name:
          type: string
          title: Name
        builtin:
          type: boolean
          title: Builtin
        description:
          type: string
          title: Description
        robot:
          type: string
          title: Robot
        dof:
          type: integer
          title: Dof
        trained:
          type: boolean
          title: Trained
        active_version:
          anyOf:
          - type: string
          - type: 'null'
          title: Active Version
      additionalProperties: false
      type: object
      required:
      - name
      - builtin
      - description
      - robot
      - dof
      - trained
      title: EnvironmentSummary
    ErrorCode:
      type: string
      enum:
      - START_STATE_INVALID
      - GOAL_STATE_INVALID
      - START_STATE_IN_COLLISION
      - GOAL_STATE_IN_COLLISION
      - PLANNING_FAILED
      - TIMED_OUT
      - MODEL_NOT_TRAINED
      - GRID_NOT_BUILT
      - PLANNER_UNAVAILABLE
      - UNKNOWN_ENVIRONMENT
      - UNKNOWN_JOB
      - ENVIRONMENT_EXISTS
      - BUILTIN_ENVIRONMENT
      - INVALID_SPEC
      - VALIDATION_ERROR
      - LIMIT_EXCEEDED
      - JOB_NOT_CANCELLABLE
      - JOB_CONFLICT
      - QUOTA_EXCEEDED
      - UNAUTHORIZED
      - PAYLOAD_TOO_LARGE
      - QUEUE_UNAVAILABLE
      - ARTIFACT_INVALID
      - NOT_FOUND
      - METHOD_NOT_ALLOWED
      - NOT_ACCEPTABLE
      - INTERNAL_ERROR
      - HTTP_ERROR
      title: ErrorCode
      description: 'Every `error.code` the API answers with (the OpenAPI document lists them as an enum, and each

        operation the ones it can return under each status).'
    ErrorDetail:
      properties:
        code:
          $ref: '#/components/schemas/ErrorCode'
          description: 'machine-readable and stable: what went wrong'
        message:
          type: string
          title: Message
          description: 'for people: what was wrong and, where it helps, what to do'
        field:
          anyOf:
          - type: string
          - type: 'null'
          title: Field
          description: the request field at fault, dotted
      additionalProperties: false
      type: object
      required:
      - code
      - message
      title: ErrorDetail
    ErrorResponse:
      properties:
        error:
          $ref: '#/components/schemas/ErrorDetail'
      additionalProperties: false
      type: object
      required:
      - error
      title: ErrorResponse
      description: 'Every error: one body shape, whatever the status.'
      examples:
      - error:
          code: UNKNOWN_ENVIRONMENT
          message: no environment named 'corridor'
    HealthOut:
      properties:
        status:
          type: string
          const: ok
          title: Status
        version:
          type: string
          title: Version
        uptime_s:
          type: number
          title: Uptime S
      additionalProperties: false
      type: object
      required:
      - status
      - version
      - uptime_s
      title: HealthOut
    JobList:
      properties:
        jobs:
          items:
            $ref: '#/components/schemas/JobOut'
          type: array
          title: Jobs
        next_before:
          anyOf:
          - type: number
          - type: 'null'
          title: Next Before
          description: 'pass as `before` for the next page; null: last page'
      additionalProperties: false
      type: object
      required:
      - jobs
      title: JobList
    JobOut:
      properties:
        id:
          type: string
          title: Id
        kind:
          anyOf:
          - type: string
          - type: 'null'
          title: Kind
        env:
          anyOf:
          - type: string
          - type: 'null'
          title: Env
        status:
          type: string
          title: Status
        stage:
          anyOf:
          - type: string
          - type: 'null'
          title: Stage
        progress:
          type: number
          title: Progress
          default: 0.0
        loss:
          anyOf:
          - type: number
          - type: 'null'
          title: Loss
        val_loss:
          anyOf:
          - type: number
          - type: 'null'
          title: Val Loss
        epoch:
          anyOf:
          - type: integer
          - type: 'null'
          title: Epoch
        epochs:
          anyOf:
          - type: integer
          - type: 'null'
          title: Epochs
        eta_s:
          anyOf:
          - type: number
          - type: 'null'
          title: Eta S
        message:
          anyOf:
          - type: string
          - type: 'null'
          title: Message
        result:
          anyOf:
          - additionalProperties: true
            type: object
          - type: 'null'
          title: Result
        error:
          anyOf:
          - type: string
          - type: 'null'
          title: Error
        enqueued_at:
          anyOf:
          - type: string
          - type: 'null'
          title: Enqueued At
        started_at:
          anyOf:
          - type: string
          - type: 'null'
          title: Started At
        ended_at:
          anyOf:
          - type: string
          - type: 'null'
          title: Ended At
        depends_on:
          items:
            type: string
          type: array
          title: Depends On
          default: []
      additionalProperties: false
      type: object
      required:
      - id
      - kind
      - env
      - status
      title: JobOut
    JobRequest:
      properties:
        kind:
          type: string
          enum:
          - dataset
          - train
          - benchmark
          - pipeline
          title: Kind
        paths:
          anyOf:
          - type: integer
            minimum: 10.0
          - type: 'null'
          title: Paths
          description: 'dataset size (default: the spec''s)'
        queries:
          type: integer
          minimum: 1.0
          title: Queries
          description: benchmark queries
          default: 100
      additionalProperties: false
      type: object
      required:
      - kind
      title: JobRequest
    MeshObstacle:
      properties:
        type:
          type: string
          const: mesh
          title: Type
          default: mesh
        vertices:
          anyOf:
          - items:
              prefixItems:
              - type: number
              - type: number
              - type: number
              type: array
              maxItems: 3
              minItems: 3
            type: array
          - type: 'null'
          title: Vertices
        faces:
          anyOf:
          - items:
              prefixItems:
              - type: integer
              - type: integer
              - type: integer
              type: array
              maxItems: 3
              minItems: 3
            type: array
          - type: 'null'
          title: Faces
        data:
          anyOf:
          - type: string
          - type: 'null'
          title: Data
        file_type:
          anyOf:
          - type: string
            pattern: ^[a-z0-9]{1,8}$
          - type: 'null'
          title: File Type
        file:
          anyOf:
          - type: string
          - type: 'null'
          title: File
        scale:
          type: number
          maximum: 1000000.0
          exclusiveMinimum: 0.0
          title: Scale
          default: 1.0
        pose:
          $ref: '#/components/schemas/Pose'
          default:
            xyz:
            - 0.0
            - 0.0
            - 0.0
            rpy:
            - 0.0
            - 0.0
            - 0.0
      additionalProperties: false
      type: object
      title: MeshObstacle
      description: 'A triangle mesh carried inline: `vertices` and `faces`, or `data` (base64 of a file trimesh loads).


        `file` is accepted only when a spec is loaded from disk; the loader inlines it, so a stored spec

        never refers to a path.'
    ModelVersion:
      properties:
        version:
          type: string
          title: Version
        active:
          type: boolean
          title: Active
        spec_hash:
          type: string
          title: Spec Hash
        network:
          anyOf:
          - additionalProperties: true
            type: object
          - type: 'null'
          title: Network
        best_val_loss:
          anyOf:
          - type: number
          - type: 'null'
          title: Best Val Loss
        train_time_s:
          anyOf:
          - type: number
          - type: 'null'
          title: Train Time S
        epochs_run:
          anyOf:
          - type: integer
          - type: 'null'
          title: Epochs Run
        command:
          anyOf:
          - type: string
          - type: 'null'
          title: Command
      additionalProperties: false
      type: object
      required:
      - version
      - active
      - spec_hash
      title: ModelVersion
    NetworkSettings:
      properties:
        kind:
          type: string
          enum:
          - lstm
          - mlp
          title: Kind
          default: mlp
        layers:
          type: integer
          maximum: 8.0
          minimum: 1.0
          title: Layers
          default: 3
        units:
          type: integer
          maximum: 1024.0
          minimum: 4.0
          title: Units
          default: 256
        goal_offset:
          type: boolean
          title: Goal Offset
          default: true
      additionalProperties: false
      type: object
      title: NetworkSettings
      description: 'The paper''s network is a stacked LSTM (4 × 256 in 2D), and `kind: lstm` trains it with the hidden

        state carried along each path. The default is the memoryless MLP head: on this project''s 2D

        benchmark it learned faster on 2 CPU cores and needed far fewer repairs

        (benchmarks/network_comparison.md).'
    OccupancySource:
      properties:
        format:
          type: string
          enum:
          - ros
          - movingai
          title: Format
        data:
          type: string
          maxLength: 1500000
          title: Data
          description: 'the file''s bytes in base64: the image, or the .map text'
        resolution:
          type: number
          maximum: 1000.0
          exclusiveMinimum: 0.0
          title: Resolution
          description: 'ros: metres a cell'
          default: 1.0
        origin:
          items:
            type: number
          type: array
          maxItems: 3
          minItems: 2
          title: Origin
          description: 'ros: the lower-left corner [x, y, yaw]; yaw must be 0'
          default:
          - 0.0
          - 0.0
          - 0.0
        occupied_thresh:
          type: number
          maximum: 1.0
          minimum: 0.0
          title: Occupied Thresh
          description: 'ros: occupied above this'
          default: 0.65
        free_thresh:
          type: number
          maximum: 1.0
          minimum: 0.0
          title: Free Thresh
          description: 'ros: free below this (between: unknown, counted as occupied)'
          default: 0.196
        negate:
          type: boolean
          title: Negate
          description: 'ros: white is occupied'
          default: false
      additionalProperties: false
      type: object
      required:
      - format
      - data
      title: OccupancySource
      description: 'An occupancy map file: a ROS `map_server` image (PGM or PNG) with its YAML''s values, or a

        MovingAI `.map` grid.'
    OracleSettings:
      properties:
        kind:
          type: string
          enum:
          - grid
          - ompl
          title: Kind
          default: grid
        nodes_per_axis:
          type: integer
          maximum: 2000.0
          minimum: 2.0
          title: Nodes Per Axis
          default: 100
        connectivity:
          type: string
          enum:
          - orthogonal
          - full
          title: Connectivity
          default: full
        edge_resolution:
          anyOf:
          - type: number
            exclusiveMinimum: 0.0
          - type: 'null'
          title: Edge Resolution
        paths:
          type: integer
          maximum: 2000000.0
          minimum: 10.0
          title: Paths
          default: 20000
        targets_per_source:
          anyOf:
          - type: integer
            maximum: 100000.0
            minimum: 1.0
          - type: 'null'
          title: Targets Per Source
        shards:
          type: integer
          maximum: 64.0
          minimum: 1.0
          title: Shards
          default: 1
        ompl_planner:
          type: string
          enum:
          - rrtconnect
          - rrtstar
          title: Ompl Planner
          default: rrtconnect
        ompl_time_s:
          type: number
          maximum: 60.0
          exclusiveMinimum: 0.0
          title: Ompl Time S
          default: 1.0
        ompl_tries:
          type: integer
          maximum: 64.0
          minimum: 1.0
          title: Ompl Tries
          default: 1
        validation_fraction:
          type: number
          exclusiveMaximum: 0.9
          exclusiveMinimum: 0.0
          title: Validation Fraction
          default: 0.2
        shorten:
          type: boolean
          title: Shorten
          default: true
        resample_step:
          anyOf:
          - type: number
            exclusiveMinimum: 0.0
          - type: 'null'
          title: Resample Step
          default: 2.0
        seed:
          type: integer
          title: Seed
          default: 0
        clearance:
          anyOf:
          - type: number
            maximum: 1000000.0
            exclusiveMinimum: 0.0
          - type: 'null'
          title: Clearance
        sphere_clearance:
          anyOf:
          - type: number
            maximum: 1.0
            exclusiveMinimum: 0.0
          - type: 'null'
          title: Sphere Clearance
        sphere_clearance_floor:
          anyOf:
          - type: number
            maximum: 1.0
            exclusiveMinimum: 0.0
          - type: 'null'
          title: Sphere Clearance Floor
      additionalProperties: false
      type: object
      title: OracleSettings
      description: 'How the oracle''s dataset is made.


        `grid`: A* optimal paths (many-goal Dijkstra) on a grid of `nodes_per_axis` per axis. Each

        Dijkstra search answers every target at once, so `targets_per_source` > 1 draws that many targets

        per source node (and reverses half the paths, so starts are as varied as goals): the cost falls by

        that factor with the paths still optimal. None: every pair drawn independently.


        `ompl`: for c-spaces too large for a grid, `ompl_planner` between random valid configurations,

        simplified (shortcut) within `ompl_time_s` per path; the shortest of `ompl_tries` independent runs

        (one run''s paths of a query differ in length from run to run: benchmarks/oracle_consistency.md).


        `edge_resolution` trades the grid''s build time for how finely its edges are checked.


        `shards`: the dataset is made in that many independent parts (separate queue jobs, so more

        workers make it faster); the result is the same however many run at once.


        `clearance` (grid oracle): paths that keep that c-space distance from obstacles where there is room,

        instead of grazing them; the network then lands fewer steps inside obstacles, and its paths are a

        little longer (benchmarks/capacity.md measures both). None: optimal paths. `sphere_clearance` (OMPL

        oracle, URDF arm): the same in metres, between the arm''s covering spheres and the scene

        (`oraclenet.oracle.sphere_clearance`). `sphere_clearance_floor`: where a query''s ends are not that

        clear, the distance halves, down to this floor, until they are (None: the plain checks at once).'
    PlanBatchOut:
      properties:
        results:
          items:
            $ref: '#/components/schemas/BatchItemOut'
          type: array
          title: Results
        succeeded:
          type: integer
          title: Succeeded
        time_s:
          type: number
          title: Time S
          description: the whole batch's planning time
      additionalProperties: false
      type: object
      required:
      - results
      - succeeded
      - time_s
      title: PlanBatchOut
    PlanBatchRequest:
      properties:
        environment:
          type: string
          maxLength: 64
          title: Environment
        queries:
          items:
            $ref: '#/components/schemas/BatchQuery'
          type: array
          maxItems: 256
          minItems: 1
          title: Queries
          description: at most 256, or the service's lower `max_batch_queries`
        planner:
          type: string
          enum:
          - oraclenet
          - astar
          - rrtstar
          - rrtconnect
          title: Planner
          default: oraclenet
        options:
          $ref: '#/components/schemas/PlanOptionsIn'
          default:
            bidirectional: true
            repair: true
            rewire: true
            fallback: true
      additionalProperties: false
      type: object
      required:
      - environment
      - queries
      title: PlanBatchRequest
    PlanOptionsIn:
      properties:
        bidirectional:
          type: boolean
          title: Bidirectional
          default: true
        repair:
          type: boolean
          title: Repair
          default: true
        rewire:
          type: boolean
          title: Rewire
          default: true
        fallback:
          type: boolean
          title: Fallback
          default: true
        max_steps:
          anyOf:
          - type: integer
            maximum: 10000.0
            minimum: 1.0
          - type: 'null'
          title: Max Steps
        seed:
          anyOf:
          - type: integer
            maximum: 4294967295.0
            minimum: 0.0
          - type: 'null'
          title: Seed
        timeout_ms:
          anyOf:
          - type: integer
            maximum: 60000.0
            minimum: 1.0
          - type: 'null'
          title: Timeout Ms
        other_routes:
          anyOf:
          - type: boolean
          - type: 'null'
          title: Other Routes
          description: 'OracleNet: where the path is long for its ends, also roll the network out one way from start and from goal, and return the shortest path: shorter paths, at more time. Omitted or null: the environment''s setting (planner.other_routes)'
      additionalProperties: false
      type: object
      title: PlanOptionsIn
    PlanOut:
      properties:
        path:
          items:
            items:
              type: number
            type: array
          type: array
          title: Path
        success:
          type: boolean
          title: Success
        length:
          type: number
          title: Length
        planner:
          type: string
          title: Planner
        stats:
          $ref: '#/components/schemas/PlanStatsOut'
        timings:
          additionalProperties:
            type: number
          type: object
          title: Timings
        message:
          type: string
          title: Message
          default: ''
      additionalProperties: false
      type: object
      required:
      - path
      - success
      - length
      - planner
      - stats
      - timings
      title: PlanOut
    PlanRequest:
      properties:
        environment:
          type: string
          maxLength: 64
          title: Environment
        start:
          items:
            type: number
          type: array
          maxItems: 64
          title: Start
        goal:
          items:
            type: number
          type: array
          maxItems: 64
          title: Goal
        planner:
          type: string
          enum:
          - oraclenet
          - astar
          - rrtstar
          - rrtconnect
          title: Planner
          default: oraclenet
        options:
          $ref: '#/components/schemas/PlanOptionsIn'
          default:
            bidirectional: true
            repair: true
            rewire: true
            fallback: true
      additionalProperties: false
      type: object
      required:
      - environment
      - start
      - goal
      title: PlanRequest
    PlanStatsOut:
      properties:
        steps:
          type: integer
          title: Steps
          description: network steps; each advances every branch once
        proposals:
          type: integer
          title: Proposals
          description: waypoints the network proposed, over all branches and steps
        repairs:
          type: integer
          title: Repairs
          description: proposals that landed in collision and were replaced by a repair step
        collision_checks:
          type: integer
          title: Collision Checks
        waypoints_before_rewire:
          type: integer
          title: Waypoints Before Rewire
        neural_success:
          type: boolean
          title: Neural Success
          description: the network's rollout (with repair) joined start and goal
        fallback:
          type: boolean
          title: Fallback
          description: the path came from the fallback planner (RRT-Connect)
        timed_out:
          type: boolean
          title: Timed Out
        direct:
          type: boolean
          title: Direct
          description: one free straight motion joined start and goal; the network never stepped
        rollouts:
          type: integer
          title: Rollouts
          description: 'the network''s rollouts this plan ran: 1, or 3 where it also tried the one-way routes (options.other_routes); steps, proposals and repairs add up all of theirs'
        route:
          anyOf:
          - type: string
            enum:
            - bidirectional
            - from_start
            - from_goal
          - type: 'null'
          title: Route
          description: 'which rollout''s path the plan returns: both ways, or one way from start or from goal; null: none of the network''s'
      additionalProperties: false
      type: object
      required:
      - steps
      - proposals
      - repairs
      - collision_checks
      - waypoints_before_rewire
      - neural_success
      - fallback
      - timed_out
      - direct
      - rollouts
      - route
      title: PlanStatsOut
    PlanarArmRobot:
      properties:
        kind:
          type: string
          const: planar_arm
          title: Kind
          default: planar_arm
        base:
          prefixItems:
          - type: number
          - type: number
          type: array
          maxItems: 2
          minItems: 2
          title: Base
          default:
          - 0.0
          - 0.0
        links:
          items:
            $ref: '#/components/schemas/PlanarLink'
          type: array
          maxItems: 12
          minItems: 1
          title: Links
        link_shape:
          type: string
          enum:
          - box
          - capsule
          title: Link Shape
          default: box
      additionalProperties: false
      type: object
      required:
      - links
      title: PlanarArmRobot
      description: 'A serial chain of revolute joints in the plane z = 0, the first at `base`; its c-space is the

        joint angles (radians), one per link. Joint angles accumulate: link i''s absolute angle is the sum

        of joints 0..i.'
    PlanarLink:
      properties:
        length:
          type: number
          maximum: 1000000.0
          exclusiveMinimum: 0.0
          title: Length
        width:
          type: number
          maximum: 1000000.0
          exclusiveMinimum: 0.0
          title: Width
      additionalProperties: false
      type: object
      required:
      - length
      - width
      title: PlanarLink
      description: 'One rigid link of a planar arm: it spans `length` from its joint to the next, `width` across.'
    PlannerSettings:
      properties:
        max_steps:
          type: integer
          maximum: 100000.0
          minimum: 1.0
          title: Max Steps
          default: 150
        repair_epsilon:
          anyOf:
          - type: number
            exclusiveMinimum: 0.0
          - type: 'null'
          title: Repair Epsilon
        repair_tries:
          type: integer
          maximum: 10000.0
          minimum: 1.0
          title: Repair Tries
          default: 40
        fallback:
          type: string
          enum:
          - rrtconnect
          - none
          title: Fallback
          default: rrtconnect
        fallback_time_s:
          type: number
          maximum: 60.0
          exclusiveMinimum: 0.0
          title: Fallback Time S
          default: 1.0
        rrtstar_time_s:
          type: number
          maximum: 600.0
          exclusiveMinimum: 0.0
          title: Rrtstar Time S
          default: 1.0
        shortcut_attempts:
          type: integer
          maximum: 10000.0
          minimum: 0.0
          title: Shortcut Attempts
          default: 40
        shortcut_time_s:
          anyOf:
          - type: number
            maximum: 1.0
            exclusiveMinimum: 0.0
          - type: 'null'
          title: Shortcut Time S
        tighten_sweeps:
          type: integer
          maximum: 100.0
          minimum: 0.0
          title: Tighten Sweeps
          default: 8
        deadline_s:
          anyOf:
          - type: number
            maximum: 60.0
            exclusiveMinimum: 0.0
          - type: 'null'
          title: Deadline S
        other_routes_above:
          type: number
          minimum: 1.0
          title: Other Routes Above
          default: 1.1
        other_routes:
          type: boolean
          title: Other Routes
          default: false
        other_routes_repairs:
          anyOf:
          - type: integer
            maximum: 10000.0
            minimum: 0.0
          - type: 'null'
          title: Other Routes Repairs
        min_step_fraction:
          type: number
          maximum: 1.0
          minimum: 0.0
          title: Min Step Fraction
          default: 0.0
      additionalProperties: false
      type: object
      title: PlannerSettings
    PointRobot:
      properties:
        kind:
          type: string
          const: point
          title: Kind
          default: point
        radius:
          type: number
          maximum: 1000000.0
          minimum: 0.0
          title: Radius
          default: 0.0
      additionalProperties: false
      type: object
      title: PointRobot
      description: 'A disc (radius 0: a point) translating in the plane; its c-space is (x, y).'
    PolygonObstacle:
      properties:
        type:
          type: string
          const: polygon
          title: Type
          default: polygon
        vertices:
          items:
            prefixItems:
            - type: number
              maximum: 1000000.0
              minimum: -1000000.0
            - type: number
              maximum: 1000000.0
              minimum: -1000000.0
            type: array
            maxItems: 2
            minItems: 2
          type: array
          maxItems: 1000
          minItems: 3
          title: Vertices
        height:
          type: number
          maximum: 1000000.0
          exclusiveMinimum: 0.0
          title: Height
          default: 2.0
        pose:
          $ref: '#/components/schemas/Pose'
          default:
            xyz:
            - 0.0
            - 0.0
            - 0.0
            rpy:
            - 0.0
            - 0.0
            - 0.0
      additionalProperties: false
      type: object
      required:
      - vertices
      title: PolygonObstacle
      description: A simple polygon in the xy plane extruded along z by `height`, centred on z = 0 before `pose`.
    Pose:
      properties:
        xyz:
          prefixItems:
          - type: number
            maximum: 1000000.0
            minimum: -1000000.0
          - type: number
            maximum: 1000000.0
            minimum: -1000000.0
          - type: number
            maximum: 1000000.0
            minimum: -1000000.0
          type: array
          maxItems: 3
          minItems: 3
          title: Xyz
          default:
          - 0.0
          - 0.0
          - 0.0
        rpy:
          prefixItems:
          - type: number
            maximum: 1000000.0
            minimum: -1000000.0
          - type: number
            maximum: 1000000.0
            minimum: -1000000.0
          - type: number
            maximum: 1000000.0
            minimum: -1000000.0
          type: array
          maxItems: 3
          minItems: 3
          title: Rpy
          default:
          - 0.0
          - 0.0
          - 0.0
      additionalProperties: false
      type: object
      title: Pose
      description: 'A rigid pose: translation `xyz` and roll-pitch-yaw `rpy` in radians (URDF convention).'
    ReadyOut:
      properties:
        ready:
          type: boolean
          title: Ready
        redis:
          $ref: '#/components/schemas/Check'
        model_store:
          $ref: '#/components/schemas/Check'
      additionalProperties: false
      type: object
      required:
      - ready
      - redis
      - model_store
      title: ReadyOut
    SerialArmRobot:
      properties:
        kind:
          type: string
          const: urdf
          title: Kind
          default: urdf
        urdf:
          type: string
          maxLength: 1000000
          minLength: 1
          title: Urdf
        meshes:
          additionalProperties:
            type: string
          type: object
          maxProperties: 64
          title: Meshes
        base:
          $ref: '#/components/schemas/Pose'
          default:
            xyz:
            - 0.0
            - 0.0
            - 0.0
            rpy:
            - 0.0
            - 0.0
            - 0.0
        base_link:
          anyOf:
          - type: string
          - type: 'null'
          title: Base Link
        tip_link:
          anyOf:
          - type: string
          - type: 'null'
          title: Tip Link
        self_collision:
          type: boolean
          title: Self Collision
          default: true
        allowed_contacts:
          items:
            prefixItems:
            - type: string
            - type: string
            type: array
            maxItems: 2
            minItems: 2
          type: array
          maxItems: 1000
          title: Allowed Contacts
        tool_point:
          prefixItems:
          - type: number
          - type: number
          - type: number
          type: array
          maxItems: 3
          minItems: 3
          title: Tool Point
          default:
          - 0.0
          - 0.0
          - 0.0
      additionalProperties: false
      type: object
      required:
      - urdf
      title: SerialArmRobot
      description: 'A serial arm described by a URDF: its c-space is the URDF''s actuated joints, in order along the

        chain from `base_link` to `tip_link`. Collision geometry comes from the URDF''s `<collision>`

        elements: boxes, cylinders, spheres, or meshes.


        `urdf` holds the XML itself and `meshes` the bytes (base64) of every mesh file it names, keyed by

        the filename as written in the URDF. A spec file may give `file` instead: the URDF and the meshes

        it names (relative to it) are then read and inlined when the spec is loaded from disk, so a stored

        spec never points at the filesystem.'
    SphereObstacle:
      properties:
        type:
          type: string
          const: sphere
          title: Type
          default: sphere
        radius:
          type: number
          maximum: 1000000.0
          exclusiveMinimum: 0.0
          title: Radius
        pose:
          $ref: '#/components/schemas/Pose'
          default:
            xyz:
            - 0.0
            - 0.0
            - 0.0
            rpy:
            - 0.0
            - 0.0
            - 0.0
      additionalProperties: false
      type: object
      required:
      - radius
      title: SphereObstacle
    TrainingSettings:
      properties:
        epochs:
          type: integer
          maximum: 10000.0
          minimum: 1.0
          title: Epochs
          default: 60
        batch_size:
          type: integer
          maximum: 8192.0
          minimum: 1.0
          title: Batch Size
          default: 64
        learning_rate:
          type: number
          exclusiveMaximum: 1.0
          exclusiveMinimum: 0.0
          title: Learning Rate
          default: 0.003
        patience:
          type: integer
          minimum: 1.0
          title: Patience
          default: 8
        max_minutes:
          type: number
          exclusiveMinimum: 0.0
          title: Max Minutes
          default: 12.0
        seed:
          type: integer
          title: Seed
          default: 0
        threads:
          type: integer
          maximum: 256.0
          minimum: 0.0
          title: Threads
          default: 0
      additionalProperties: false
      type: object
      title: TrainingSettings
tags:
- name: planning
  description: 'Paths between configurations: one query, or a batch.'
- name: environments
  description: 'Built-in and user environments: specs, models, drawings.'
- name: jobs
  description: Datasets, training, benchmarks and pipelines on the rq workers.
- name: health
  description: Liveness and readiness, for load balancers.
