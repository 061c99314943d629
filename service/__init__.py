"""The OracleNet HTTP service: a thin FastAPI adapter over the `oraclenet` core."""
