openapi: 3.1.0
info:
  title: OracleNet Service
  description: Motion planning that learns, per static environment, to imitate an optimal oracle planner (OracleNet, Bency, Qureshi, Yip), then answers path requests in near-fixed time.
  version: 0.1.0
paths:
  /health:
    get:
      tags:
      - health
      summary: The process is up (HEAD too)
      operationId: health_health_get
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/HealthOut'
  /ready:
    get:
      tags:
      - health
      summary: Redis answers and the model store is readable (503 otherwise, for load balancers)
      operationId: ready_ready_get
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ReadyOut'
        '503':
          description: 'not ready: the body says which check failed'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ReadyOut'
  /environments:
    get:
      tags:
      - environments
      summary: Built-in and user environments
      operationId: list_environments_environments_get
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/EnvironmentList'
    post:
      tags:
      - environments
      summary: Create an environment from a spec (geometry inline)
      operationId: create_environment_environments_post
      requestBody:
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/EnvironmentSpec'
        required: true
      responses:
        '201':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/EnvironmentDetail'
        '409':
          description: conflict with the current state
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '413':
          description: request body too large
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '422':
          description: invalid request, start or goal, or no path found
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '429':
          description: 'a quota is full (user environments, or jobs not ended yet): try again after Retry-After'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
  /environments/{name}:
    get:
      tags:
      - environments
      summary: An environment's spec and models
      operationId: get_environment_environments__name__get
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
        '404':
          description: no such environment or job
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '422':
          description: invalid request, start or goal, or no path found
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
    delete:
      tags:
      - environments
      summary: Delete a user environment with its datasets and models
      operationId: delete_environment_environments__name__delete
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
          description: forbidden for built-in environments
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '404':
          description: no such environment or job
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '422':
          description: invalid request, start or goal, or no path found
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
  /environments/{name}/render.png:
    get:
      tags:
      - environments
      summary: Draw a 2D environment, and the planned path when start and goal are given
      operationId: render_environment_environments__name__render_png_get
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
          description: no such environment or job
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '409':
          description: conflict with the current state
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '422':
          description: invalid request, start or goal, or no path found
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '504':
          description: the plan ran out of time
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
  /environments/{name}/jobs:
    post:
      tags:
      - jobs
      summary: Queue dataset generation, training, a benchmark, or a pipeline (dataset then train)
      operationId: submit_job_environments__name__jobs_post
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
      responses:
        '202':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/JobOut'
        '404':
          description: no such environment or job
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '409':
          description: conflict with the current state
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '413':
          description: request body too large
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '422':
          description: invalid request, start or goal, or no path found
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '429':
          description: 'a quota is full (user environments, or jobs not ended yet): try again after Retry-After'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '503':
          description: the job queue or model store is unavailable
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
  /jobs:
    get:
      tags:
      - jobs
      summary: Recent jobs, newest first
      operationId: list_recent_jobs_jobs_get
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
        '422':
          description: invalid request, start or goal, or no path found
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '503':
          description: the job queue or model store is unavailable
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
  /jobs/{job_id}:
    get:
      tags:
      - jobs
      summary: Status, stage, progress, loss, ETA, result or error of a job
      operationId: get_job_jobs__job_id__get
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
        '404':
          description: no such environment or job
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '422':
          description: invalid request, start or goal, or no path found
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '503':
          description: the job queue or model store is unavailable
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
    delete:
      tags:
      - jobs
      summary: 'Forget a job: cancel or stop it if it has not ended, then delete its record (then 404)'
      operationId: delete_job_jobs__job_id__delete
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
          description: no such environment or job
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '422':
          description: invalid request, start or goal, or no path found
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '503':
          description: the job queue or model store is unavailable
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
  /jobs/{job_id}/cancel:
    post:
      tags:
      - jobs
      summary: Cancel a queued job or stop a running one (it stays readable, as canceled or stopped)
      operationId: cancel_job_jobs__job_id__cancel_post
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
        '404':
          description: no such environment or job
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '409':
          description: conflict with the current state
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '422':
          description: invalid request, start or goal, or no path found
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '503':
          description: the job queue or model store is unavailable
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
  /plan:
    post:
      tags:
      - planning
      summary: Plan a path between two configurations
      operationId: plan_plan_post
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
      responses:
        '200':
          description: 'the plan as JSON, or drawn as PNG with `Accept: image/png`'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/PlanOut'
            image/png: {}
        '404':
          description: no such environment or job
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '409':
          description: conflict with the current state
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '413':
          description: request body too large
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '422':
          description: invalid request, start or goal, or no path found
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '504':
          description: the plan ran out of time
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
  /plan/batch:
    post:
      tags:
      - planning
      summary: Plan many queries in one environment at once
      description: Each query is answered in `results`, in order, with its plan or the error code it would have got alone; the batch itself fails only for what concerns all of it (an unknown environment, no trained model, too many queries). OracleNet steps every query's branches through one network call per step.
      operationId: plan_batch_plan_batch_post
      requestBody:
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/PlanBatchRequest'
        required: true
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/PlanBatchOut'
        '404':
          description: no such environment or job
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '409':
          description: conflict with the current state
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '413':
          description: request body too large
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '422':
          description: invalid request, start or goal, or no path found
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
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
          default:
            kind: point
            radius: 0.0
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
            shortcut_time_s: 0.02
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
      - active_version
      title: EnvironmentSummary
    ErrorDetail:
      properties:
        code:
          type: string
          title: Code
          description: machine-readable, e.g. START_STATE_IN_COLLISION
        message:
          type: string
          title: Message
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
      additionalProperties: false
      type: object
      title: OracleSettings
      description: 'How the oracle''s dataset is made.


        `grid`: A* optimal paths (many-goal Dijkstra) on a grid of `nodes_per_axis` per axis. Each

        Dijkstra search answers every target at once, so `targets_per_source` > 1 draws that many targets

        per source node (and reverses half the paths, so starts are as varied as goals): the cost falls by

        that factor with the paths still optimal. None: every pair drawn independently.


        `ompl`: for c-spaces too large for a grid, `ompl_planner` between random valid configurations,

        simplified (shortcut) within `ompl_time_s` per path.


        `edge_resolution` trades the grid''s build time for how finely its edges are checked.


        `shards`: the dataset is made in that many independent parts (separate queue jobs, so more

        workers make it faster); the result is the same however many run at once.'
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
          type: number
          maximum: 1.0
          exclusiveMinimum: 0.0
          title: Shortcut Time S
          default: 0.02
        deadline_s:
          anyOf:
          - type: number
            maximum: 60.0
            exclusiveMinimum: 0.0
          - type: 'null'
          title: Deadline S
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
