"""The URDF serial arm: chain parsing, forward kinematics against yourdfpy, scene and self-collision, spec
errors, mesh collision geometry, and the 3D drawing, on the shipped 7-DOF panda_shelf environment."""

from __future__ import annotations

import base64
import copy
import io
import math
import shutil
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import trimesh
import yaml
import yourdfpy

from oraclenet.collision.scene import Scene
from oraclenet.errors import SpecError
from oraclenet.render.arm3d import png_serial_arm
from oraclenet.robots import SerialArmModel, collision_checker
from oraclenet.robots.sphere_motion import motion_stage
from oraclenet.robots.sphere_stage import CERTAIN, CLEAR, UNKNOWN, exact_tests
from oraclenet.spec import EnvironmentSpec, SerialArmRobot, load_spec, parse_spec
from tests.support import assert_motions_match_fcl

ENVS = Path(__file__).resolve().parents[1] / "oraclenet" / "envs"
SHELF = ENVS / "panda_shelf.yaml"
URDF_TEXT = (ENVS / "panda7.urdf").read_text()

# Franka's "ready" pose; its tool point is at (0.307, 0, 0.487) on the real arm.
HOME = np.array([0.0, -math.pi / 4, 0.0, -3 * math.pi / 4, 0.0, math.pi / 2, math.pi / 4])
# The tool point lies inside the lower shelf board (z 0.44 .. 0.46), the rest of the arm clear of the shelf.
IN_BOARD = np.array([-1.27, -0.46, 0.61, -2.31, 1.27, 1.78, 1.64])
LOWER_BOARD = 5  # its index in the spec's obstacles
# The elbow folded back and down: the hand and flange hit the base and the shoulder; nothing else touches.
FOLDED = np.array([-2.31, -0.93, 2.02, -2.98, -2.14, 3.45, 1.8])
# The wrist bent so the hand touches the forearm (panda_link5), and nothing else touches.
HAND_ON_FOREARM = np.array([2.18, -0.11, 0.28, -2.1, 1.46, 0.08, -0.74])

LIMITS = [
    (-2.8973, 2.8973), (-1.7628, 1.7628), (-2.8973, 2.8973), (-3.0718, -0.0698),
    (-2.8973, 2.8973), (-0.0175, 3.7525), (-2.8973, 2.8973),
]


@pytest.fixture(scope="module")
def shelf() -> EnvironmentSpec:
    return load_spec(SHELF)


@pytest.fixture(scope="module")
def scene(shelf: EnvironmentSpec) -> Scene:
    return Scene(shelf)


@pytest.fixture(scope="module")
def model(shelf: EnvironmentSpec) -> SerialArmModel:
    assert isinstance(shelf.robot, SerialArmRobot)
    return SerialArmModel(shelf.robot)


def shelf_raw(**robot: Any) -> dict[str, Any]:
    """The shipped spec as inline data (URDF text included), with robot fields replaced."""
    raw: dict[str, Any] = load_spec(SHELF).model_dump(mode="json")
    raw["robot"].update(copy.deepcopy(robot))
    return raw


def arm(spec_raw: dict[str, Any]) -> SerialArmModel:
    spec = parse_spec(spec_raw)
    assert isinstance(spec.robot, SerialArmRobot)
    return SerialArmModel(spec.robot)


def random_configurations(n: int, seed: int = 0) -> np.ndarray:
    lo, hi = np.array(LIMITS).T
    return np.random.default_rng(seed).uniform(lo, hi, size=(n, 7))


# -- the shipped environment ----------------------------------------------------------------------------


def test_panda_shelf_is_a_seven_dof_arm_within_its_joint_limits(shelf: EnvironmentSpec) -> None:
    assert shelf.name == "panda_shelf" and shelf.dof == 7
    assert isinstance(shelf.robot, SerialArmRobot) and shelf.robot.dof == 7
    assert shelf.collision.resolution == 0.05
    chain = shelf.robot.chain()
    assert [j.name for j in chain.joints] == [f"panda_joint{i}" for i in range(1, 8)]
    assert [j.limits for j in chain.joints] == LIMITS
    for (lo, hi), joint in zip(shelf.bounds, chain.joints):
        assert joint.limits is not None and joint.limits[0] <= lo < hi <= joint.limits[1]
    assert chain.links[-1].members == ("panda_link7", "panda_link8", "panda_hand")  # fixed joints folded


