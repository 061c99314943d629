"""Reading a spec: from parsed data (the API) or from a file (files it names are inlined)."""

from __future__ import annotations

import base64
import json
import re
from pathlib import Path
from typing import Any

import yaml
from pydantic import ValidationError

from oraclenet.errors import SpecError
from oraclenet.spec.environment import EnvironmentSpec

__all__ = ["format_validation_error", "load_spec", "parse_spec"]


def _inline_mesh_files(raw: dict[str, Any], base: Path) -> None:
    for obstacle in raw.get("obstacles") or []:
        if isinstance(obstacle, dict) and obstacle.get("type") == "mesh" and obstacle.get("file") is not None:
            path = (base / str(obstacle.pop("file"))).resolve()
            try:
                blob = path.read_bytes()
            except OSError as e:
                raise SpecError(f"obstacles: mesh file {path.name!r} cannot be read: {e.strerror}") from e
            obstacle["data"] = base64.b64encode(blob).decode()
            obstacle.setdefault("file_type", path.suffix.lstrip(".").lower())


def _inline_urdf_file(raw: dict[str, Any], base: Path) -> None:
    robot = raw.get("robot")
    if isinstance(robot, dict) and robot.get("kind") == "urdf" and robot.get("file") is not None:
        path = (base / str(robot.pop("file"))).resolve()
        try:
            robot["urdf"] = text = path.read_text()
        except (OSError, UnicodeDecodeError) as e:
            raise SpecError(f"robot.file: URDF {path.name!r} cannot be read: {e}") from e
        meshes = robot.setdefault("meshes", {})
        for name in re.findall(r"<mesh[^>]*\sfilename\s*=\s*[\"']([^\"']+)[\"']", text):
            if name in meshes:
                continue
            local = name.removeprefix("file://")
            try:
                meshes[name] = base64.b64encode((path.parent / local).read_bytes()).decode()
            except OSError as e:
                raise SpecError(f"robot.file: mesh {name!r} named by the URDF cannot be read: {e.strerror}") from e


def format_validation_error(error: ValidationError) -> str:
    parts = []
    for item in error.errors():
        where = ".".join(str(p) for p in item["loc"]) or "spec"
        parts.append(f"{where}: {item['msg']}")
    return "; ".join(parts)


def parse_spec(raw: Any, *, allow_files: bool = False, base: Path | None = None) -> EnvironmentSpec:
    """Validate a spec from already-parsed data. Mesh `file`s are refused unless `allow_files`."""
    if not isinstance(raw, dict):
        raise SpecError("spec: must be a mapping")
    raw = json.loads(json.dumps(raw))  # a private copy, so inlining never mutates the caller's data
    if allow_files:
        _inline_mesh_files(raw, base or Path.cwd())
        _inline_urdf_file(raw, base or Path.cwd())
    else:
        robot = raw.get("robot")
        if isinstance(robot, dict) and robot.get("file") is not None:
            raise SpecError("robot.file: file paths are not accepted here; send the URDF inline as robot.urdf")
        for i, obstacle in enumerate(raw.get("obstacles") or []):
            if isinstance(obstacle, dict) and obstacle.get("file") is not None:
                raise SpecError(f"obstacles.{i}.file: file paths are not accepted here; send the mesh inline")
    try:
        return EnvironmentSpec.model_validate(raw)
    except ValidationError as e:
        raise SpecError(format_validation_error(e)) from e


def load_spec(path: str | Path) -> EnvironmentSpec:
    """Load a spec from a YAML or JSON file; mesh files are resolved relative to it and inlined."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as e:
        raise SpecError(f"{path}: cannot be read: {e.strerror}") from e
    try:
        raw = json.loads(text) if path.suffix == ".json" else yaml.safe_load(text)
    except (yaml.YAMLError, json.JSONDecodeError) as e:
        raise SpecError(f"{path}: not valid YAML/JSON: {e}") from e
    return parse_spec(raw, allow_files=True, base=path.parent)
