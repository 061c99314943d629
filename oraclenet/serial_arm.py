"""The URDF serial arm: its kinematic chain, batched forward kinematics, and FCL collision with the scene
and with itself.

A URDF is a tree; the planner needs one chain through it, from `base_link` to `tip_link`. Links joined by
fixed joints move together, so they are folded into one rigid *body*: body 0 is `base_link` (it never
moves), body i (i ≥ 1) the child of the chain's i-th actuated joint. Links that hang off the chain (a
gripper's fingers, a camera) are folded into the body they hang from, their own joints held at rest
(0, or the limit nearest 0), so their geometry still collides. Ancestors and siblings of `base_link` are
not part of the robot. Only `<collision>` elements count; `<visual>` ones are ignored.
"""

from __future__ import annotations

import base64
import binascii
import functools
import io
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Literal

import fcl
import numpy as np
import trimesh
from lxml import etree
from numpy.typing import ArrayLike, NDArray
from yourdfpy import URDF

from oraclenet.scene import Scene, pose_matrix
from oraclenet.spec import MAX_MESH_FACES, SerialArmRobot

JointType = Literal["revolute", "continuous", "prismatic"]
_ACTUATED = ("revolute", "continuous", "prismatic")
# The <mesh> suffixes trimesh reads from bytes alone (no textures or side files needed).
_MESH_TYPES = ("stl", "obj", "ply", "off", "glb")


@dataclass(frozen=True, eq=False)
class CollisionShape:
    """One `<collision>` element: `pose` places it in its body's frame; `mesh` (its own frame) is for
    drawing, `geometry` for FCL. `center` ± `half` is a box around it in its own frame, from which a
    world box is cheap to get at any pose."""

    link: str  # the URDF link it belongs to (folded links keep their name here)
    pose: NDArray[np.float64]
    mesh: trimesh.Trimesh
    geometry: fcl.CollisionGeometry
    center: NDArray[np.float64]
    half: NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class ChainJoint:
    """An actuated joint of the chain. `origin` maps the previous body's frame to this joint's frame at
    q = 0 (fixed joints between them folded in); the joint then turns or slides along the unit `axis`."""

    name: str
    type: JointType
    axis: NDArray[np.float64]
    origin: NDArray[np.float64]
    limits: tuple[float, float] | None  # None: a continuous joint


@dataclass(frozen=True, eq=False)
class ChainLink:
    """A rigid body of the chain, named after its first link; `members` are all the URDF links folded in."""

    name: str
    members: tuple[str, ...]
    shapes: tuple[CollisionShape, ...]


@dataclass(frozen=True, eq=False)
class Chain:
    """`links[0]` is the base body; `links[i]` moves with `joints[i - 1]`. `frames` gives every modelled
    URDF link's body and fixed offset in that body's frame; `tip` is `tip_link`'s offset in the last body."""

    joints: tuple[ChainJoint, ...]
    links: tuple[ChainLink, ...]
    tip_link: str
    tip: NDArray[np.float64]
    frames: Mapping[str, tuple[int, NDArray[np.float64]]]
    urdf_links: frozenset[str] = field(default_factory=frozenset)


def parse_chain(robot: SerialArmRobot) -> Chain:
    """The chain of `robot`'s URDF, or ValueError saying what is wrong with it.

    Parsing (and loading meshes) is cached on the URDF's text, meshes and end links, since spec
    validation, `dof` and every model ask for the same chain again."""
    chain = _parse_cached(robot.urdf, tuple(sorted(robot.meshes.items())), robot.base_link, robot.tip_link)
    for pair in robot.allowed_contacts:
        for name in pair:
            if name not in chain.urdf_links:
                raise ValueError(f"allowed_contacts: {name!r} is not a link of the URDF")
    return chain