def test_home_pose_puts_the_tool_where_the_real_arm_has_it(model: SerialArmModel) -> None:
    assert model.end_effector(HOME)[0] == pytest.approx([0.3069, 0.0, 0.4869], abs=1e-3)
    # All joints at 0: the arm stands straight up, the hand pointing down beside the wrist.
    assert model.end_effector(np.zeros(7))[0] == pytest.approx([0.088, 0.0, 0.8226], abs=1e-4)


def test_batched_forward_kinematics_equals_yourdfpy_for_every_link(model: SerialArmModel) -> None:
    reference = yourdfpy.URDF.load(io.StringIO(URDF_TEXT), build_scene_graph=True, load_meshes=False)
    qs = random_configurations(20, seed=1)
    frames = model.link_transforms(qs)
    tools = model.end_effector(qs)
    assert frames.shape == (20, 8, 4, 4)
    for q, batch, tool in zip(qs, frames, tools):
        reference.update_cfg(q)
        for i, link in enumerate(model.chain.links):
            np.testing.assert_allclose(batch[i], reference.get_transform(link.name), atol=1e-12)
        hand = reference.get_transform("panda_hand") @ np.array([0.0, 0.0, 0.1034, 1.0])
        np.testing.assert_allclose(tool, hand[:3], atol=1e-12)
        np.testing.assert_allclose(model.link_transforms(q)[0], batch, atol=1e-12)  # one at a time


def test_single_and_batched_collision_checks_agree(model: SerialArmModel, scene: Scene) -> None:
    qs = np.vstack([random_configurations(300, seed=2), HOME, IN_BOARD, FOLDED, HAND_ON_FOREARM])
    fcl_says = np.array([model.collides_fcl(scene, q) for q in qs])
    np.testing.assert_array_equal(model.collides_many(scene, qs), fcl_says)
    np.testing.assert_array_equal([model.collides(scene, q) for q in qs], fcl_says)
    assert 0.2 < fcl_says.mean() < 0.8  # both kinds are exercised


def test_a_sphere_centre_inside_a_solid_box_is_a_collision_without_fcl(
    shelf: EnvironmentSpec, model: SerialArmModel, scene: Scene, monkeypatch: pytest.MonkeyPatch
) -> None:
    # The shelf's boards are unrotated boxes: where a primitive link's sphere centre lies inside one, the
    # batched check answers "colliding" with no FCL call, and every such answer is FCL's own.
    qs = random_configurations(600, seed=5)
    fcl_says = np.array([model.collides_fcl(scene, q) for q in qs])
    asked: list[int] = []
    exact = model._exact

    def counted(*args: Any) -> bool:
        asked.append(1)
        return exact(*args)

    monkeypatch.setattr(model, "_exact", counted)
    np.testing.assert_array_equal(model.collides_many(scene, qs), fcl_says)
    assert len(asked) < 0.8 * fcl_says.sum()  # many collisions were certain without FCL
    # A tilted box is not its own bounding box: nothing inside that box is certain (one piece a box here).
    raw = shelf.model_dump(mode="json")
    raw["obstacles"][LOWER_BOARD]["pose"]["rpy"] = [0.0, 0.0, 0.3]
    tilted = Scene(parse_spec(raw))
    assert not tilted.solid_box[LOWER_BOARD] and tilted.solid_box.sum() == len(tilted.solid_box) - 1
    np.testing.assert_array_equal(model.collides_many(tilted, qs), [model.collides_fcl(tilted, q) for q in qs])


def test_the_base_pose_places_the_arm(model: SerialArmModel) -> None:
    moved = arm(shelf_raw(base={"xyz": [1.0, -2.0, 0.5], "rpy": [0.0, 0.0, math.pi / 2]}))
    x, y, z = model.end_effector(HOME)[0]
    assert moved.end_effector(HOME)[0] == pytest.approx([1.0 - y, -2.0 + x, 0.5 + z])


