"""The rq adapter: the job functions (`workers.jobs`) and their progress helper (`workers.progress`).
The queue interface and the worker entry point are shared with the API, in `runtime`."""
