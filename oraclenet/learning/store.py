"""The model store: per environment, versioned checkpoints and a pointer to the active one.

Layout: `ROOT/<env>/<version>.pt` (the checkpoint), `ROOT/<env>/<version>.json` (its metrics and the
command that made it, for people), `ROOT/<env>/ACTIVE` (the active version's name). Every file is
written atomically and ACTIVE moves only after the checkpoint is complete, so a crash mid-write
leaves the previous model active.
"""

from __future__ import annotations

import contextlib
import fcntl
import json
import re
import secrets
import shutil
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from oraclenet import atomic
from oraclenet.errors import ArtifactError, ModelNotTrained
from oraclenet.learning import checkpoint
from oraclenet.spec import NAME_PATTERN

_VERSION = re.compile(r"[0-9]{8}T[0-9]{6}-[0-9a-f]{6}-[0-9a-f]{8}")


class ModelStore:
    def __init__(self, root: str | Path) -> None:
        self.root = Path(root)

    def _dir(self, env: str) -> Path:
        if not re.fullmatch(NAME_PATTERN.strip("^$"), env):  # names reach the file system only after this check
            raise ValueError(f"invalid environment name {env!r}")
        return self.root / env

    def save(self, env: str, data: dict[str, Any], info: dict[str, Any] | None = None, activate: bool = True) -> str:
        """Store a checkpoint dict as a new version and make it active (unless not `activate`: then it is
        kept beside the active one, e.g. a fine-tuning round that did worse); return the version."""
        # The random part keeps two saves within one second apart.
        stamp = time.strftime("%Y%m%dT%H%M%S", time.gmtime())
        version = f"{stamp}-{secrets.token_hex(3)}-{str(data['spec_hash'])[:8]}"
        folder = self._dir(env)
        checkpoint.save(data, folder / f"{version}.pt")
        summary = {"version": version, "spec_hash": data["spec_hash"], "metrics": data["metrics"], **(info or {})}
        atomic.write_text(folder / f"{version}.json", json.dumps(summary, indent=2, default=str) + "\n")
        if activate:
            atomic.write_text(folder / "ACTIVE", version + "\n")
        return version

    def save_once(
        self, env: str, data: dict[str, Any], info: dict[str, Any], field: str, activate: bool = True
    ) -> tuple[str, bool]:
        """Save as `save` does unless a stored version's record already holds `info[field]` (a training
        key: made from the same inputs). Returns the version and whether it is new. The check and the
        save hold the environment's lock, so two runs of one job that finish together make one model."""
        with self._locked(env):
            earlier = self.made_from(env, field, str(info[field]))
            if earlier is not None:
                return earlier, False
            return self.save(env, data, info, activate), True

    def made_from(self, env: str, field: str, key: str) -> str | None:
        """The stored version whose record holds `field` = `key`, if one does."""
        for record in self.versions(env):
            if record.get(field) == key and record.get("version"):
                return str(record["version"])
        return None

    @contextlib.contextmanager
    def _locked(self, env: str) -> Iterator[None]:
        """An exclusive lock on `env`'s folder, across processes (flock: released if the holder dies)."""
        folder = self._dir(env)
        folder.mkdir(parents=True, exist_ok=True)
        with open(folder / ".lock", "a") as handle:
            fcntl.flock(handle, fcntl.LOCK_EX)
            try:
                yield
            finally:
                fcntl.flock(handle, fcntl.LOCK_UN)

    def active_version(self, env: str) -> str | None:
        try:
            version = (self._dir(env) / "ACTIVE").read_text().strip()
        except FileNotFoundError:
            return None
        return version if _VERSION.fullmatch(version) else None

    def path(self, env: str, version: str) -> Path:
        if not _VERSION.fullmatch(version):
            raise ValueError(f"invalid model version {version!r}")
        return self._dir(env) / f"{version}.pt"

    def active_path(self, env: str) -> Path:
        version = self.active_version(env)
        if version is None:
            raise ModelNotTrained(f"environment {env!r} has no trained model")
        path = self._dir(env) / f"{version}.pt"
        if not path.exists():
            raise ArtifactError(f"the active model {version} of {env!r} is missing")
        return path

    def versions(self, env: str) -> list[dict[str, Any]]:
        folder = self._dir(env)
        out = []
        active = self.active_version(env)
        for p in sorted(folder.glob("*.json")):
            if not _VERSION.fullmatch(p.stem):
                continue
            try:
                info = json.loads(p.read_text())
            except (OSError, ValueError):
                continue
            info["active"] = p.stem == active
            out.append(info)
        return out

    def delete(self, env: str) -> None:
        shutil.rmtree(self._dir(env), ignore_errors=True)
