"""pyrobosim worlds as actgraph scenes (``pip install ./bindings/python[pyrobosim]``).

``scene_from_world(world)`` takes a pyrobosim ``World`` (loaded with
pyrobosim's own ``WorldYamlLoader``) and returns an ``actgraph.Scene``:

* rooms and hallways give the free space; everything else inside the
  scene's bounds (the walls) becomes plain obstacles;
* a closed hallway's door becomes an object labelled ``door`` (its closed
  polygon), which the generated knowledge's ``open_door`` action removes;
  open doors are listed in ``meta.doors`` only (they block nothing);
* locations (tables, desks, counters) become objects labelled by their
  category, with their polygons;
* pyrobosim objects become objects labelled ``item`` (category in
  ``meta.items``), ``on`` their location;
* the robot's radius becomes a disc footprint, its pose the start;
* nav poses are named goals: ``nav_poses(world)``; ``scene_from_world(world,
  start=..., goal=...)`` takes names or ``(x, y)``.

``clearance`` chooses the clearance rule (``docs/python.md``):

* ``"disc"`` (default): the exact rule for a disc, the robot keeps its radius
  from walls and locations (corners are passed on an arc of radius r);
* ``"pyrobosim"``: pyrobosim's own configuration space: its inflated
  polygons (``world.total_internal_polygon``, mitre joins, up to r*sqrt(2)
  at corners) are the obstacles, and the footprint is a disc of
  ``POINT_RADIUS``, so every path also passes pyrobosim's
  ``is_path_collision_free``.
"""

from __future__ import annotations

import math
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

from . import Scene

__all__ = [
    "POINT_RADIUS",
    "ExactShortestPaths",
    "configuration_space",
    "exact_shortest_path",
    "free_space",
    "knowledge",
    "nav_poses",
    "scene_dict_from_world",
    "scene_from_world",
]

#: The footprint radius (m) in the ``"pyrobosim"`` clearance mode: the
#: inflated polygons already hold the robot's radius, this keeps a numerical
#: margin of 1 mm from them.
POINT_RADIUS = 0.001

_Goal = Union[str, Tuple[float, float], Sequence[float]]


def _shapely():
    try:
        import shapely
        from shapely.geometry import LineString, MultiPolygon, Polygon, box
        from shapely.ops import split, unary_union
    except ImportError as e:  # pragma: no cover - shapely comes with pyrobosim
        raise ImportError("actgraph.pyrobosim needs shapely: pip install ./bindings/python[pyrobosim]") from e
    return shapely, LineString, MultiPolygon, Polygon, box, split, unary_union


def nav_poses(world: Any) -> Dict[str, Tuple[float, float, float]]:
    """The world's nav poses by name: ``ROOM`` (or ``ROOM_2`` for a second
    one), ``SPAWN`` for object spawns of locations (``table0_tabletop``),
    each ``(x, y, yaw)``."""
    out: Dict[str, Tuple[float, float, float]] = {}

    def add(name: str, poses: Sequence[Any]) -> None:
        for i, p in enumerate(poses):
            key = name if i == 0 else f"{name}_{i + 1}"
            out[key] = (float(p.x), float(p.y), float(p.get_yaw()))

    for r in world.rooms:
        add(r.name, r.nav_poses)
    for loc in world.locations:
        for s in loc.children:
            add(s.name, s.nav_poses)
    return out


def free_space(world: Any, clearance: str = "disc") -> Any:
    """The free space as a shapely geometry: rooms and hallways (``"disc"``),
    or pyrobosim's configuration space for its robot (``"pyrobosim"``,
    locations not cut out: they are objects of the scene)."""
    _, _, _, _, _, _, unary_union = _shapely()
    if clearance == "disc":
        return unary_union([r.polygon for r in world.rooms] + [h.polygon for h in world.hallways])
    if clearance == "pyrobosim":
        # pyrobosim's configuration space with the locations put back (they
        # become objects with their inflated polygons) and closed hallways
        # put back (their doors become objects)
        parts = [world.total_internal_polygon]
        parts += [loc.collision_polygon for loc in world.locations]
        parts += [h.internal_collision_polygon for h in world.hallways if not h.is_open]
        return unary_union(parts)
    raise ValueError(f"clearance {clearance!r}: not one of 'disc', 'pyrobosim'")


