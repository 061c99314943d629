"""The layering a newcomer relies on: no import cycle anywhere (function-level imports included, so a lazy
import cannot hide one), the core imports no adapter, the two adapters never import each other, and the
runtime layer under them imports neither."""

from __future__ import annotations

import ast
import importlib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PACKAGES = ("oraclenet", "runtime", "service", "workers")
MAX_MODULE_LINES = 400


def _modules() -> dict[str, Path]:
    out = {}
    for package in PACKAGES:
        for path in (ROOT / package).rglob("*.py"):
            name = ".".join(path.relative_to(ROOT).with_suffix("").parts)
            out[name.removesuffix(".__init__")] = path
    return out


MODULES = _modules()


def _is_package(name: str) -> bool:
    return MODULES[name].name == "__init__.py"


def _imported(module: str, node: ast.Import | ast.ImportFrom) -> set[str]:
    """The project modules an import statement executes: the module named, and each package above it
    whose `__init__` Python runs first (those the importer is not inside already)."""
    if isinstance(node, ast.Import):
        names = [a.name for a in node.names]
    else:
        base = node.module or ""
        if node.level:
            here = module.split(".") if _is_package(module) else module.split(".")[:-1]
            parts = here[: len(here) - node.level + 1]
            base = ".".join(parts + ([base] if base else []))
        names = [base] + [f"{base}.{a.name}" for a in node.names]
    out = set()
    for name in names:
        while name and name not in MODULES:
            name = name.rpartition(".")[0]
        while name:
            if name != module and not module.startswith(name + "."):
                out.add(name)
            name = name.rpartition(".")[0]
    return out


def _graph() -> dict[str, set[str]]:
    graph: dict[str, set[str]] = {m: set() for m in MODULES}
    for module, path in MODULES.items():
        tree = ast.parse(path.read_text())
        type_only = {
            id(sub)
            for node in ast.walk(tree)
            if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test)
            for sub in ast.walk(node)
        }
        for node in ast.walk(tree):
            if isinstance(node, ast.Import | ast.ImportFrom) and id(node) not in type_only:
                graph[module] |= _imported(module, node)
    return graph


GRAPH = _graph()


def _cycle(graph: dict[str, set[str]]) -> list[str] | None:
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(node: str) -> list[str] | None:
        state[node] = 1
        stack.append(node)
        for nxt in sorted(graph[node]):
            if state.get(nxt) == 1:
                return stack[stack.index(nxt) :] + [nxt]
            if nxt not in state and (found := visit(nxt)):
                return found
        stack.pop()
        state[node] = 2
        return None

    for node in sorted(graph):
        if node not in state and (found := visit(node)):
            return found
    return None


def test_no_import_cycle() -> None:
    cycle = _cycle(GRAPH)
    assert cycle is None, " -> ".join(cycle or [])


def test_the_cycle_finder_finds_a_cycle() -> None:
    assert _cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert _cycle({"a": {"b"}, "b": set()}) is None


def _edges(source: str, target: str) -> list[str]:
    return sorted(
        f"{m} -> {t}" for m, ts in GRAPH.items() if m.split(".")[0] == source for t in ts if t.split(".")[0] == target
    )


@pytest.mark.parametrize(
    ("source", "target"),
    [
        ("oraclenet", "service"),
        ("oraclenet", "workers"),
        ("runtime", "service"),
        ("runtime", "workers"),
        ("service", "workers"),
        ("workers", "service"),
    ],
)
def test_layers_import_downwards_only(source: str, target: str) -> None:
    assert _edges(source, target) == []


def test_both_adapters_stand_on_the_runtime_layer() -> None:
    assert _edges("service", "runtime") and _edges("workers", "runtime")


def test_core_is_split_into_subpackages_with_a_public_surface() -> None:
    packages = [m for m in MODULES if m.startswith("oraclenet.") and _is_package(m)]
    assert len(packages) >= 6
    for package in packages:
        tree = ast.parse(MODULES[package].read_text())
        assigned = [t for node in tree.body if isinstance(node, ast.Assign) for t in node.targets]
        names = [t.id for t in assigned if isinstance(t, ast.Name)]
        assert "__all__" in names, f"{package} lists no public surface"
        module = importlib.import_module(package)
        missing = [name for name in module.__all__ if not hasattr(module, name)]
        assert missing == [], f"{package}.__all__ names what it does not have"


def test_no_module_is_too_long_to_read() -> None:
    long = {m: n for m, p in MODULES.items() if (n := len(p.read_text().splitlines())) > MAX_MODULE_LINES}
    assert long == {}