# -- collision ------------------------------------------------------------------------------------------


def test_home_and_zero_are_free_and_the_hand_in_a_board_collides(
    shelf: EnvironmentSpec, model: SerialArmModel, scene: Scene
) -> None:
    assert not model.collides(scene, HOME)
    assert not model.collides(scene, np.zeros(7))
    tool = model.end_effector(IN_BOARD)[0]
    board = shelf.obstacles[LOWER_BOARD]
    assert np.all(np.abs(tool - board.pose.xyz) <= np.array(board.size) / 2)  # type: ignore[union-attr]
    assert model.collides(scene, IN_BOARD)
    raw = shelf.model_dump(mode="json")
    del raw["obstacles"][LOWER_BOARD]
    assert not model.collides(Scene(parse_spec(raw)), IN_BOARD)  # it was the board


def test_the_shelf_scene_is_partly_free_and_its_compartments_are_reachable(
    model: SerialArmModel, scene: Scene
) -> None:
    qs = random_configurations(2000, seed=3)
    free = ~model.collides_many(scene, qs)
    assert 0.4 < free.mean() < 0.8
    tool = model.end_effector(qs[free])
    inside = (tool[:, 0] > 0.35) & (tool[:, 0] < 0.7) & (np.abs(tool[:, 1]) < 0.5)
    for lo, hi in [(0.16, 0.44), (0.46, 0.74), (0.76, 1.04)]:
        assert np.any(inside & (tool[:, 2] > lo) & (tool[:, 2] < hi)), f"no free pose reaches z {lo}..{hi}"


def test_self_collision_is_detected_only_when_asked_for(shelf: EnvironmentSpec) -> None:
    raw = shelf.model_dump(mode="json")
    raw["obstacles"] = []
    empty = Scene(parse_spec(raw))
    checked = arm(raw)
    assert checked.collides(empty, FOLDED)
    assert {frozenset(p) for p in checked.self_collides(FOLDED)} >= {frozenset(("panda_link0", "panda_hand"))}
    assert not checked.collides(empty, HOME) and not checked.collides(empty, np.zeros(7))
    raw["robot"]["self_collision"] = False
    unchecked = arm(raw)
    assert not unchecked.collides(empty, FOLDED)
    assert unchecked.self_collides(FOLDED) == []


def test_allowed_contacts_are_not_checked(shelf: EnvironmentSpec, model: SerialArmModel, scene: Scene) -> None:
    assert model.collides(scene, HAND_ON_FOREARM)
    assert model.self_collides(HAND_ON_FOREARM) == [("panda_link5", "panda_hand")]
    assert isinstance(shelf.robot, SerialArmRobot)
    allowed = [*map(list, shelf.robot.allowed_contacts), ["panda_hand", "panda_link5"]]
    relaxed = arm(shelf_raw(allowed_contacts=allowed))
    assert not relaxed.collides(scene, HAND_ON_FOREARM)
    assert relaxed.collides(scene, FOLDED)  # other pairs still count
    # The shipped pairs are skipped too: no checked pair joins them.
    shipped = {frozenset(pair) for pair in shelf.robot.allowed_contacts}
    names = [shape.link for link in model.chain.links for shape in link.shapes]
    assert not any(frozenset((names[a], names[b])) in shipped for a, b in model.self_pairs)


# -- spec errors ----------------------------------------------------------------------------------------

FLOATING = URDF_TEXT.replace('name="panda_joint4" type="revolute"', 'name="panda_joint4" type="floating"')
MESHED = URDF_TEXT.replace('<sphere radius="0.04"/>', '<mesh filename="meshes/wrist.stl"/>')
TWO_TIPS = URDF_TEXT.replace(
    "</robot>",
    '<link name="camera"/><joint name="camera_mount" type="revolute"><parent link="panda_link0"/>'
    '<child link="camera"/><axis xyz="0 0 1"/><limit lower="-1" upper="1"/></joint></robot>',
)