@functools.lru_cache(maxsize=16)
def _parse_cached(
    urdf: str, meshes: tuple[tuple[str, str], ...], base_link: str | None, tip_link: str | None
) -> Chain:
    return _build_chain(_parse_urdf(urdf), dict(meshes), base_link, tip_link)


def _parse_urdf(text: str) -> Any:
    # No entities, no network: the XML comes from API clients.
    parser = etree.XMLParser(remove_blank_text=True, resolve_entities=False, no_network=True)
    try:
        root = etree.fromstring(text.encode(), parser=parser)
    except etree.XMLSyntaxError as e:
        raise ValueError(f"not valid XML: {e}") from e
    if root.tag != "robot":
        raise ValueError(f"the root element is <{root.tag}>, not <robot>")
    etree.strip_tags(root, etree.Comment)
    _check_elements(root)
    try:
        return URDF._parse_robot(xml_element=root)
    except (KeyError, AttributeError, ValueError, TypeError, IndexError) as e:
        # yourdfpy's parser fails on missing attributes and elements with bare KeyErrors and the like.
        raise ValueError(f"not a valid URDF (a required element or attribute is missing or malformed: {e!r})") from e


def _check_elements(root: Any) -> None:
    """What yourdfpy's parser needs but reports only as a bare KeyError or AttributeError."""
    for i, link in enumerate(root.findall("link")):
        if not link.get("name"):
            raise ValueError(f"<link> number {i + 1} has no name")
        for k, collision in enumerate(link.findall("collision")):
            geometry = collision.find("geometry")
            if geometry is None or len(geometry) != 1:
                raise ValueError(f"collision {k} of link {link.get('name')!r} needs a <geometry> with one shape in it")
    for i, joint in enumerate(root.findall("joint")):
        name = joint.get("name")
        if not name:
            raise ValueError(f"<joint> number {i + 1} has no name")
        if not joint.get("type"):
            raise ValueError(f"joint {name!r} has no type")
        for end in ("parent", "child"):
            element = joint.find(end)
            if element is None or not element.get("link"):
                raise ValueError(f"joint {name!r} needs <{end} link=...>")


def _finite(values: ArrayLike, what: str) -> NDArray[np.float64]:
    array = np.asarray(values, dtype=np.float64)
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{what} must be finite numbers")
    return array


def _origin(matrix: NDArray[np.float64] | None, what: str) -> NDArray[np.float64]:
    return np.eye(4) if matrix is None else _finite(matrix, f"the origin of {what}")


def _rest_motion(joint: Any) -> NDArray[np.float64]:
    """The joint's motion at rest, for joints off the chain: 0, or the limit nearest 0."""
    if joint.type not in _ACTUATED:
        return np.eye(4)  # fixed, and floating or planar joints held at their origin
    value = 0.0
    if joint.type != "continuous" and joint.limit is not None:
        lo, hi = joint.limit.lower or 0.0, joint.limit.upper or 0.0
        value = min(max(0.0, lo), hi)
    if value == 0.0:
        return np.eye(4)
    axis = _finite(joint.axis, f"the axis of joint {joint.name!r}")
    axis = axis / np.linalg.norm(axis)
    if joint.type == "prismatic":
        motion = np.eye(4)
        motion[:3, 3] = value * axis
        return motion
    return np.asarray(trimesh.transformations.rotation_matrix(value, axis), dtype=np.float64)  # type: ignore[no-untyped-call]