def _without_holes(geom: Any) -> List[Any]:
    """Polygons without holes covering ``geom``: a polygon with holes is
    split by a vertical line through its first hole, again and again."""
    _, LineString, _, Polygon, _, split, _ = _shapely()
    todo = [g for g in getattr(geom, "geoms", [geom]) if not g.is_empty and g.area > 1e-12]
    out = []
    while todo:
        p = todo.pop()
        if p.geom_type != "Polygon":
            todo.extend(g for g in getattr(p, "geoms", []) if g.geom_type == "Polygon" and g.area > 1e-12)
            continue
        if not p.interiors:
            out.append(p)
            continue
        hole = Polygon(p.interiors[0])
        x = hole.representative_point().x
        ymin, ymax = p.bounds[1] - 1.0, p.bounds[3] + 1.0
        pieces = split(p, LineString([(x, ymin), (x, ymax)]))
        todo.extend(g for g in pieces.geoms if g.area > 1e-12)
    return out


def _ring(poly: Any, origin: Tuple[float, float] = (0.0, 0.0)) -> List[List[float]]:
    """A polygon's outer ring, counter-clockwise, closing point dropped."""
    shapely = _shapely()[0]
    poly = shapely.geometry.polygon.orient(poly, 1.0)
    pts = list(poly.exterior.coords)[:-1]
    return [[round(x - origin[0], 9), round(y - origin[1], 9)] for x, y in pts]


def knowledge(location_categories: Sequence[str]) -> Dict[str, Any]:
    """The Chapter 3 knowledge of a pyrobosim world: pick an item from a
    location of each category, place it on one, open a door. The built-in
    ``pick_up`` and ``place`` plugins execute them (``open_door`` with
    ``place``'s poses: no veto, the record's placement)."""
    actions: List[Dict[str, Any]] = [
        {"label": "movement", "kind": "movement", "description": "move the base; cost per metre", "cost": 1.0}
    ]
    for c in sorted(set(location_categories)):
        actions.append({
            "label": f"pick_up_from_{c}", "plugin": "pick_up",
            "description": f"pick up an item from a {c}",
            "roles": [{"name": "hand", "label": "manipulator", "at": "robot"},
                      {"name": "item", "label": "item", "at": "environment"},
                      {"name": "surface", "label": c, "at": "environment"}],
            "target": "item",
            "precondition": [["hand", "free", "hand"], ["item", "on", "surface"]],
            "effect": {"relations": [["item", "held", "hand"]], "at": {"item": "robot"}},
            "appropriate_distance": 0.5, "action_positions": 8, "cost": 0.3,
        })
        actions.append({
            "label": f"place_on_{c}", "plugin": "place",
            "description": f"place the held item on a {c}",
            "roles": [{"name": "hand", "label": "manipulator", "at": "robot"},
                      {"name": "item", "label": "item", "at": "robot"},
                      {"name": "surface", "label": c, "at": "environment"}],
            "target": "surface",
            "precondition": [["item", "held", "hand"]],
            "effect": {"relations": [["item", "on", "surface"], ["hand", "free", "hand"]], "at": {"item": "environment"}},
            "appropriate_distance": 0.5, "action_positions": 8, "cost": 0.3,
        })
    actions.append({
        "label": "open_door", "plugin": "place",
        "description": "open a closed hallway door (it no longer blocks the hallway)",
        "roles": [{"name": "hand", "label": "manipulator", "at": "robot"},
                  {"name": "door", "label": "door", "at": "environment"}],
        "target": "door",
        "effect": {"delete": ["door"]},
        "appropriate_distance": 0.3, "action_positions": 8, "cost": 0.5,
    })
    return {"format": "wdag", "description": "pyrobosim world (actgraph.pyrobosim.knowledge)", "actions": actions}