@pytest.mark.parametrize(
    ("robot", "bounds", "message"),
    [
        ({"urdf": "<robot name='x'><link name='a'>"}, None, "not valid XML"),
        ({"urdf": "this is not a URDF"}, None, "not valid XML"),
        ({"tip_link": "panda_gripper"}, None, "tip_link 'panda_gripper' is not a link"),
        ({"base_link": "panda_link5", "tip_link": "panda_link2"}, None, "no chain of joints from base_link"),
        ({"base_link": "panda_link7"}, None, "from 'panda_link7' to 'panda_hand' has no actuated joint"),
        ({"urdf": FLOATING}, None, "'floating'"),
        ({"urdf": MESHED}, None, "mesh 'meshes/wrist.stl' is not given in robot.meshes"),
        ({"urdf": TWO_TIPS, "tip_link": None}, None, "branches below 'panda_link0' (leaves: camera, panda_hand)"),
        ({"allowed_contacts": [["panda_link1", "panda_elbow"]]}, None, "'panda_elbow' is not a link"),
        ({}, [*LIMITS[:3], (-3.2, -0.0698), *LIMITS[4:]], "exceeds joint 'panda_joint4'"),
        ({}, LIMITS[:6], "7 actuated joints"),
    ],
)
def test_a_bad_urdf_robot_is_a_spec_error_naming_the_problem(
    robot: dict[str, Any], bounds: list[tuple[float, float]] | None, message: str
) -> None:
    raw = shelf_raw(**robot)
    if bounds is not None:
        raw["bounds"] = bounds
    with pytest.raises(SpecError, match="robot.urdf|bounds") as caught:
        parse_spec(raw)
    assert message in str(caught.value)


def test_load_spec_reads_the_urdf_beside_the_spec_and_reports_its_problems(tmp_path: Path) -> None:
    shutil.copy(ENVS / "panda7.urdf", tmp_path / "arm.urdf")
    raw = yaml.safe_load(SHELF.read_text())
    raw["robot"]["file"] = "arm.urdf"
    (tmp_path / "ok.yaml").write_text(yaml.safe_dump(raw))
    assert load_spec(tmp_path / "ok.yaml").dof == 7

    raw["robot"]["tip_link"] = "panda_link9"
    (tmp_path / "tip.yaml").write_text(yaml.safe_dump(raw))
    with pytest.raises(SpecError, match="tip_link 'panda_link9' is not a link"):
        load_spec(tmp_path / "tip.yaml")

    (tmp_path / "arm.urdf").write_text(MESHED)
    raw["robot"]["tip_link"] = "panda_hand"
    (tmp_path / "mesh.yaml").write_text(yaml.safe_dump(raw))
    with pytest.raises(SpecError, match="meshes/wrist.stl"):
        load_spec(tmp_path / "mesh.yaml")


def test_inline_specs_refuse_urdf_files() -> None:
    raw = shelf_raw()
    raw["robot"]["file"] = "panda7.urdf"
    with pytest.raises(SpecError, match="robot.file"):
        parse_spec(raw)


# -- mesh collision geometry ----------------------------------------------------------------------------

ONE_LINK = """<robot name="stick">
  <link name="base"/>
  <joint name="turn" type="revolute">
    <parent link="base"/><child link="stick"/><axis xyz="0 0 1"/>
    <limit lower="-3.14" upper="3.14"/>
  </joint>
  <link name="stick">
    <collision>
      <geometry><mesh filename="package://stick/stick.stl" scale="0.5 1 1"/></geometry>
    </collision>
  </link>
</robot>"""


