"""The BLAS thread pool of a process that plans.

A plan's matrix products are small (a batch's few hundred rows by a few hundred units), and a process
that plans runs beside others that do: the API's processes, the workers, a training. OpenBLAS's
default pool of one thread per core then hands every product out to threads that wait for a core,
and spin while they wait. Measured with a training job busy on the second of the 2 cores, 60 queries
planned as one batch (`benchmarks/blas_threads.md`): simple1 1,403 plans/s with the default 2 threads
against 2,255 with one, difficult3 245 against 731, arm4 265 against 719. A single plan's few rows
take the compiled pass, with no BLAS in it. So planning processes use one BLAS thread; torch's own
pool (training) is set apart, by the worker.
"""

from __future__ import annotations

__all__ = ["BLAS_THREADS", "limit_blas_threads"]

# What a planning process uses unless told otherwise (`Settings.blas_threads`, ORACLENET_BLAS_THREADS).
BLAS_THREADS = 1


def limit_blas_threads(threads: int = BLAS_THREADS) -> None:
    """Cap numpy's BLAS pool (OpenBLAS) in this process at `threads` threads, for the rest of its life;
    0 leaves it as it is."""
    if threads > 0:
        import numpy  # noqa: F401  (loads the BLAS, for the limit to find it)
        from threadpoolctl import threadpool_limits

        threadpool_limits(limits=threads, user_api="blas")  # applies at once (it is a context manager too)
