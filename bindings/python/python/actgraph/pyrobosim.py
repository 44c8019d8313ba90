"""pyrobosim worlds as actgraph scenes (``pip install ./bindings/python[pyrobosim]``).

``scene_from_world(world)`` takes a pyrobosim ``World`` (loaded with
pyrobosim's own ``WorldYamlLoader``) and returns an ``actgraph.Scene``:

* rooms and hallways give the free space; everything else inside the
  scene's bounds (the walls) becomes plain obstacles;
* every hallway becomes an object labelled ``door`` (its closed polygon)
  with the states ``open`` (blocks nothing), ``closed`` and ``locked``
  (block the hallway) and ``locked_open``, starting in pyrobosim's; its
  nav poses are its ``execution_poses``. The generated knowledge opens and
  closes it (``open_door``, ``close_door``); a locked one stays as it is
  (pyrobosim has no unlock);
* locations (tables, desks, counters) become objects labelled by their
  category, with their polygons; a location that opens and closes (it
  starts closed or locked, or its category is in ``containers=``) is a
  container with the same states, whose closed and locked states hide
  what is in it;
* each object spawn (``table0_tabletop``) becomes an object labelled
  ``spawn``, ``part_of`` its location (``in`` a container), with its nav
  poses as ``execution_poses``: pyrobosim picks and places from there;
* pyrobosim objects become objects labelled ``item`` (category in
  ``meta.items``), ``on`` (or ``in``) their spawn and ``at`` its location;
* ``task=`` states a goal in pyrobosim's terms (objects to locations or
  spawns, hallways and containers ``closed`` or ``open``);
  ``task_plan(world, plan)`` turns a plan into a pyrobosim ``TaskPlan``
  that ``robot.execute_plan`` runs;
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
    "task_plan",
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
        # pyrobosim's configuration space with every hallway open (each
        # door is an object: its inflated closed polygon) and the locations
        # put back (they become objects with their inflated polygons)
        parts = [e.internal_collision_polygon for e in list(world.rooms) + list(world.hallways)]
        parts += [loc.collision_polygon for loc in world.locations]
        return unary_union(parts)
    raise ValueError(f"clearance {clearance!r}: not one of 'disc', 'pyrobosim'")


def _without_holes(geom: Any) -> List[Any]:
    """Polygons without holes covering ``geom``: a polygon with holes is
    split by a vertical line through its first hole, again and again."""
    shapely, LineString, _, Polygon, _, split, _ = _shapely()
    todo = [g for g in getattr(geom, "geoms", [geom]) if not g.is_empty and g.area > 1e-12]
    out = []
    while todo:
        p = todo.pop()
        if not p.is_valid:
            # a pinched piece (two rings touching in a point) becomes valid parts
            p = shapely.make_valid(p)
        if p.geom_type != "Polygon":
            todo.extend(g for g in getattr(p, "geoms", []) if g.geom_type == "Polygon" and g.area > 1e-12)
            continue
        if not p.interiors:
            # on a 0.1 um grid, where the scene's rounding to 1e-9 moves no
            # vertex across an edge; a piece that snapping pinches is split
            snapped = shapely.set_precision(p, 1e-7)
            if snapped.geom_type == "Polygon" and snapped.is_valid and not snapped.interiors:
                out.append(snapped)
            elif not snapped.is_empty:
                todo.extend(g for g in getattr(shapely.make_valid(snapped), "geoms", [snapped]) if g.area > 1e-12)
            continue
        hole = Polygon(p.interiors[0])
        x = hole.representative_point().x
        ymin, ymax = p.bounds[1] - 1.0, p.bounds[3] + 1.0
        pieces = split(p, LineString([(x, ymin), (x, ymax)]))
        todo.extend(g for g in pieces.geoms if g.area > 1e-12)
    return out


def _ring(poly: Any, origin: Tuple[float, float] = (0.0, 0.0)) -> List[List[float]]:
    """A polygon's outer ring, counter-clockwise, closing point and repeated points dropped."""
    shapely = _shapely()[0]
    poly = shapely.geometry.polygon.orient(poly, 1.0)
    pts = list(poly.exterior.coords)[:-1]
    ring = [[round(x - origin[0], 9), round(y - origin[1], 9)] for x, y in pts]
    # points that rounding made equal to their neighbour are one point
    out = [p for i, p in enumerate(ring) if p != ring[i - 1]]
    return out or ring