def test_a_mesh_collision_element_given_through_meshes_collides() -> None:
    # x 0 .. 1 in the file, off its frame's origin; the URDF's scale halves it to 0 .. 0.5.
    stl = trimesh.creation.box(extents=[1.0, 0.05, 0.05]).apply_translation([0.5, 0.0, 0.0]).export(file_type="stl")
    meshes = {"package://stick/stick.stl": base64.b64encode(stl).decode()}
    raw: dict[str, Any] = {
        "name": "stick",
        "robot": {"kind": "urdf", "urdf": ONE_LINK, "meshes": meshes},
        "bounds": [[-3.14, 3.14]],
        "obstacles": [{"type": "box", "size": [0.1, 0.1, 0.1], "pose": {"xyz": [0.4, 0.0, 0.0]}}],
    }
    spec = parse_spec(raw)
    assert isinstance(spec.robot, SerialArmRobot) and spec.dof == 1
    model = SerialArmModel(spec.robot)
    (shape,) = model.chain.links[1].shapes
    assert shape.mesh.extents == pytest.approx([0.5, 0.05, 0.05])
    scene = Scene(spec)
    assert model.collides(scene, np.array([0.0]))  # the stick, x 0 .. 0.5, reaches the box at x 0.35
    assert not model.collides(scene, np.array([math.pi / 2]))
    assert not model.collides(scene, np.array([0.5]))  # its far end at (0.44, 0.24): clear of the box
    qs = np.linspace(-3.14, 3.14, 41)[:, None]
    np.testing.assert_array_equal(model.collides_many(scene, qs), [model.collides(scene, q) for q in qs])
    with pytest.raises(SpecError, match="'package://stick/stick.stl'"):
        parse_spec({**raw, "robot": {**raw["robot"], "meshes": {"package://stick/stick.stl": "bm90IGFuIHN0bA=="}}})


# -- drawing --------------------------------------------------------------------------------------------


def test_png_serial_arm_draws_a_short_path(shelf: EnvironmentSpec) -> None:
    png = png_serial_arm(shelf, np.array([HOME, IN_BOARD * 0.5 + HOME * 0.5]), poses=3, size=(400, 300))
    assert png.startswith(b"\x89PNG\r\n\x1a\n")
    assert png_serial_arm(shelf, None).startswith(b"\x89PNG\r\n\x1a\n")


def test_self_collision_counts_even_without_obstacles() -> None:
    # With no obstacle at all, a folded arm is still refused: the checker must not skip the robot.
    raw = load_spec(SHELF).model_dump(mode="json")
    spec = parse_spec({**raw, "name": "bare", "obstacles": []})
    checker = collision_checker(spec)
    rng = np.random.default_rng(3)
    qs = checker.space.sample(rng, 400)
    folded = [q for q in qs if checker.robot.collides(checker.scene, q)]
    assert folded, "some random configurations fold the arm onto itself"
    assert not checker.is_valid(folded[0]) and not checker.are_valid(np.array(folded)).any()
    free = next(q for q in qs if not checker.robot.collides(checker.scene, q))
    assert not checker.segment_is_free(free, folded[0])


def test_the_spheres_cover_every_collision_shape(model: SerialArmModel) -> None:
    # Points on every shape's surface (its mesh, in the shape's frame) lie inside one of its spheres:
    # the sphere stage may then clear a pair only where the shapes cannot touch.
    spheres = model.spheres
    rng = np.random.default_rng(0)
    for s, shape in enumerate(model._shapes):
        points = trimesh.sample.sample_surface(shape.mesh, 400, seed=int(rng.integers(1 << 30)))[0]
        mine = spheres.shape == s
        centres, radii = spheres.local[mine, :3], spheres.radius[mine]
        gaps = np.linalg.norm(points[:, None, :] - centres[None], axis=2) - radii[None]
        assert gaps.min(axis=1).max() <= 1e-9, f"shape {s} of {shape.link} sticks out of its spheres"


def test_each_shapes_bounding_sphere_holds_all_its_spheres(model: SerialArmModel) -> None:
    # The sphere stage skips a shape's spheres wherever its bounding sphere touches nothing: a sphere
    # poking out of it could then touch a box or a link unseen, and a colliding arm would pass as clear.
    spheres = model.spheres
    for s in range(len(model._shapes)):
        mine = spheres.shape == s
        reach = np.linalg.norm(spheres.local[mine, :3] - spheres.bound_center[s], axis=1) + spheres.radius[mine]
        assert reach.max() < spheres.bound_radius[s], f"shape {s}: a sphere reaches past its bounding sphere"
        # and it is tight: not so large that it clears nothing
        assert spheres.bound_radius[s] <= reach.max() * (1 + 1e-6) + 1e-6


