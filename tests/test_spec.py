"""Environment specs: the built-ins, hashing, and rejection of bad specs with a message naming the field."""

from __future__ import annotations

import copy
import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import trimesh
import yaml

from oraclenet.builtins import ENV_DIR, builtin_names, builtin_spec, resolve_spec
from oraclenet.errors import SpecError
from oraclenet.learning import ModelStore
from oraclenet.robots import collision_checker
from oraclenet.spec import MeshObstacle, load_spec, parse_spec
from tests.support import TINY_RAW, tiny_raw

# The paper's eight 2D maps (point robot), its planar 3-, 4- and 6-link arms, and a 7-DOF arm at a shelf.
POINT_BUILTINS = [f"difficult{i}" for i in range(1, 5)] + [f"simple{i}" for i in range(1, 5)]
ARM_BUILTINS = {
    "arm3": ("planar_arm", 3), "arm4": ("planar_arm", 4), "arm6": ("planar_arm", 6), "panda_shelf": ("urdf", 7)
}
EXPECTED_BUILTINS = sorted(POINT_BUILTINS + list(ARM_BUILTINS))


def test_builtins_all_load_with_distinct_stable_hashes() -> None:
    assert builtin_names() == EXPECTED_BUILTINS
    hashes = {}
    for name in builtin_names():
        spec = builtin_spec(name)
        assert spec.name == name
        kind, dof = ARM_BUILTINS.get(name, ("point", 2))
        assert spec.dof == dof and spec.robot.kind == kind
        assert spec.obstacles, f"{name} has no obstacles"
        # Stable: loading again, or validating the same YAML by hand, gives the same hash.
        assert builtin_spec(name).spec_hash() == spec.spec_hash()
        raw = yaml.safe_load((ENV_DIR / f"{name}.yaml").read_text())
        assert parse_spec(raw, allow_files=True, base=ENV_DIR).spec_hash() == spec.spec_hash()
        hashes[name] = spec.spec_hash()
    assert len(set(hashes.values())) == len(hashes)
    assert all(len(h) == 16 and int(h, 16) >= 0 for h in hashes.values())


def test_distilling_the_base_paths_is_part_of_a_spec_only_when_asked_for() -> None:
    # The setting came after models were shipped: at its default a spec hashes as it did before it,
    # so their records still name the spec they were trained from.
    raw = tiny_raw(aggregation={"rounds": 2})
    asked = copy.deepcopy(raw)
    asked["aggregation"]["distil_base"] = True
    default = copy.deepcopy(raw)
    default["aggregation"]["distil_base"] = False
    assert parse_spec(default).spec_hash() == parse_spec(raw).spec_hash() != parse_spec(asked).spec_hash()
    assert parse_spec(asked).aggregation.distil_base and not parse_spec(raw).aggregation.distil_base
    for name in ("simple1", "difficult1", "arm3"):  # shipped models trained from the built-in spec as it is
        store = ModelStore(Path(__file__).resolve().parent.parent / "models")
        record = json.loads((store.root / name / f"{store.active_version(name)}.json").read_text())
        assert record["spec_hash"] == builtin_spec(name).spec_hash(), name


def test_a_spec_saved_with_the_old_shortcut_clock_keeps_its_hash() -> None:
    # The shortcuts' clock went from 20 ms to none; a spec stored with the old default written out in
    # full (as the service's registry does) must still name its trained model, and only another
    # setting of the clock, which a client chose, changes the hash.
    base = tiny_raw()
    old, other = copy.deepcopy(base), copy.deepcopy(base)
    old.setdefault("planner", {})["shortcut_time_s"] = 0.02
    other.setdefault("planner", {})["shortcut_time_s"] = 0.05
    assert parse_spec(base).planner.shortcut_time_s is None
    assert parse_spec(old).spec_hash() == parse_spec(base).spec_hash() != parse_spec(other).spec_hash()


