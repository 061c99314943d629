"""Background jobs of the OracleNet service: rq job functions, the queue interface the API uses, and
the worker entry point (`python -m workers`)."""