def test_the_inner_balls_lie_inside_their_shapes_by_the_margin(model: SerialArmModel) -> None:
    # A contact the inner balls find must be one FCL finds: every ball, grown by the margin, lies
    # within its solid primitive (checked on points of the grown ball's surface, by the primitive's own
    # geometry); and the link primitives of the shipped arm all have some.
    import fcl

    from oraclenet.robots.spheres import INNER_MARGIN

    spheres = model.spheres
    directions = np.random.default_rng(1).normal(size=(500, 3))
    directions /= np.linalg.norm(directions, axis=1, keepdims=True)
    for s, shape in enumerate(model._shapes):
        begin, end = spheres.ball_start[s], spheres.ball_start[s + 1]
        assert end > begin, f"shape {s} of {shape.link} has no inner ball"
        g = shape.geometry
        for centre, radius in zip(spheres.ball_local[begin:end, :3], spheres.ball_radius[begin:end]):
            points = centre + (radius + INNER_MARGIN) * directions
            if isinstance(g, fcl.Sphere):
                inside = np.linalg.norm(points, axis=1) <= g.radius + 1e-12
            elif isinstance(g, fcl.Cylinder):
                inside = (np.hypot(points[:, 0], points[:, 1]) <= g.radius + 1e-12) & (
                    np.abs(points[:, 2]) <= g.lz / 2 + 1e-12)
            else:
                assert isinstance(g, fcl.Box)
                inside = np.all(np.abs(points - shape.center) <= np.array(g.side) / 2 + 1e-12, axis=1)
            assert inside.all(), f"an inner ball of shape {s} ({shape.link}) leaves it"


def test_the_inner_balls_settle_most_contacts_without_fcl_and_only_real_ones(
    shelf: EnvironmentSpec, model: SerialArmModel, scene: Scene
) -> None:
    # With the shelf and with no obstacle at all (contacts of the arm with itself), the compiled stage
    # calls most colliding configurations certain, and every certain one is FCL's collision; near-contact
    # configurations (tiny moves of colliding ones) included.
    raw = shelf.model_dump(mode="json")
    raw["obstacles"] = []
    empty = Scene(parse_spec(raw))
    for where in (scene, empty):
        qs = random_configurations(1500, seed=9)
        fcl_says = np.array([model.collides_fcl(where, q) for q in qs])
        near = qs[fcl_says] + np.random.default_rng(2).normal(0.0, 0.01, size=(int(fcl_says.sum()), 7))
        near = np.clip(near, *np.array(LIMITS).T)
        near_says = np.array([model.collides_fcl(where, q) for q in near])
        for batch, says in ((qs, fcl_says), (near, near_says)):
            status = model._stage(where, batch)
            assert np.all(says[status == CERTAIN]) and not np.any(says[status == CLEAR])
        assert np.mean(model._stage(where, qs[fcl_says]) == CERTAIN) > 0.5


def test_the_spheres_clear_most_free_configurations_and_never_a_colliding_one(
    model: SerialArmModel, scene: Scene
) -> None:
    qs = random_configurations(1500, seed=6)
    exact_calls = 0
    exact = model._exact

    def counting(*args: Any) -> bool:
        nonlocal exact_calls
        exact_calls += 1
        return exact(*args)

    model._exact = counting  # type: ignore[method-assign,assignment]
    try:
        batched = model.collides_many(scene, qs)
    finally:
        del model._exact
    one_by_one = np.array([model.collides_fcl(scene, q) for q in qs])
    np.testing.assert_array_equal(batched, one_by_one)
    # FCL runs for little more than the colliding configurations: the free ones are cleared by spheres.
    assert exact_calls <= one_by_one.sum() + 0.25 * (~one_by_one).sum()