def test_taking_other_routes_by_default_is_no_part_of_what_a_model_was_trained_from() -> None:
    # A serving preference: no training rolls the network out with other routes or cuts a path's
    # corners, so turning them on for the built-in maps, capping their repairs, trying them on shorter
    # paths or turning the corner cuts off keeps their shipped models' records naming their spec (and
    # a pipeline run again on the same inputs makes no new model). The registry keys plans by the
    # whole spec.
    base = tiny_raw()
    variants = []
    for routes, repairs, above, sweeps in ((False, None, 1.1, 8), (True, None, 1.1, 0), (True, 0, 1.0, 3),
                                           (True, 4, 1.3, 8)):
        raw = copy.deepcopy(base)
        raw.setdefault("planner", {}).update(other_routes=routes, other_routes_repairs=repairs,
                                             other_routes_above=above, tighten_sweeps=sweeps)
        variants.append(parse_spec(raw))
    assert {spec.spec_hash() for spec in variants} == {parse_spec(base).spec_hash()}
    assert variants[3].planner.other_routes_repairs == 4 and parse_spec(base).planner.other_routes_repairs is None
    other = copy.deepcopy(base)
    other.setdefault("planner", {})["max_steps"] = 77  # a planner setting that is hashed still is
    assert parse_spec(other).spec_hash() != parse_spec(base).spec_hash()


def test_builtin_obstacles_leave_free_space() -> None:
    for name in builtin_names():
        checker = collision_checker(builtin_spec(name))
        pts = checker.space.sample(np.random.default_rng(0), 200)
        frac = checker.are_valid(pts).mean()
        assert 0.2 < frac < 1.0, f"{name}: {frac:.0%} of the space is free"


def test_resolve_spec_unknown_name_is_a_spec_error() -> None:
    with pytest.raises(SpecError, match="neither a built-in"):
        resolve_spec("no-such-env")
    with pytest.raises(KeyError):
        builtin_spec("no-such-env")


def test_hash_equal_for_equal_specs_and_explicit_defaults() -> None:
    a = parse_spec(TINY_RAW)
    b = parse_spec(copy.deepcopy(TINY_RAW))
    assert a == b and a.spec_hash() == b.spec_hash()
    explicit = tiny_raw(robot={"kind": "point", "radius": 0.0}, collision={"resolution": 0.5})
    assert parse_spec(explicit).spec_hash() == a.spec_hash()
    # ints and floats for the same numbers are the same spec
    floats = tiny_raw(bounds=[[0.0, 20.0], [0.0, 20.0]])
    assert parse_spec(floats).spec_hash() == a.spec_hash()


def test_hash_ignores_description_but_not_what_shapes_a_model() -> None:
    base = parse_spec(TINY_RAW).spec_hash()
    assert parse_spec(tiny_raw(description="something else entirely")).spec_hash() == base

    moved = tiny_raw()
    moved["obstacles"][0]["pose"]["xyz"] = [10.5, 7, 0]
    assert parse_spec(moved).spec_hash() != base

    # the same world under another name is the same problem
    assert parse_spec(tiny_raw(name="tiny2")).spec_hash() == base
    assert parse_spec(tiny_raw(training={**TINY_RAW["training"], "seed": 1})).spec_hash() != base
    assert parse_spec(tiny_raw(network={"layers": 2, "units": 16})).spec_hash() != base


def test_world_and_dataset_hashes_track_only_what_they_depend_on() -> None:
    spec = parse_spec(TINY_RAW)
    retrained = parse_spec(tiny_raw(network={"layers": 2, "units": 16}))
    assert retrained.world_hash() == spec.world_hash()
    assert retrained.dataset_hash() == spec.dataset_hash()
    more_paths = parse_spec(tiny_raw(oracle={**TINY_RAW["oracle"], "paths": 123}))
    assert more_paths.world_hash() == spec.world_hash()
    assert more_paths.dataset_hash() != spec.dataset_hash()
    moved = tiny_raw()
    moved["obstacles"][0]["pose"]["xyz"] = [10.5, 7, 0]
    assert parse_spec(moved).world_hash() != spec.world_hash()


def test_parse_spec_does_not_mutate_the_callers_data() -> None:
    raw = tiny_raw()
    before = copy.deepcopy(raw)
    parse_spec(raw)
    assert raw == before


