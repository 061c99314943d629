"""OracleNet: learn to imitate an optimal planner in one static environment, then plan in near-fixed time.

The package is the pure core: no HTTP, queues or global state. The service and workers adapt it.
"""

__version__ = "0.1.0"