def test_the_compiled_sphere_stage_decides_most_configurations_and_never_wrongly(
    model: SerialArmModel, scene: Scene
) -> None:
    # Its verdicts, checked against FCL: CLEAR only where FCL finds no contact, CERTAIN only where it
    # finds one; and it decides most configurations (else every check would still pay for FCL).
    qs = np.vstack([random_configurations(2000, seed=7), HOME, IN_BOARD, FOLDED, HAND_ON_FOREARM])
    status = model._stage(scene, qs)
    fcl_says = np.array([model.collides_fcl(scene, q) for q in qs])
    assert not np.any(fcl_says[status == CLEAR]) and np.all(fcl_says[status == CERTAIN])
    assert np.mean(status != UNKNOWN) > 0.6
    assert np.mean(status[~fcl_says] == CLEAR) > 0.8


def test_compiled_arm_motions_answer_as_fcl_on_every_interpolated_configuration(shelf: EnvironmentSpec) -> None:
    checker = collision_checker(shelf)
    assert isinstance(checker.robot, SerialArmModel) and checker.compiled_motions
    assert 0.1 < assert_motions_match_fcl(checker, seed=8) < 0.95


def test_a_motions_fcl_tests_are_those_of_the_configurations_it_left_undecided(shelf: EnvironmentSpec) -> None:
    # The motion stage lists the FCL tests of each configuration its spheres cannot decide as it goes:
    # they must be the ones the configuration stage lists for the same configurations, and none of a
    # motion the spheres already found blocked.
    checker = collision_checker(shelf)
    space, robot = checker.space, checker.robot
    assert isinstance(robot, SerialArmModel)
    arm_arrays = robot.stage_arrays(checker.scene)
    rng = np.random.default_rng(12)
    a = space.sample(rng, 200)
    b = a + (space.sample(rng, 200) - a) * rng.choice([0.05, 0.3, 1.0], size=(200, 1))
    for check in (0, 1, 2):
        verdicts, unknown, owner, placed, config, one, other = motion_stage(
            a, b, checker.resolution, space.lo, space.hi, space.continuous, arm_arrays, check
        )
        certain, placed_alone, config_alone, one_alone, other_alone = exact_tests(unknown, arm_arrays)
        assert len(unknown) > 20 and not certain.any() and np.all(verdicts[owner] == UNKNOWN)
        np.testing.assert_array_equal(placed, placed_alone)
        for listed, alone in ((config, config_alone), (one, one_alone), (other, other_alone)):
            np.testing.assert_array_equal(listed, alone)


def test_compiled_arm_steps_and_segments_check_their_ends_as_fcl_does(shelf: EnvironmentSpec) -> None:
    # A step's new configuration and a shortcut's new points are checked in the same compiled call as
    # their motion: an end in collision, out of bounds or NaN must block it, as separate calls would.
    checker = collision_checker(shelf)
    assert checker.compiled_steps and checker.compiled_segments
    space, scene, robot = checker.space, checker.scene, checker.robot
    assert isinstance(robot, SerialArmModel)
    rng = np.random.default_rng(11)
    a = space.sample(rng, 300)
    b = a + (space.sample(rng, 300) - a) * rng.choice([0.05, 0.3], size=(300, 1))
    b[:10] = space.hi + 0.1  # out of bounds
    a[10:15] = np.nan

    def free(q: np.ndarray) -> bool:
        return bool(np.all(q >= space.lo) and np.all(q <= space.hi)) and not robot.collides_fcl(scene, q)

    def motion_free(x: np.ndarray, y: np.ndarray) -> bool:
        return all(free(q) for q in space.interpolate(x, y, checker.resolution)[1:-1])

    segments = np.array([free(x) and free(y) and motion_free(x, y) for x, y in zip(a, b)])
    np.testing.assert_array_equal(checker.segments_are_free(a, b), segments)
    np.testing.assert_array_equal([checker.segment_is_free(x, y) for x, y in zip(a, b)], segments)
    starts = np.array([free(x) for x in a])  # a step begins where the last one ended: a valid head
    steps = np.array([free(y) and motion_free(x, y) for x, y in zip(a[starts], b[starts])])
    np.testing.assert_array_equal(checker.steps_are_free(a[starts], b[starts]), steps)
    # the draw holds every kind: free segments, blocked ones, and ends that block them
    assert 0.05 < segments.mean() < 0.9 and not segments[:15].any() and 0.05 < steps.mean() < 0.95