def _with_obstacle(obstacle: dict[str, Any]) -> dict[str, Any]:
    return tiny_raw(obstacles=[obstacle])


BAD_SPECS = [
    pytest.param(tiny_raw(bounds=[[0, 20], [5, 5]]), "bounds", id="bounds-lo-equals-hi"),
    pytest.param(tiny_raw(bounds=[[20, 0], [0, 20]]), "bounds", id="bounds-lo-above-hi"),
    pytest.param(_with_obstacle({"type": "torus", "radius": 1}), "obstacles.0", id="unknown-obstacle-type"),
    pytest.param(_with_obstacle({"type": "box", "size": [-1, 2, 2]}), "size", id="negative-box-size"),
    pytest.param(_with_obstacle({"type": "sphere", "radius": 0}), "radius", id="zero-radius"),
    pytest.param(
        _with_obstacle({"type": "polygon", "vertices": [[0, 0], [4, 4], [4, 0], [0, 4]]}),
        "vertices",
        id="self-intersecting-polygon",
    ),
    pytest.param(
        _with_obstacle({"type": "polygon", "vertices": [[0, 0], [1, 1], [2, 2]]}),
        "vertices",
        id="degenerate-polygon",
    ),
    pytest.param(tiny_raw(bounds=[[0, 20], [0, 20], [0, 20]]), "bounds", id="point-robot-3-bounds"),
    pytest.param(tiny_raw(colour="red"), "colour", id="extra-unknown-key"),
    pytest.param(
        _with_obstacle({"type": "box", "size": [1, 1, 1], "colour": "red"}), "colour", id="extra-obstacle-key"
    ),
    pytest.param(tiny_raw(name="../etc"), "name", id="name-traversal"),
    pytest.param(tiny_raw(name="Tiny"), "name", id="name-uppercase"),
    pytest.param(tiny_raw(name=""), "name", id="name-empty"),
    pytest.param(tiny_raw(bounds=[[0, float("nan")], [0, 20]]), "bounds", id="bounds-nan"),
    pytest.param(
        _with_obstacle({"type": "box", "size": [1, 1, 1], "pose": {"xyz": [float("inf"), 0, 0]}}),
        "xyz",
        id="pose-inf",
    ),
    pytest.param(tiny_raw(oracle={"nodes_per_axis": 1}), "nodes_per_axis", id="grid-too-small"),
    pytest.param(tiny_raw(robot={"kind": "point", "radius": -1}), "radius", id="negative-robot-radius"),
    pytest.param(
        _with_obstacle({"type": "mesh", "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "faces": [[0, 1, 5]]}),
        "vertex",
        id="mesh-face-out-of-range",
    ),
    pytest.param(
        _with_obstacle({"type": "mesh", "data": "AAAA"}), "file_type", id="mesh-data-without-file-type"
    ),
    pytest.param(
        _with_obstacle({"type": "mesh", "data": "not base64!", "file_type": "stl"}), "base64", id="mesh-bad-base64"
    ),
]


@pytest.mark.parametrize(("raw", "field"), BAD_SPECS)
def test_bad_specs_are_rejected_naming_the_field(raw: dict[str, Any], field: str) -> None:
    with pytest.raises(SpecError) as info:
        parse_spec(raw)
    assert field in info.value.message
    assert info.value.code == "INVALID_SPEC"
    assert isinstance(info.value, ValueError)


def test_non_mapping_spec_is_rejected() -> None:
    with pytest.raises(SpecError, match="mapping"):
        parse_spec([1, 2, 3])


def test_mesh_file_is_refused_by_parse_spec(tmp_path: Path) -> None:
    (tmp_path / "m.stl").write_bytes(trimesh.creation.box().export(file_type="stl"))
    raw = _with_obstacle({"type": "mesh", "file": str(tmp_path / "m.stl")})
    with pytest.raises(SpecError, match=r"obstacles\.0\.file"):
        parse_spec(raw)


def _box_mesh(centre: tuple[float, float], size: float) -> dict[str, Any]:
    box = trimesh.creation.box(extents=[size, size, 2.0])
    box.apply_translation([centre[0], centre[1], 0.0])
    return {"vertices": box.vertices.tolist(), "faces": box.faces.tolist()}


def test_inline_convex_mesh_blocks_points_inside_it() -> None:
    raw = _with_obstacle({"type": "mesh", **_box_mesh((5.0, 5.0), 4.0)})
    checker = collision_checker(parse_spec(raw))
    assert not checker.is_valid([5.0, 5.0])  # the middle: wholly inside the solid
    assert not checker.is_valid([6.5, 3.6])
    assert checker.is_valid([7.5, 5.0])
    assert checker.is_valid([15.0, 15.0])
    assert not checker.segment_is_free([1.0, 5.0], [9.0, 5.0])


def test_inline_mesh_pose_and_scale_are_applied() -> None:
    raw = _with_obstacle({"type": "mesh", **_box_mesh((0.0, 0.0), 2.0), "scale": 2.0, "pose": {"xyz": [15, 15, 0]}})
    checker = collision_checker(parse_spec(raw))
    assert not checker.is_valid([15.0, 15.0])
    assert not checker.is_valid([16.8, 16.8])  # inside the 4 x 4 scaled box
    assert checker.is_valid([17.5, 15.0])
    assert checker.is_valid([1.0, 1.0])


def test_load_spec_inlines_a_mesh_file(tmp_path: Path) -> None:
    box = trimesh.creation.box(extents=[4.0, 4.0, 2.0])
    (tmp_path / "block.stl").write_bytes(box.export(file_type="stl"))
    raw = _with_obstacle({"type": "mesh", "file": "block.stl", "pose": {"xyz": [5, 5, 0]}})
    (tmp_path / "env.yaml").write_text(yaml.safe_dump(raw))
    spec = load_spec(tmp_path / "env.yaml")
    mesh = spec.obstacles[0]
    assert isinstance(mesh, MeshObstacle)
    assert mesh.file is None and mesh.data and mesh.file_type == "stl"
    # The stored spec no longer depends on the file.
    (tmp_path / "block.stl").unlink()
    again = parse_spec(spec.model_dump(mode="json", exclude_none=True))
    assert again.spec_hash() == spec.spec_hash()
    checker = collision_checker(again)
    assert not checker.is_valid([5.0, 5.0])
    assert checker.is_valid([8.0, 5.0])


def test_spec_without_mesh_round_trips_through_its_dump() -> None:
    spec = parse_spec(TINY_RAW)
    assert parse_spec(spec.model_dump(mode="json")) == spec


def test_spec_with_inline_mesh_round_trips_through_its_dump() -> None:
    spec = parse_spec(_with_obstacle({"type": "mesh", **_box_mesh((5.0, 5.0), 4.0)}))
    assert parse_spec(spec.model_dump(mode="json")) == spec


def test_load_spec_missing_mesh_file_and_bad_yaml(tmp_path: Path) -> None:
    raw = _with_obstacle({"type": "mesh", "file": "missing.stl"})
    (tmp_path / "env.yaml").write_text(yaml.safe_dump(raw))
    with pytest.raises(SpecError, match="missing.stl"):
        load_spec(tmp_path / "env.yaml")
    (tmp_path / "bad.yaml").write_text("name: [unclosed\n")
    with pytest.raises(SpecError, match="YAML"):
        load_spec(tmp_path / "bad.yaml")
    with pytest.raises(SpecError, match="cannot be read"):
        load_spec(tmp_path / "nope.yaml")


def test_load_spec_reads_json(tmp_path: Path) -> None:
    import json

    (tmp_path / "env.json").write_text(json.dumps(TINY_RAW))
    assert load_spec(tmp_path / "env.json").spec_hash() == parse_spec(TINY_RAW).spec_hash()


def test_a_dataset_cannot_have_more_shards_than_paths() -> None:
    raw = tiny_raw()
    with pytest.raises(SpecError, match="shards .* cannot exceed paths"):
        parse_spec({**raw, "oracle": {**raw["oracle"], "paths": 10, "shards": 11}})
    assert parse_spec({**raw, "oracle": {**raw["oracle"], "paths": 10, "shards": 10}}).oracle.shards == 10