#: The states of a hallway's door: open blocks nothing, closed and locked
#: block the hallway with the door's polygon; ``locked_open`` is an open
#: hallway pyrobosim has locked (it cannot be closed).
DOOR_STATES = {"open": {"obstacle": False}, "closed": {}, "locked": {}, "locked_open": {"obstacle": False}}
#: The states of a container location (a fridge, a pantry): its polygon
#: blocks in every state; closed and locked hide what is in it.
CONTAINER_STATES = {"open": {"hides_contents": False}, "closed": {}, "locked": {},
                    "locked_open": {"hides_contents": False}}

#: The appropriate distance of the generated actions when no nav pose
#: gives a larger one (m).
DEFAULT_REACH = 0.5

#: Costs of the generated knowledge (movement is 1 per metre).
PICK_PLACE_COST = 0.3
OPEN_CLOSE_COST = 0.5


def _state_of(entity: Any) -> str:
    if entity.is_locked:
        return "locked_open" if entity.is_open else "locked"
    return "open" if entity.is_open else "closed"


def _hand() -> Dict[str, str]:
    return {"name": "hand", "label": "manipulator", "at": "robot"}


def knowledge(location_categories: Sequence[str], container_categories: Sequence[str] = (),
              reach: float = DEFAULT_REACH) -> Dict[str, Any]:
    """The Chapter 3 knowledge of a pyrobosim world, in pyrobosim's terms.

    Items rest on (or in) an object spawn (label ``spawn``), which is
    ``part_of`` (or, for a container, ``in``) its location; an item also
    carries ``at LOCATION``, so a goal may name a location or a spawn.

    * ``pick`` / ``place`` at a spawn of a plain location;
    * ``take_out`` / ``put_in`` at a spawn of a container of each category
      in ``container_categories``, which must be ``open``;
    * ``open_CATEGORY`` / ``close_CATEGORY`` for those containers and
      ``open_door`` / ``close_door`` for hallways, with a free hand (as
      pyrobosim requires), from ``closed`` to ``open`` and back; a locked
      one has no action (pyrobosim has no unlock).

    Execution positions are the nav poses pyrobosim acts from: the
    scene's objects carry them as ``execution_poses``; ``reach`` is every
    action's ``appropriate_distance`` (metres from the target's outline;
    ``scene_dict_from_world`` passes the farthest nav pose's).
    """
    containers = sorted(set(container_categories))
    actions: List[Dict[str, Any]] = [
        {"label": "movement", "kind": "movement", "description": "move the base; cost per metre", "cost": 1.0}
    ]
    for c in sorted(set(location_categories) - set(containers)):
        actions += _pick_and_place(c, "location", "on", "part_of", f"pick_from_{c}", f"place_on_{c}",
                                   f"pick up an item from a {c}", f"place the held item on a {c}", None, reach)
    for c in containers:
        actions += _pick_and_place(c, "container", "in", "in", f"take_out_of_{c}", f"put_in_{c}",
                                   f"take an item out of an open {c}", f"put the held item into an open {c}",
                                   {"container": ["open", "locked_open"]}, reach)
    for c, label in [(c, c) for c in containers] + [("door", "door")]:
        what = "hallway door" if c == "door" else c
        for verb, plugin, before, after in [("open", "open", "closed", "open"), ("close", "close", "open", "closed")]:
            actions.append({
                "label": f"{verb}_{c}", "plugin": plugin,
                "description": f"{verb} a {before} {what} (the hand must be free)",
                "roles": [_hand(), {"name": "thing", "label": label, "at": "environment"}], "target": "thing",
                "precondition": [["hand", "free", "hand"]],
                "requires_states": {"thing": before},
                "effect": {"states": {"thing": after}},
                "cost": OPEN_CLOSE_COST, "appropriate_distance": reach,
            })
    return {"format": "wdag", "description": "pyrobosim world (actgraph.pyrobosim.knowledge)", "actions": actions}


