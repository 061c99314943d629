"""Fingerprints of the plans a few built-in environments give on fixed queries and seeds, one hash per
environment and planner: run it before and after a change that must not change behaviour, and compare.

    python scripts/plan_fingerprints.py > before.json   # ... change ...
    python scripts/plan_fingerprints.py | diff before.json -
"""

from __future__ import annotations

import hashlib
import json
import sys
from pathlib import Path

import numpy as np

from oraclenet.builtins import builtin_spec
from oraclenet.environment import Environment
from oraclenet.learning import ModelStore, checkpoint
from oraclenet.planners import PlanOptions

ENVIRONMENTS = ("simple1", "difficult3", "arm3", "arm4", "panda_shelf")
QUERIES = 30


def fingerprints(models: Path) -> dict[str, str]:
    out: dict[str, str] = {}
    for name in ENVIRONMENTS:
        spec = builtin_spec(name)
        env = Environment(spec, checkpoint.load(ModelStore(models).active_path(name), spec))
        rng = np.random.default_rng(7)
        lo, hi = env.checker.space.lo, env.checker.space.hi
        queries: list[tuple[np.ndarray, np.ndarray]] = []
        while len(queries) < QUERIES:
            s, g = rng.uniform(lo, hi), rng.uniform(lo, hi)
            if env.checker.is_valid(s) and env.checker.is_valid(g):
                queries.append((s, g))
        for planner in ("oraclenet", "rrtconnect") + (("astar",) if spec.dof <= 3 else ()):
            digest = hashlib.sha256()
            for i, (s, g) in enumerate(queries):
                result = env.planner(planner).plan(s, g, PlanOptions(seed=i))
                digest.update(np.round(result.path, 9).tobytes())
                stats = result.stats
                digest.update(f"{stats.steps},{stats.repairs},{stats.fallback},{result.length:.6f}".encode())
            out[f"{name}/{planner}"] = digest.hexdigest()[:16]
    return out


if __name__ == "__main__":
    json.dump(fingerprints(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("models")), sys.stdout, indent=2)
    print()