def _point(world: Any, g: Optional[_Goal], poses: Dict[str, Tuple[float, float, float]], what: str) -> Optional[Tuple[float, float, float]]:
    if g is None:
        return None
    if isinstance(g, str):
        if g not in poses:
            raise KeyError(f"{what} {g!r}: no nav pose of that name (known: {', '.join(sorted(poses))})")
        return poses[g]
    v = [float(x) for x in g]
    if len(v) == 2:
        v.append(0.0)
    if len(v) != 3 or not all(math.isfinite(x) for x in v):
        raise ValueError(f"{what}: expected a nav pose name, (x, y) or (x, y, yaw), got {g!r}")
    return (v[0], v[1], v[2])


def scene_dict_from_world(
    world: Any,
    *,
    clearance: str = "disc",
    start: Optional[_Goal] = None,
    goal: Optional[_Goal] = None,
    relations: Optional[Sequence[Sequence[str]]] = None,
    name: Optional[str] = None,
) -> Dict[str, Any]:
    """The scene as a dict of the scene format (see ``scene_from_world``)."""
    shapely, _, _, Polygon, box, _, unary_union = _shapely()
    robot = world.robots[0] if world.robots else None
    radius = float(robot.radius) if robot is not None else 0.1
    poses = nav_poses(world)
    free = free_space(world, clearance)
    pyro = clearance == "pyrobosim"
    xmin, ymin, xmax, ymax = free.bounds
    pad = 0.5
    bounds = box(xmin - pad, ymin - pad, xmax + pad, ymax + pad)
    walls = _without_holes(bounds.difference(free))
    scene: Dict[str, Any] = {
        "name": name or f"pyrobosim-{world.name}" + ("-pyrobosim-clearance" if pyro else ""),
        "meta": {
            "source": f"pyrobosim world {world.name!r} ({getattr(world, 'source_yaml_file', None) or 'in memory'})",
            "clearance": clearance,
            "robot_radius": radius,
            "nav_poses": {k: list(v) for k, v in poses.items()},
            "doors": {},
            "items": {},
        },
        "bounds": {"min": [xmin - pad, ymin - pad], "max": [xmax + pad, ymax + pad]},
        "obstacles": [{"polygon": _ring(p)} for p in walls],
        "objects": [],
        "relations": [],
    }
    objects = scene["objects"]
    for h in world.hallways:
        scene["meta"]["doors"][h.name] = "open" if h.is_open else "closed"
        if not h.is_open:
            door = h.internal_collision_polygon if pyro else h.closed_polygon
            door = door if door.geom_type == "Polygon" else max(door.geoms, key=lambda g: g.area)
            c = door.centroid
            objects.append({"id": h.name, "label": "door", "pose": [c.x, c.y, 0.0],
                            "shape": {"polygon": _ring(door, (c.x, c.y))}})
    categories = []
    for loc in world.locations:
        poly = loc.collision_polygon if pyro else loc.polygon
        poly = poly if poly.geom_type == "Polygon" else max(poly.geoms, key=lambda g: g.area)
        c = poly.centroid
        categories.append(loc.category)
        objects.append({"id": loc.name, "label": loc.category, "pose": [c.x, c.y, 0.0],
                        "shape": {"polygon": _ring(poly, (c.x, c.y))}})
    for o in world.objects:
        parent = o.parent.parent if o.parent is not None and o.parent.parent is not None else o.parent
        r = max(0.01, math.sqrt(o.polygon.area / math.pi))
        objects.append({"id": o.name, "label": "item", "pose": [float(o.pose.x), float(o.pose.y), float(o.pose.get_yaw())],
                        "shape": {"circle": r}})
        scene["meta"]["items"][o.name] = o.category
        if parent is not None:
            scene["relations"].append([o.name, "on", parent.name])
    s = _point(world, start, poses, "start")
    if s is None and robot is not None:
        p = robot.get_pose()
        s = (float(p.x), float(p.y), float(p.get_yaw()))
    if s is None:
        s = next(iter(poses.values()))
    scene["robot"] = {
        "name": robot.name if robot is not None else "robot",
        "pose": list(s),
        "footprint": {"circle": POINT_RADIUS if pyro else radius},
        "subsystems": ["mobile_base", "manipulator"],
        "holding": None,
    }
    scene["knowledge"] = knowledge(categories)
    g = _point(world, goal, poses, "goal")
    task_goal: Dict[str, Any] = {}
    if g is not None:
        task_goal["position"] = [g[0], g[1]]
    if relations:
        task_goal["relations"] = [list(r) for r in relations]
    scene["task"] = {"goal": task_goal}
    return scene