def _pick_and_place(category: str, role: str, rests: str, spawn_of: str, pick: str, place: str,
                    pick_text: str, place_text: str, requires: Optional[Dict[str, Any]],
                    reach: float) -> List[Dict[str, Any]]:
    """The pick and the place record at the spawns of one location
    category: an item ``rests`` (``on`` / ``in``) on a spawn that is
    ``spawn_of`` (``part_of`` / ``in``) the location, which plays ``role``
    (``location`` / ``container``) and must be in ``requires``' states."""
    item = lambda at: {"name": "item", "label": "item", "at": at}  # noqa: E731
    spawn = {"name": "spawn", "label": "spawn", "at": "environment"}
    where = {"name": role, "label": category, "at": "environment"}
    kept = ["spawn", spawn_of, role]
    records = [
        {"label": pick, "plugin": "pick_up", "description": pick_text,
         "roles": [_hand(), item("environment"), spawn, where], "target": "spawn",
         "precondition": [["hand", "free", "hand"], ["item", rests, "spawn"], ["item", "at", role], kept],
         "effect": {"relations": [["item", "held", "hand"], kept], "at": {"item": "robot"}}},
        {"label": place, "plugin": "place", "description": place_text,
         "roles": [_hand(), item("robot"), spawn, where], "target": "spawn",
         "precondition": [["item", "held", "hand"], kept],
         "effect": {"relations": [["item", rests, "spawn"], ["item", "at", role], ["hand", "free", "hand"], kept],
                    "at": {"item": "environment"}}},
    ]
    for r in records:
        if requires:
            r["requires_states"] = requires
        r.update({"cost": PICK_PLACE_COST, "appropriate_distance": reach})
    return records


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
    task: Optional[Dict[str, Any]] = None,
    containers: Optional[Sequence[str]] = None,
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
    meta = scene["meta"]
    meta["spawns"] = {}
    meta["containers"] = []
    meta["execution_poses"] = {}

    def largest(poly: Any) -> Any:
        return poly if poly.geom_type == "Polygon" else max(poly.geoms, key=lambda g: g.area)

    def pose_list(ps: Sequence[Any]) -> List[List[float]]:
        return [[float(p.x), float(p.y), float(p.get_yaw())] for p in ps]

    for h in world.hallways:
        meta["doors"][h.name] = _state_of(h)
        door = largest(h.inflated_closed_polygon if pyro else h.closed_polygon)
        c = door.centroid
        objects.append({"id": h.name, "label": "door", "pose": [c.x, c.y, 0.0],
                        "shape": {"polygon": _ring(door, (c.x, c.y))},
                        "states": DOOR_STATES, "state": _state_of(h),
                        "execution_poses": pose_list(h.nav_poses)})
        meta["execution_poses"][h.name] = pose_list(h.nav_poses)
    container_set = set(containers or ())
    categories = []
    container_categories = []
    is_container = {}
    # a category opens and closes when any location of it starts closed:
    # the knowledge is per category, so all of them become containers
    container_set |= {loc.category for loc in world.locations if not loc.is_open}
    for loc in world.locations:
        poly = largest(loc.collision_polygon if pyro else loc.polygon)
        c = poly.centroid
        categories.append(loc.category)
        is_container[loc.name] = loc.category in container_set
        obj = {"id": loc.name, "label": loc.category, "pose": [c.x, c.y, 0.0],
               "shape": {"polygon": _ring(poly, (c.x, c.y))}}
        spawn_poses = [p for sp in loc.children for p in pose_list(sp.nav_poses)]
        if is_container[loc.name]:
            container_categories.append(loc.category)
            meta["containers"].append(loc.name)
            obj.update({"states": CONTAINER_STATES, "state": _state_of(loc), "execution_poses": spawn_poses})
            meta["execution_poses"][loc.name] = spawn_poses
        objects.append(obj)
        for sp in loc.children:
            sp_poly = largest(sp.polygon)
            sc = sp_poly.centroid
            objects.append({"id": sp.name, "label": "spawn", "pose": [sc.x, sc.y, 0.0],
                            "shape": {"polygon": _ring(sp_poly, (sc.x, sc.y))},
                            "execution_poses": pose_list(sp.nav_poses)})
            meta["spawns"][sp.name] = loc.name
            meta["execution_poses"][sp.name] = pose_list(sp.nav_poses)
            scene["relations"].append([sp.name, "in" if is_container[loc.name] else "part_of", loc.name])
    for o in world.objects:
        r = max(0.01, math.sqrt(o.polygon.area / math.pi))
        objects.append({"id": o.name, "label": "item", "pose": [float(o.pose.x), float(o.pose.y), float(o.pose.get_yaw())],
                        "shape": {"circle": r}})
        meta["items"][o.name] = o.category
        spawn = o.parent
        if spawn is not None and spawn.name in meta["spawns"]:
            loc_name = meta["spawns"][spawn.name]
            scene["relations"].append([o.name, "in" if is_container[loc_name] else "on", spawn.name])
            scene["relations"].append([o.name, "at", loc_name])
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
    # the farthest any nav pose is from the outline it acts on
    reach = DEFAULT_REACH
    shape_of = {o["id"]: Polygon([(x + o["pose"][0], y + o["pose"][1]) for x, y in o["shape"]["polygon"]])
                for o in objects if "polygon" in o.get("shape", {})}
    for oid, ps in meta["execution_poses"].items():
        if oid in shape_of:
            for p in ps:
                reach = max(reach, math.ceil(100 * shape_of[oid].exterior.distance(shapely.geometry.Point(p[0], p[1]))) / 100)
    scene["knowledge"] = knowledge(categories, container_categories, reach)
    g = _point(world, goal, poses, "goal")
    task_goal: Dict[str, Any] = {}
    if g is not None:
        task_goal["position"] = [g[0], g[1]]
    goal_relations = [_spawn_relation(list(r), meta) for r in relations or []]
    goal_states: Dict[str, str] = {}
    if task is not None:
        more, goal_states = _task_goal(task, scene)
        goal_relations += more
    if goal_relations:
        task_goal["relations"] = goal_relations
    if goal_states:
        task_goal["states"] = goal_states
    scene["task"] = {"goal": task_goal}
    return scene


