"""A URDF as the spec carries it, parsed into one kinematic chain with its collision shapes.

A URDF is a tree; the planner needs one chain through it, from `base_link` to `tip_link`. Links joined by
fixed joints move together, so they are folded into one rigid *body*: body 0 is `base_link` (it never
moves), body i (i ≥ 1) the child of the chain's i-th actuated joint. Links that hang off the chain (a
gripper's fingers, a camera) are folded into the body they hang from, their own joints held at rest
(0, or the limit nearest 0), so their geometry still collides. Ancestors and siblings of `base_link` are
not part of the robot. Only `<collision>` elements count; `<visual>` ones are ignored.

The spec validates a URDF with this parser; `oraclenet.robots.serial_arm` moves the chain.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import fcl
import numpy as np
import trimesh
from lxml import etree
from numpy.typing import ArrayLike, NDArray
from yourdfpy import URDF

from oraclenet.geometry.mesh import MESH_FILE_TYPES, MeshError, fcl_geometry, mesh_from_base64

__all__ = ["Chain", "ChainJoint", "ChainLink", "CollisionShape", "parse_chain"]

JointType = Literal["revolute", "continuous", "prismatic"]
_ACTUATED = ("revolute", "continuous", "prismatic")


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


def parse_chain(
    urdf: str,
    meshes: Mapping[str, str],
    base_link: str | None = None,
    tip_link: str | None = None,
    allowed_contacts: Sequence[tuple[str, str]] = (),
) -> Chain:
    """The chain of a URDF (its XML, and its mesh files' bytes in base64 keyed by the name the URDF gives
    them) from `base_link` to `tip_link`, or ValueError saying what is wrong with it.

    Parsing (and loading meshes) is cached on the URDF's text, meshes and end links, since spec
    validation, `dof` and every model ask for the same chain again."""
    chain = _parse_cached(urdf, tuple(sorted(meshes.items())), base_link, tip_link)
    for pair in allowed_contacts:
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
    fcl_geometry_: fcl.CollisionGeometry
    if geometry.box is not None:
        size = _finite(geometry.box.size, f"{what}: box size").reshape(-1)
        if size.shape != (3,) or not np.all(size > 0):
            raise ValueError(f"{what}: a box needs 3 positive sizes")
        mesh = trimesh.creation.box(extents=size)
        fcl_geometry_ = fcl.Box(*size.tolist())
        half = size / 2
    elif geometry.cylinder is not None:
        r = _positive(geometry.cylinder.radius, f"{what}: cylinder radius")
        length = _positive(geometry.cylinder.length, f"{what}: cylinder length")
        # Coarse meshes: they are only drawn, FCL checks the exact primitive.
        mesh = trimesh.creation.cylinder(radius=r, height=length, sections=16)
        fcl_geometry_ = fcl.Cylinder(r, length)
        half = np.array([r, r, length / 2])
    elif geometry.sphere is not None:
        r = _positive(geometry.sphere.radius, f"{what}: sphere radius")
        mesh = trimesh.creation.icosphere(subdivisions=1, radius=r)
        fcl_geometry_ = fcl.Sphere(r)
        half = np.full(3, r)
    elif geometry.mesh is not None:
        mesh = _load_mesh(geometry.mesh.filename, geometry.mesh.scale, meshes, what)
        fcl_geometry_ = fcl_geometry(mesh)
        lo, hi = np.asarray(mesh.bounds, dtype=np.float64)
        center, half = (lo + hi) / 2, (hi - lo) / 2
    else:
        raise ValueError(f"{what} has no geometry")
    return CollisionShape(link, local, mesh, fcl_geometry_, center, half)


def _load_mesh(filename: str | None, scale: Any, meshes: dict[str, str], what: str) -> trimesh.Trimesh:
    if not filename:
        raise ValueError(f"{what}: <mesh> needs a filename")
    if filename not in meshes:
        raise ValueError(f"{what}: mesh {filename!r} is not given in robot.meshes")
    file_type = filename.rsplit(".", 1)[-1].lower() if "." in filename else ""
    if file_type not in MESH_FILE_TYPES:
        raise ValueError(f"{what}: mesh {filename!r} has no readable type (one of {', '.join(MESH_FILE_TYPES)})")
    try:
        loaded = mesh_from_base64(meshes[filename], file_type, f"{what}: mesh {filename!r}")
    except MeshError as e:
        raise ValueError(str(e)) from e
    if scale is not None:
        factors = _finite(scale, f"{what}: mesh scale")
        if not np.all(factors != 0):
            raise ValueError(f"{what}: mesh scale must not be 0")
        loaded.apply_scale(factors if factors.ndim else float(factors))  # type: ignore[no-untyped-call]
    return loaded
