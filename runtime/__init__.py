"""The runtime layer under both adapters (the FastAPI service and the rq workers): one `Settings`, the
catalog of environments (`runtime.catalog.Catalog`), the job queue (`queue`), the `oraclenet up`
launcher and the worker entry point. It imports the core, never an adapter. Only the settings are
imported here: the launcher, restarted after a crash, must start its Redis and workers without first
importing torch and the core (4 s here, more under load)."""

from runtime.settings import Settings, get_settings

__all__ = ["Settings", "get_settings"]