def _spawn_relation(r: List[str], meta: Dict[str, Any]) -> List[str]:
    """A goal relation ``[item, on|in, X]`` in the scene's terms: onto a
    spawn as written, onto a location as ``[item, at, location]``."""
    if len(r) == 3 and r[1] in ("on", "in") and r[2] not in meta["spawns"]:
        locations = set(meta["spawns"].values())
        if r[2] in locations:
            return [r[0], "at", r[2]]
    return r


def _task_goal(task: Any, scene: Dict[str, Any]) -> Tuple[List[List[str]], Dict[str, str]]:
    """Goal relations and goal states of a task in pyrobosim's terms:
    ``{"objects": {OBJECT: LOCATION or SPAWN}, "closed": [...], "open": [...]}``."""
    if not isinstance(task, dict):
        raise _scene_error("task", f"expected a dict with 'objects', 'closed', 'open', got {type(task).__name__}")
    unknown = sorted(set(task) - {"objects", "closed", "open"})
    if unknown:
        raise _scene_error(f"task.{unknown[0]}", "unknown key (expected 'objects', 'closed', 'open')")
    meta = scene["meta"]
    spawns = meta["spawns"]
    locations = {v for v in spawns.values()}
    containers = set(meta["containers"])
    relations: List[List[str]] = []
    for obj, target in (task.get("objects") or {}).items():
        if obj not in meta["items"]:
            raise _scene_error(f"task.objects.{obj}", f"no object {obj!r} in the world (objects: {', '.join(sorted(meta['items'])) or 'none'})")
        if target in spawns:
            relations.append([obj, "in" if spawns[target] in containers else "on", target])
        elif target in locations:
            relations.append([obj, "at", target])
        else:
            raise _scene_error(f"task.objects.{obj}", f"no location or object spawn {target!r} (locations: {', '.join(sorted(locations))}; spawns: {', '.join(sorted(spawns))})")
    states: Dict[str, str] = {}
    openable = set(meta["doors"]) | containers
    for want in ("closed", "open"):
        names = task.get(want) or []
        if isinstance(names, str):
            names = [names]
        for n in names:
            if n not in openable:
                raise _scene_error(f"task.{want}", f"{n!r} is no hallway or container location that opens and closes (those: {', '.join(sorted(openable)) or 'none'})")
            if n in states and states[n] != want:
                raise _scene_error(f"task.{want}", f"{n!r} is asked to be both open and closed")
            states[n] = want
    return relations, states


