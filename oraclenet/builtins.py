"""The environments shipped with the package: the paper's eight 2D maps (and, later, the arms)."""

from __future__ import annotations

import functools
from pathlib import Path

from oraclenet.errors import SpecError
from oraclenet.spec import EnvironmentSpec, load_spec

ENV_DIR = Path(__file__).parent / "envs"


@functools.cache
def _names() -> tuple[str, ...]:
    return tuple(sorted(p.stem for p in ENV_DIR.glob("*.yaml")))


def builtin_names() -> list[str]:
    return list(_names())


def is_builtin(name: str) -> bool:
    return name in _names()


def builtin_spec(name: str) -> EnvironmentSpec:
    if not is_builtin(name):
        raise KeyError(name)
    return _load(name)


@functools.cache
def _load(name: str) -> EnvironmentSpec:
    return load_spec(ENV_DIR / f"{name}.yaml")  # specs are frozen: one shared copy is safe


def resolve_spec(name_or_path: str) -> EnvironmentSpec:
    """A built-in by name, or a spec file by path (what the CLI's ENV argument accepts)."""
    if is_builtin(name_or_path):
        return builtin_spec(name_or_path)
    path = Path(name_or_path)
    if path.suffix in (".yaml", ".yml", ".json") or path.exists():
        return load_spec(path)
    names = ", ".join(builtin_names())
    raise SpecError(f"{name_or_path!r} is neither a built-in environment ({names}) nor a spec file")
