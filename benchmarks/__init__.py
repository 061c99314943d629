"""Benchmark scripts (each runs as `python benchmarks/NAME.py`); a package so tests can import the fuzzer."""