def _scene_error(field: str, message: str) -> Exception:
    from .errors import SceneError

    return SceneError("<pyrobosim world>", field, message)


def scene_from_world(
    world: Any,
    *,
    clearance: str = "disc",
    start: Optional[_Goal] = None,
    goal: Optional[_Goal] = None,
    relations: Optional[Sequence[Sequence[str]]] = None,
    name: Optional[str] = None,
    task: Optional[Dict[str, Any]] = None,
    containers: Optional[Sequence[str]] = None,
) -> Scene:
    """An ``actgraph.Scene`` of a pyrobosim world.

    Args:
        world: a pyrobosim ``World``.
        clearance: ``"disc"`` (exact for a disc) or ``"pyrobosim"`` (its
            inflated polygons; paths pass its ``is_path_collision_free``).
        start: a nav pose name, ``(x, y)`` or ``(x, y, yaw)``; default the robot's pose.
        goal: the goal position, likewise (optional).
        relations: goal relations in the scene's terms, e.g. ``[["apple0",
            "on", "table0_tabletop"]]`` (a location instead of a spawn means
            any of its spawns: ``[item, "at", location]``).
        name: the scene's name.
        task: a goal in pyrobosim's terms: ``{"objects": {OBJECT:
            LOCATION or SPAWN}, "closed": [NAME, ...], "open": [NAME, ...]}``
            (hallways and container locations); an unknown name raises
            ``SceneError`` naming it.
        containers: location categories that open and close even where
            the world starts them open (a category with a location that
            starts closed always is one).
    """
    d = scene_dict_from_world(world, clearance=clearance, start=start, goal=goal, relations=relations, name=name,
                              task=task, containers=containers)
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


# ---- plans pyrobosim executes

#: pyrobosim's action type for each action label prefix of ``knowledge``.
_ACTION_TYPES = (("pick_from_", "pick"), ("take_out_of_", "pick"), ("place_on_", "place"), ("put_in_", "place"),
                 ("open_", "open"), ("close_", "close"))


def _action_type(label: str) -> str:
    for prefix, kind in _ACTION_TYPES:
        if label.startswith(prefix):
            return kind
    raise ValueError(f"action {label!r} is not one of actgraph.pyrobosim.knowledge's (pick, place, open, close)")


def _execution_poses(world: Any, name: str) -> List[Any]:
    """The nav poses pyrobosim acts on ``name`` from: a hallway's, a
    spawn's, or every spawn's of a location."""
    for h in world.hallways:
        if h.name == name:
            return list(h.nav_poses)
    for loc in world.locations:
        if loc.name == name:
            return [p for sp in loc.children for p in sp.nav_poses]
        for sp in loc.children:
            if sp.name == name:
                return list(sp.nav_poses)
    raise ValueError(f"{name!r}: no hallway, location or object spawn of the world")