def _build_chain(robot: Any, meshes: dict[str, str], base_link: str | None, tip_link: str | None) -> Chain:
    link_map: dict[str, Any] = {}
    for link in robot.links:
        if link.name in link_map:
            raise ValueError(f"link {link.name!r} is defined twice")
        link_map[link.name] = link
    parent_of: dict[str, Any] = {}  # child link -> the joint above it
    children: dict[str, list[Any]] = {name: [] for name in link_map}
    for joint in robot.joints:
        for end in (joint.parent, joint.child):
            if end not in link_map:
                raise ValueError(f"joint {joint.name!r} names link {end!r}, which is not defined")
        if joint.child in parent_of:
            raise ValueError(f"link {joint.child!r} is the child of two joints: a URDF must be a tree")
        parent_of[joint.child] = joint
        children[joint.parent].append(joint)
    if not link_map:
        raise ValueError("the URDF defines no links")

    if base_link is None:
        roots = [name for name in link_map if name not in parent_of]
        if len(roots) != 1:
            raise ValueError(f"the URDF has {len(roots)} root links ({', '.join(roots)}): give base_link")
        base_link = roots[0]
    elif base_link not in link_map:
        raise ValueError(f"base_link {base_link!r} is not a link of the URDF")
    if tip_link is None:
        leaves = _leaves(base_link, children)
        if len(leaves) != 1:
            raise ValueError(f"the URDF branches below {base_link!r} (leaves: {', '.join(leaves)}): give tip_link")
        tip_link = leaves[0]
    elif tip_link not in link_map:
        raise ValueError(f"tip_link {tip_link!r} is not a link of the URDF")

    path: list[Any] = []  # the joints from base_link down to tip_link
    name = tip_link
    while name != base_link:
        joint = parent_of.get(name)
        if joint is None or len(path) > len(link_map):
            raise ValueError(f"there is no chain of joints from base_link {base_link!r} down to tip_link {tip_link!r}")
        path.append(joint)
        name = joint.parent
    path.reverse()

    joints: list[ChainJoint] = []
    bodies: list[list[tuple[str, NDArray[np.float64]]]] = [[(base_link, np.eye(4))]]
    offset = np.eye(4)  # the current chain link's frame in its body's frame
    for joint in path:
        origin = offset @ _origin(joint.origin, f"joint {joint.name!r}")
        if joint.type == "fixed":
            offset = origin
            bodies[-1].append((joint.child, offset))
            continue
        if joint.type not in _ACTUATED:
            raise ValueError(
                f"joint {joint.name!r} is of type {joint.type!r}: a chain supports revolute, continuous, "
                "prismatic and fixed joints"
            )
        if joint.mimic is not None:
            raise ValueError(f"joint {joint.name!r} mimics another joint: mimic joints are not supported on the chain")
        joints.append(ChainJoint(joint.name, joint.type, _unit_axis(joint), origin, _limits(joint)))
        offset = np.eye(4)
        bodies.append([(joint.child, offset)])
    if not joints:
        raise ValueError(f"the chain from {base_link!r} to {tip_link!r} has no actuated joint")
    tip = offset

    on_chain = {base_link} | {joint.child for joint in path}
    frames: dict[str, tuple[int, NDArray[np.float64]]] = {}
    links: list[ChainLink] = []
    for index, members in enumerate(bodies):
        # Everything hanging off the chain rides along with the body it hangs from.
        folded: list[tuple[str, NDArray[np.float64]]] = []
        for member in members:
            stack = [member]
            while stack:
                name, pose = stack.pop()
                folded.append((name, pose))
                for joint in reversed(children[name]):
                    if joint.child not in on_chain:
                        what = f"joint {joint.name!r}"
                        stack.append((joint.child, pose @ _origin(joint.origin, what) @ _rest_motion(joint)))
        shapes: list[CollisionShape] = []
        for name, pose in folded:
            frames[name] = (index, pose)
            for k, collision in enumerate(link_map[name].collisions):
                shapes.append(_shape(name, k, collision, pose, meshes))
        links.append(ChainLink(members[0][0], tuple(name for name, _ in folded), tuple(shapes)))
    return Chain(tuple(joints), tuple(links), tip_link, tip, frames, frozenset(link_map))


def _leaves(base: str, children: dict[str, list[Any]]) -> list[str]:
    leaves, stack, seen = [], [base], set()
    while stack:
        name = stack.pop()
        if name in seen:
            continue
        seen.add(name)
        below = [joint.child for joint in children[name]]
        if not below:
            leaves.append(name)
        stack.extend(below)
    return sorted(leaves)


