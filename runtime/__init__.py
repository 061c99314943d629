"""The runtime layer under both adapters (the FastAPI service and the rq workers): one `Settings`, the
catalog of environments (`Catalog`), the job queue (`queue`), the `oraclenet up` launcher and the worker
entry point. It imports the core, never an adapter."""

from runtime.catalog import Catalog
from runtime.settings import Settings, get_settings

__all__ = ["Catalog", "Settings", "get_settings"]