def scene_from_world(
    world: Any,
    *,
    clearance: str = "disc",
    start: Optional[_Goal] = None,
    goal: Optional[_Goal] = None,
    relations: Optional[Sequence[Sequence[str]]] = None,
    name: Optional[str] = None,
) -> Scene:
    """An ``actgraph.Scene`` of a pyrobosim world.

    Args:
        world: a pyrobosim ``World``.
        clearance: ``"disc"`` (exact for a disc) or ``"pyrobosim"`` (its
            inflated polygons; paths pass its ``is_path_collision_free``).
        start: a nav pose name, ``(x, y)`` or ``(x, y, yaw)``; default the robot's pose.
        goal: the goal position, likewise (optional).
        relations: goal relations, e.g. ``[["apple0", "on", "table0"]]``.
        name: the scene's name.
    """
    d = scene_dict_from_world(world, clearance=clearance, start=start, goal=goal, relations=relations, name=name)
    src = getattr(world, "source_yaml_file", None) or f"<pyrobosim world {world.name}>"
    return Scene.from_dict(d, path=str(src))


def configuration_space(world: Any, clearance: str = "disc", quad_segs: int = 16) -> Any:
    """Where the robot's centre may be, as a shapely geometry: for
    ``"disc"`` the free space eroded by the robot's radius (round joins,
    ``quad_segs`` segments a quarter circle) without the locations grown by
    it; for ``"pyrobosim"`` pyrobosim's own ``world.total_internal_polygon``."""
    _, _, _, _, _, _, unary_union = _shapely()
    if clearance == "pyrobosim":
        return world.total_internal_polygon
    if clearance != "disc":
        raise ValueError(f"clearance {clearance!r}: not one of 'disc', 'pyrobosim'")
    r = float(world.robots[0].radius)
    free = free_space(world, "disc").buffer(-r, quad_segs=quad_segs)
    locs = unary_union([loc.polygon.buffer(r, quad_segs=quad_segs) for loc in world.locations])
    closed = [h.closed_polygon.buffer(r, quad_segs=quad_segs) for h in world.hallways if not h.is_open]
    return free.difference(unary_union([locs] + closed))


class ExactShortestPaths:
    """Exact shortest paths inside a configuration space (a shapely polygon
    or multipolygon) by a visibility graph (extremitypathfinder), prepared
    once per connected part and queried for many pairs."""

    def __init__(self, cspace: Any) -> None:
        from shapely.geometry.polygon import orient

        self._parts = [orient(p, 1.0) for p in getattr(cspace, "geoms", [cspace]) if p.area > 0]
        self._envs: Dict[int, Any] = {}

    def _env(self, i: int) -> Any:
        if i not in self._envs:
            from extremitypathfinder import PolygonEnvironment

            part = self._parts[i]
            env = PolygonEnvironment()
            env.store(list(part.exterior.coords)[:-1], [list(h.coords)[:-1] for h in part.interiors], validate=False)
            env.prepare()
            self._envs[i] = env
        return self._envs[i]

    def query(self, start: Sequence[float], goal: Sequence[float]) -> Optional[Tuple[List[Tuple[float, float]], float]]:
        """The shortest path and its length, or None when not connected."""
        from shapely.geometry import Point

        a, b = Point(start[0], start[1]), Point(goal[0], goal[1])
        i = next((k for k, p in enumerate(self._parts) if p.buffer(1e-9).covers(a)), None)
        if i is None or not self._parts[i].buffer(1e-9).covers(b):
            return None
        path, length = self._env(i).find_shortest_path((start[0], start[1]), (goal[0], goal[1]))
        if not path:
            return None
        return [tuple(p) for p in path], float(length)


def exact_shortest_path(cspace: Any, start: Sequence[float], goal: Sequence[float]) -> Optional[Tuple[List[Tuple[float, float]], float]]:
    """The shortest path from ``start`` to ``goal`` inside ``cspace`` (see
    ``ExactShortestPaths``), or None when they are not connected."""
    return ExactShortestPaths(cspace).query(start, goal)