def _unit_axis(joint: Any) -> NDArray[np.float64]:
    axis = _finite(joint.axis, f"the axis of joint {joint.name!r}").reshape(-1)
    norm = float(np.linalg.norm(axis)) if axis.shape == (3,) else 0.0
    if norm < 1e-9:
        raise ValueError(f"the axis of joint {joint.name!r} must be a non-zero 3-vector")
    unit: NDArray[np.float64] = axis / norm
    return unit


def _limits(joint: Any) -> tuple[float, float] | None:
    if joint.type == "continuous":
        return None
    if joint.limit is None:
        raise ValueError(f"joint {joint.name!r} is {joint.type}, so it needs a <limit lower=... upper=...>")
    # The URDF default for a missing bound is 0.
    lo = 0.0 if joint.limit.lower is None else float(joint.limit.lower)
    hi = 0.0 if joint.limit.upper is None else float(joint.limit.upper)
    if not (math.isfinite(lo) and math.isfinite(hi)) or lo > hi:
        raise ValueError(f"the limits of joint {joint.name!r} must be finite with lower <= upper, got [{lo}, {hi}]")
    return (lo, hi)


def _positive(value: Any, what: str) -> float:
    number = float(value)
    if not (math.isfinite(number) and number > 0):
        raise ValueError(f"{what} must be a positive number, got {value}")
    return number


def _shape(link: str, k: int, collision: Any, pose: NDArray[np.float64], meshes: dict[str, str]) -> CollisionShape:
    what = f"collision {k} of link {link!r}"
    geometry = collision.geometry
    local = pose @ _origin(collision.origin, what)
    center = np.zeros(3)
    fcl_geometry: fcl.CollisionGeometry
    if geometry.box is not None:
        size = _finite(geometry.box.size, f"{what}: box size").reshape(-1)
        if size.shape != (3,) or not np.all(size > 0):
            raise ValueError(f"{what}: a box needs 3 positive sizes")
        mesh = trimesh.creation.box(extents=size)
        fcl_geometry = fcl.Box(*size.tolist())
        half = size / 2
    elif geometry.cylinder is not None:
        r = _positive(geometry.cylinder.radius, f"{what}: cylinder radius")
        length = _positive(geometry.cylinder.length, f"{what}: cylinder length")
        # Coarse meshes: they are only drawn, FCL checks the exact primitive.
        mesh = trimesh.creation.cylinder(radius=r, height=length, sections=16)
        fcl_geometry = fcl.Cylinder(r, length)
        half = np.array([r, r, length / 2])
    elif geometry.sphere is not None:
        r = _positive(geometry.sphere.radius, f"{what}: sphere radius")
        mesh = trimesh.creation.icosphere(subdivisions=1, radius=r)
        fcl_geometry = fcl.Sphere(r)
        half = np.full(3, r)
    elif geometry.mesh is not None:
        mesh = _load_mesh(geometry.mesh.filename, geometry.mesh.scale, meshes, what)
        if mesh.is_convex:
            flat = np.hstack([np.full((len(mesh.faces), 1), 3), mesh.faces]).ravel().astype(np.int64)
            fcl_geometry = fcl.Convex(np.ascontiguousarray(mesh.vertices, dtype=np.float64), len(mesh.faces), flat)
        else:  # FCL then checks its surface only, as the scene does for non-convex obstacles
            fcl_geometry = fcl.BVHModel()
            fcl_geometry.beginModel(len(mesh.vertices), len(mesh.faces))
            fcl_geometry.addSubModel(np.asarray(mesh.vertices, float), np.asarray(mesh.faces, int))
            fcl_geometry.endModel()
        lo, hi = np.asarray(mesh.bounds, dtype=np.float64)
        center, half = (lo + hi) / 2, (hi - lo) / 2
    else:
        raise ValueError(f"{what} has no geometry")
    return CollisionShape(link, local, mesh, fcl_geometry, center, half)