def _heading(a: Tuple[float, float], b: Tuple[float, float], fallback: float) -> float:
    dx, dy = b[0] - a[0], b[1] - a[1]
    return math.atan2(dy, dx) if math.hypot(dx, dy) > 1e-9 else fallback


def task_plan(world: Any, plan: Any, robot: Optional[str] = None) -> Any:
    """A pyrobosim ``TaskPlan`` of an actgraph plan of ``scene_from_world(world)``.

    Every movement leg becomes a ``navigate`` action carrying actgraph's
    own path (a pyrobosim ``Path`` of the leg's poses, headings along the
    legs), so pyrobosim follows it instead of planning its own; the leg's
    last pose is exactly the nav pose the next action acts from (pyrobosim
    knows where the robot is by that pose). Then ``pick``, ``place``,
    ``open`` or ``close`` there.

    Args:
        world: the pyrobosim ``World`` the scene came from.
        plan: a ``Plan`` (its best strategy) or a ``Strategy``.
        robot: the robot's name (default the world's first robot).

    Raises:
        ValueError: the plan has no feasible strategy, or an action of
            another knowledge.
    """
    from pyrobosim.planning.actions import TaskAction, TaskPlan
    from pyrobosim.utils.path import Path
    from pyrobosim.utils.pose import Pose

    strategy = plan.best if hasattr(plan, "best") else plan
    if strategy is None or not strategy.feasible:
        reason = getattr(plan, "reason", None)
        raise ValueError(f"no feasible strategy to execute{': ' + reason if reason else ''}")
    bot = world.get_robot_by_name(robot) if robot else world.robots[0]
    p0 = bot.get_pose()
    here = (float(p0.x), float(p0.y))
    yaw = float(p0.get_yaw())
    leg: List[Tuple[float, float]] = []
    actions: List[Any] = []

    def navigate(to: Any, target: str) -> None:
        nonlocal here, yaw, leg
        end = (float(to.x), float(to.y))
        pts = [here]
        for q in leg + [end]:
            if math.hypot(q[0] - pts[-1][0], q[1] - pts[-1][1]) > 1e-9:
                pts.append(q)
        if len(pts) < 2:
            pts = [here, end]
        poses = [Pose(x=pts[0][0], y=pts[0][1], yaw=yaw)]
        for a, b in zip(pts, pts[1:-1]):
            poses.append(Pose(x=b[0], y=b[1], yaw=_heading(a, b, yaw)))
        poses.append(Pose(x=end[0], y=end[1], yaw=float(to.get_yaw())))
        length = sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(pts, pts[1:]))
        actions.append(TaskAction("navigate", robot=bot.name, target_location=target, path=Path(poses=poses),
                                  cost=length))
        here, yaw, leg = end, float(to.get_yaw()), []

    for s in strategy.steps:
        if s.kind == "movement":
            leg.append((float(s.to[0]), float(s.to[1])))
            continue
        kind = _action_type(s.action)
        target = s.target
        at = s.at
        pose = min(_execution_poses(world, target), key=lambda p: math.hypot(p.x - at[0], p.y - at[1]))
        if leg or not (math.hypot(pose.x - here[0], pose.y - here[1]) < 1e-9 and abs(pose.get_yaw() - yaw) < 1e-9):
            navigate(pose, target)
        item = s.objects.get("item")
        if kind == "pick":
            actions.append(TaskAction("pick", robot=bot.name, object=item, target_location=target, cost=s.cost))
        elif kind == "place":
            actions.append(TaskAction("place", robot=bot.name, object=item, target_location=target, cost=s.cost))
        else:
            thing = s.objects.get("thing", target)
            actions.append(TaskAction(kind, robot=bot.name, target_location=thing, cost=s.cost))
    if leg:
        end = leg[-1]
        last = Pose(x=end[0], y=end[1], yaw=_heading(leg[-2] if len(leg) > 1 else here, end, yaw))
        navigate(last, "goal")
    return TaskPlan(robot=bot.name, actions=actions)
