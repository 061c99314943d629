"""The environments the service knows: the package's built-ins and the users' own, whose specs are
kept as JSON under `data_dir/envs/`. Shared by the API and the workers (they share the data folder)."""

from __future__ import annotations

import json
import re
import shutil
from dataclasses import dataclass
from pathlib import Path

from oraclenet import atomic
from oraclenet.builtins import builtin_names, builtin_spec
from oraclenet.errors import BuiltinEnvironment, EnvironmentExists, SpecError, UnknownEnvironment
from oraclenet.learning.store import ModelStore
from oraclenet.oracle.dataset import dataset_path
from oraclenet.spec import NAME_PATTERN, EnvironmentSpec, parse_spec
from runtime.settings import Settings

_NAME = re.compile(NAME_PATTERN.strip("^$"))


@dataclass(frozen=True)
class Entry:
    name: str
    builtin: bool


class Catalog:
    def __init__(self, settings: Settings) -> None:
        self.settings = settings
        self.store = ModelStore(settings.models_dir)
        self._specs: dict[str, tuple[int, EnvironmentSpec]] = {}

    def _user_path(self, name: str) -> Path:
        if not _NAME.fullmatch(name):  # the only way a name reaches the file system
            raise UnknownEnvironment(f"no environment named {name!r}")
        return self.settings.user_envs_dir / f"{name}.json"

    def entries(self) -> list[Entry]:
        out = [Entry(n, True) for n in builtin_names()]
        folder = self.settings.user_envs_dir
        if folder.is_dir():
            out += [Entry(p.stem, False) for p in sorted(folder.glob("*.json")) if _NAME.fullmatch(p.stem)]
        return out

    def is_builtin(self, name: str) -> bool:
        return name in builtin_names()

    def get(self, name: str) -> EnvironmentSpec:
        """The spec, parsed once per version of its file (every /plan asks for it)."""
        if self.is_builtin(name):
            return builtin_spec(name)
        path = self._user_path(name)
        try:
            stamp = path.stat().st_mtime_ns
        except FileNotFoundError:
            raise UnknownEnvironment(f"no environment named {name!r}") from None
        cached = self._specs.get(name)
        if cached is not None and cached[0] == stamp:
            return cached[1]
        try:
            raw = json.loads(path.read_text())
        except FileNotFoundError:
            raise UnknownEnvironment(f"no environment named {name!r}") from None
        except (OSError, ValueError) as e:
            raise SpecError(f"the stored spec of {name!r} is unreadable: {e}") from e
        spec = parse_spec(raw)
        self._specs[name] = (stamp, spec)
        return spec

    def create(self, spec: EnvironmentSpec) -> None:
        if self.is_builtin(spec.name):
            raise EnvironmentExists(f"{spec.name!r} is a built-in environment")
        path = self._user_path(spec.name)
        if path.exists():
            raise EnvironmentExists(f"an environment named {spec.name!r} exists already")
        atomic.write_text(path, json.dumps(spec.model_dump(mode="json"), indent=1))

    def delete(self, name: str) -> None:
        if self.is_builtin(name):
            raise BuiltinEnvironment(f"{name!r} is a built-in environment and cannot be deleted")
        path = self._user_path(name)
        if not path.exists():
            raise UnknownEnvironment(f"no environment named {name!r}")
        path.unlink()
        self._specs.pop(name, None)
        self.store.delete(name)
        shutil.rmtree(dataset_path(self.settings.data_dir, name).parent, ignore_errors=True)

    def dataset_path(self, name: str) -> Path:
        self._user_path(name)  # validates the name
        return dataset_path(self.settings.data_dir, name)