def _load_mesh(filename: str | None, scale: Any, meshes: dict[str, str], what: str) -> trimesh.Trimesh:
    if not filename:
        raise ValueError(f"{what}: <mesh> needs a filename")
    if filename not in meshes:
        raise ValueError(f"{what}: mesh {filename!r} is not given in robot.meshes")
    file_type = filename.rsplit(".", 1)[-1].lower() if "." in filename else ""
    if file_type not in _MESH_TYPES:
        raise ValueError(f"{what}: mesh {filename!r} has no readable type (one of {', '.join(_MESH_TYPES)})")
    try:
        blob = base64.b64decode(meshes[filename], validate=True)
    except (binascii.Error, ValueError) as e:
        raise ValueError(f"{what}: robot.meshes[{filename!r}] is not valid base64") from e
    try:
        loaded = trimesh.load(io.BytesIO(blob), file_type=file_type, force="mesh")
    except Exception as e:  # trimesh raises many kinds for unreadable files
        raise ValueError(f"{what}: mesh {filename!r} could not be read as {file_type}: {e}") from e
    if not isinstance(loaded, trimesh.Trimesh) or len(loaded.faces) == 0:
        raise ValueError(f"{what}: mesh {filename!r} holds no triangles")
    if len(loaded.faces) > MAX_MESH_FACES:
        raise ValueError(f"{what}: mesh {filename!r} has {len(loaded.faces)} faces, at most {MAX_MESH_FACES}")
    if scale is not None:
        factors = _finite(scale, f"{what}: mesh scale")
        if not np.all(factors != 0):
            raise ValueError(f"{what}: mesh scale must not be 0")
        loaded.apply_scale(factors if factors.ndim else float(factors))  # type: ignore[no-untyped-call]
    return loaded


# Configurations per chunk in `collides_many`: keeps the (configurations × shapes × pieces) temporaries small.
_CHUNK = 256
# Boxes are kept as rows (lo, −hi) and (hi, −lo): then "A meets B" is one comparison, low(A) <= high(B).
# They act on homogeneous rows (x, y, z, 1) or (hx, hy, hz, 0).
_PLUS_MINUS = np.vstack([np.hstack([np.eye(3), -np.eye(3)]), np.zeros(6)])
_TWICE = np.vstack([np.hstack([np.eye(3), np.eye(3)]), np.zeros(6)])


class SerialArmModel:
    """A URDF serial arm placed in the world at `robot.base`. Its FCL objects are built once; a check
    only moves them (so, like the other models, one instance serves one thread). Straight joint-space
    motions are not swept exactly (`sweep_collides` is None): the checker tests them at the spec's
    resolution."""

    def __init__(self, robot: SerialArmRobot) -> None:
        self.chain = chain = parse_chain(robot)
        self.dof = len(chain.joints)
        self.self_collision = robot.self_collision
        self.base: NDArray[np.float64] = pose_matrix(robot.base)

        # Each joint's motion is origin @ (A + f(q) B + g(q) C) with constant A, B, C: for a turn about
        # the unit axis, Rodrigues' I + sin K + (1 − cos) K²; for a slide, I + q N. So a configuration's
        # joint matrices take a few whole-array operations, and no per-joint matrix building.
        n = self.dof
        self._a, self._b, self._c = np.zeros((n, 4, 4)), np.zeros((n, 4, 4)), np.zeros((n, 4, 4))
        self._turns: NDArray[np.bool_] = np.array([j.type != "prismatic" for j in chain.joints])
        self._all_turn = bool(self._turns.all())
        for i, joint in enumerate(chain.joints):
            x, y, z = joint.axis
            if joint.type == "prismatic":
                slide = np.zeros((4, 4))
                slide[:3, 3] = joint.axis
                self._a[i], self._b[i] = joint.origin, joint.origin @ slide
            else:
                k = np.zeros((4, 4))
                k[:3, :3] = [[0, -z, y], [z, 0, -x], [-y, x, 0]]
                k2 = k @ k
                self._a[i] = joint.origin @ (np.eye(4) + k2)
                self._b[i] = joint.origin @ k
                self._c[i] = -(joint.origin @ k2)
        # One configuration at a time (`collides`): the joint matrices are one small matmul of the
        # coefficients (1, f, g) with the stacked A, B, C, into buffers reused from call to call.
        self._abc = np.stack([self._a, self._b, self._c], axis=1).reshape(n, 3, 16)
        self._coef = np.ones((n, 1, 3))
        self._frames = np.empty((n + 1, 4, 4))
        self._frames[0] = self.base
        self._steps = list(zip(self._frames[:-1], self._frames[1:]))
        tool = chain.tip @ np.array([*robot.tool_point, 1.0])
        self._tool: NDArray[np.float64] = tool[:3].copy()

        shapes = [(body, shape) for body, link in enumerate(chain.links) for shape in link.shapes]
        self._shapes = tuple(shape for _, shape in shapes)
        self._shape_body = np.array([body for body, _ in shapes], dtype=np.intp)
        self._shape_pose: NDArray[np.float64] = np.array([s.pose for s in self._shapes]).reshape(-1, 4, 4)
        # Homogeneous columns: a box's centre (x, y, z, 1) and half-extents (hx, hy, hz, 0) in its shape's frame.
        centres = [(*s.center, 1.0) for s in self._shapes]
        self._center: NDArray[np.float64] = np.array(centres, dtype=np.float64).reshape(-1, 4, 1)
        self._half: NDArray[np.float64] = np.array([(*s.half, 0.0) for s in self._shapes]).reshape(-1, 4, 1)
        self._centred = not self._center[:, :3].any()  # primitives: the box is centred on the shape's origin
        self._objects = [fcl.CollisionObject(s.geometry, fcl.Transform()) for s in self._shapes]
        self._request = fcl.CollisionRequest()

        # Self-collision candidates: shapes of bodies that are not neighbours and not allowed to touch.
        body_of = {name: chain.frames[name][0] for name in chain.frames}
        allowed = {
            frozenset((body_of[a], body_of[b])) for a, b in robot.allowed_contacts if a in body_of and b in body_of
        }
        pairs = [
            (i, j)
            for i in range(len(shapes))
            for j in range(i + 1, len(shapes))
            if abs(shapes[i][0] - shapes[j][0]) > 1 and frozenset((shapes[i][0], shapes[j][0])) not in allowed
        ]
        self.self_pairs: tuple[tuple[int, int], ...] = tuple(pairs) if robot.self_collision else ()
        self.self_collides_possible = bool(self.self_pairs)
        self._pa = np.array([i for i, _ in self.self_pairs], dtype=np.intp)
        self._pb = np.array([j for _, j in self.self_pairs], dtype=np.intp)
        # `collides` tests every box pair in one comparison: shape s against scene piece p (rows of the
        # scene's boxes, appended after the shapes' own), then the self pairs.
        self._scene: Scene | None = None
        self._test_a, self._test_b, self._n_scene_tests = self._pa, self._pb, 0
        self._scene_high = np.zeros((0, 6))

    # -- kinematics -----------------------------------------------------------------------------------

    def link_transforms(self, qs: ArrayLike) -> NDArray[np.float64]:
        """(n, links, 4, 4): every body's frame in the world, body 0 the base (see `Chain.links`)."""
        qs = np.asarray(qs, dtype=np.float64).reshape(-1, self.dof)
        if self._all_turn:
            f, g = np.sin(qs), np.cos(qs)
        else:
            f = np.where(self._turns, np.sin(qs), qs)
            g = np.where(self._turns, np.cos(qs), 0.0)
        motions = self._a + f[..., None, None] * self._b
        motions += g[..., None, None] * self._c
        out = np.empty((len(qs), self.dof + 1, 4, 4))
        out[:, 0] = self.base
        for i in range(self.dof):
            np.matmul(out[:, i], motions[:, i], out=out[:, i + 1])
        return out

    def end_effector(self, qs: ArrayLike) -> NDArray[np.float64]:
        """(n, 3): the tool point of the tip link, in world coordinates."""
        last = self.link_transforms(qs)[:, -1]
        ee: NDArray[np.float64] = last[:, :3, :3] @ self._tool + last[:, :3, 3]
        return ee

    def shape_transforms(self, qs: ArrayLike) -> NDArray[np.float64]:
        """(n, shapes, 4, 4): every collision shape's frame in the world, shapes in `chain.links` order."""
        placed: NDArray[np.float64] = self.link_transforms(qs)[:, self._shape_body] @ self._shape_pose
        return placed

    def _placed_one(self, q: NDArray[np.float64]) -> NDArray[np.float64]:
        """`shape_transforms` of one configuration, with as few numpy calls as it takes."""
        coef = self._coef
        if self._all_turn:
            np.sin(q, out=coef[:, 0, 1])
            np.cos(q, out=coef[:, 0, 2])
        else:
            coef[:, 0, 1] = np.where(self._turns, np.sin(q), q)
            coef[:, 0, 2] = np.where(self._turns, np.cos(q), 0.0)
        motions = np.matmul(coef, self._abc).reshape(-1, 4, 4)
        # ndarray.dot and take: for arrays this small their overhead is half matmul's and indexing's.
        for (before, after), motion in zip(self._steps, motions):
            before.dot(motion, out=after)
        placed: NDArray[np.float64] = np.matmul(self._frames.take(self._shape_body, axis=0), self._shape_pose)
        return placed

    def meshes_at(self, q: ArrayLike) -> list[trimesh.Trimesh]:
        """The collision shapes at `q` as world-placed meshes (for drawing)."""
        placed = self.shape_transforms(q)[0]
        out = []
        for shape, matrix in zip(self._shapes, placed):
            mesh = shape.mesh.copy()
            mesh.apply_transform(matrix)
            out.append(mesh)
        return out

    def _boxes(self, placed: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """World boxes of shapes at `placed` (..., shapes, 4, 4), as rows (lo, −hi) and (hi, −lo): a
        box of half-extents h turned by R spans |R| h about its centre."""
        lead = placed.shape[:-2]
        centre = placed[..., :, 3] if self._centred else (placed @ self._center).reshape(*lead, 4)
        signed = centre.dot(_PLUS_MINUS)
        half = (np.abs(placed) @ self._half).reshape(*lead, 4).dot(_TWICE)
        return signed - half, signed + half

    # -- collision ------------------------------------------------------------------------------------

    def _scene_boxes(self, scene: Scene) -> NDArray[np.float64]:
        """The scene's boxes as (hi, −lo) rows; on a new scene, also the box tests `collides` makes."""
        if scene is not self._scene:
            self._scene = scene
            self._scene_high = np.hstack([scene.box_hi, -scene.box_lo]).reshape(-1, 6)
            shapes, pieces = len(self._shapes), len(self._scene_high)
            if scene.is_empty:
                pieces = 0
            grid_s, grid_p = np.divmod(np.arange(shapes * pieces, dtype=np.intp), max(pieces, 1))
            self._test_a = np.concatenate([grid_s, self._pa])
            self._test_b = np.concatenate([shapes + grid_p, self._pb])
            self._n_scene_tests = shapes * pieces
        return self._scene_high

    def collides(self, scene: Scene, q: NDArray[np.float64]) -> bool:
        placed = self._placed_one(np.asarray(q, dtype=np.float64))
        low, high = self._boxes(placed)
        boxes = np.concatenate([high, self._scene_boxes(scene)])
        hits = np.flatnonzero((low.take(self._test_a, axis=0) <= boxes.take(self._test_b, axis=0)).all(axis=1))
        return self._exact(scene, placed, low, hits.tolist())

    def collides_many(self, scene: Scene, qs: NDArray[np.float64]) -> NDArray[np.bool_]:
        """`collides` for every row of `qs`: kinematics and box tests batched, FCL only where boxes meet."""
        qs = np.asarray(qs, dtype=np.float64).reshape(-1, self.dof)
        out = np.zeros(len(qs), dtype=bool)
        scene_high = self._scene_boxes(scene)
        for start in range(0, len(qs), _CHUNK):
            placed = self.shape_transforms(qs[start : start + _CHUNK])
            low, high = self._boxes(placed)
            # The same tests, in the same order, as `collides` makes; broadcasting beats `take` at this size.
            near = (low[:, :, None] <= scene_high).all(axis=3).reshape(len(low), -1)[:, : self._n_scene_tests]
            pairs = (low[:, self._pa] <= high[:, self._pb]).all(axis=2)
            meet = np.concatenate([near, pairs], axis=1)
            for i in np.flatnonzero(meet.any(axis=1)).tolist():
                out[start + i] = self._exact(scene, placed[i], low[i], np.flatnonzero(meet[i]).tolist())
        return out

    def _exact(self, scene: Scene, placed: NDArray[np.float64], low: NDArray[np.float64], hits: list[int]) -> bool:
        """FCL on the box tests that met (indices into the tests of `_scene_boxes`)."""
        moved = [False] * len(self._objects)
        tested = -1
        n_scene = self._n_scene_tests
        # Scene tests come first (usually the cheapest way out), shape by shape; then the self pairs.
        for k in hits:
            if k < n_scene:
                s = int(self._test_a[k])
                if s != tested:
                    tested = s
                    if self._scene_collides(scene, s, placed, low[s], moved):
                        return True
            elif self._pair_collides(self._test_a[k], self._test_b[k], placed, moved):
                return True
        return False

    def self_collides(self, q: ArrayLike) -> list[tuple[str, str]]:
        """The URDF link pairs that touch each other at `q` (for choosing a spec's allowed_contacts)."""
        placed = self.shape_transforms(q)[0]
        low, high = self._boxes(placed)
        moved = [False] * len(self._objects)
        found: list[tuple[str, str]] = []
        for a, b in self.self_pairs:
            if np.all(low[a] <= high[b]) and self._pair_collides(a, b, placed, moved):
                pair = (self._shapes[a].link, self._shapes[b].link)
                if pair not in found:
                    found.append(pair)
        return found

    def sweep_collides(self, scene: Scene, a: NDArray[np.float64], b: NDArray[np.float64]) -> bool | None:
        return None

    def _move(self, s: int, placed: NDArray[np.float64], moved: list[bool]) -> None:
        # Setting an FCL transform costs about as much as a collision query: only for shapes tested.
        if not moved[s]:
            self._objects[s].setTransform(fcl.Transform(placed[s, :3, :3], placed[s, :3, 3]))
            moved[s] = True

    def _scene_collides(
        self, scene: Scene, s: int, placed: NDArray[np.float64], low: NDArray[np.float64], moved: list[bool]
    ) -> bool:
        self._move(s, placed, moved)
        x0, y0, z0, x1, y1, z1 = low.tolist()
        return scene.collides(self._objects[s], (x0, y0, z0), (-x1, -y1, -z1))

    def _pair_collides(self, a: int, b: int, placed: NDArray[np.float64], moved: list[bool]) -> bool:
        self._move(a, placed, moved)
        self._move(b, placed, moved)
        return bool(fcl.collide(self._objects[a], self._objects[b], self._request, fcl.CollisionResult()))
