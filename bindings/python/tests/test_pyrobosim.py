"""pyrobosim's example worlds as scenes (fixtures/pyrobosim): every pair of
nav poses, in both clearance modes, against shapely, an exact visibility
graph (extremitypathfinder) and pyrobosim's own collision check; and tasks
that need a door opened or an object moved."""

from __future__ import annotations

import itertools
import math
import statistics

import numpy as np
import pytest

import actgraph
from conftest import PYROBOSIM

pyrobosim = pytest.importorskip("pyrobosim")
shapely = pytest.importorskip("shapely")
pytest.importorskip("extremitypathfinder")

from shapely.geometry import LineString  # noqa: E402
from shapely.ops import unary_union  # noqa: E402

import actgraph.pyrobosim as ap  # noqa: E402

PLANNER = actgraph.Planner()
WORLDS = ["test_world.yaml", "pddlstream_simple_world.yaml", "roscon_2024_workshop_world.yaml"]
#: a path may be this much longer than the exact shortest path in
#: pyrobosim's own configuration space (clearance="pyrobosim"), issue 11's
#: bound. Measured 2026-12-20: median +0.01..0.05 %, worst +0.13 %
#: (test_world, my_desk_desktop -> my_desk_desktop_2); it was +2.86 % before
#: corner nodes sat at r and the planner pulled paths taut (docs/python.md,
#: "Accuracy").
LENGTH_TOLERANCE = 0.01
#: the same for the exact disc rule (clearance="disc"). Measured
#: 2026-12-20: median +0.01..0.03 %, worst +0.08 % (roscon); it was +2.18 %
#: where the shortening kept one bend between two corners (test_world,
#: counter0_left -> trash_top).
DISC_LENGTH_TOLERANCE = 0.01
#: numerical slack of the clearance checks (m)
CLEARANCE_SLACK = 1e-6


def load(name: str):
    from pyrobosim.core import WorldYamlLoader

    return WorldYamlLoader().from_file(str(PYROBOSIM / name))


def pairs(world):
    poses = ap.nav_poses(world)
    names = sorted(poses)
    # nav poses closer than the robot's diameter are one place
    out = []
    for a, b in itertools.combinations(names, 2):
        pa, pb = poses[a], poses[b]
        if math.hypot(pa[0] - pb[0], pa[1] - pb[1]) > 2 * world.robots[0].radius:
            out.append((a, b))
    return out


def plan_pair(world, a, b, clearance):
    scene = ap.scene_from_world(world, clearance=clearance, start=a, goal=b)
    plan = PLANNER.plan(scene, method="geometric")
    return scene, plan.best


@pytest.fixture(scope="module", params=WORLDS)
def world(request):
    w = load(request.param)
    yield w
    # the roscon world's lidar runs a non-daemon thread: without this the
    # interpreter never exits after the last test
    w.shutdown()


def test_scene_mapping(world):
    d = ap.scene_dict_from_world(world)
    objects = {o["id"]: o for o in d["objects"]}
    labels = {k: o["label"] for k, o in objects.items()}
    relations = {tuple(r) for r in d["relations"]}
    for loc in world.locations:
        assert labels[loc.name] == loc.category
        for sp in loc.children:
            assert labels[sp.name] == "spawn"
            inside = loc.name in d["meta"]["containers"]
            assert (sp.name, "in" if inside else "part_of", loc.name) in relations
            assert objects[sp.name]["execution_poses"] == [[p.x, p.y, p.get_yaw()] for p in sp.nav_poses]
        if not loc.is_open:
            assert loc.name in d["meta"]["containers"]
            assert objects[loc.name]["state"] == "closed"
    for o in world.objects:
        assert labels[o.name] == "item"
        inside = o.parent.parent.name in d["meta"]["containers"]
        assert (o.name, "in" if inside else "on", o.parent.name) in relations
        assert (o.name, "at", o.parent.parent.name) in relations
    assert d["robot"]["footprint"] == {"circle": world.robots[0].radius}
    assert set(d["meta"]["nav_poses"]) == set(ap.nav_poses(world))
    # every hallway is a door in its own state
    assert d["meta"]["doors"] == {h.name: ("open" if h.is_open else "closed") for h in world.hallways}
    for h in world.hallways:
        assert labels[h.name] == "door"
        assert objects[h.name]["state"] == d["meta"]["doors"][h.name]
    # walls and free space tile the bounds
    walls = unary_union([shapely.geometry.Polygon(o["polygon"]) for o in d["obstacles"]])
    free = ap.free_space(world)
    assert walls.intersection(free).area < 1e-6
    b = d["bounds"]
    assert walls.area + free.area == pytest.approx((b["max"][0] - b["min"][0]) * (b["max"][1] - b["min"][1]), rel=1e-6)
    s = ap.scene_from_world(world)
    assert isinstance(s, actgraph.Scene)


def test_disc_paths_keep_the_radius_and_are_near_shortest(world):
    r = world.robots[0].radius
    blocked = unary_union([ap.free_space(world).envelope.difference(ap.free_space(world))]
                          + [loc.polygon for loc in world.locations])
    exact_paths = ap.ExactShortestPaths(ap.configuration_space(world, "disc"))
    ratios = []
    for a, b in pairs(world):
        scene, best = plan_pair(world, a, b, "disc")
        exact = exact_paths.query(ap.nav_poses(world)[a], ap.nav_poses(world)[b])
        if exact is None:
            assert best is None, f"{a} -> {b}: planned, but not connected for a disc"
            continue
        assert best is not None, f"{a} -> {b}: no plan"
        line = LineString(best.path)
        assert line.distance(blocked) >= r - CLEARANCE_SLACK, f"{a} -> {b}: closer than r to a wall or location"
        ratio = best.length / exact[1] if exact[1] > 0 else 1.0
        # the polygonal arcs of the reference cut corners by < 0.1 % of r
        assert ratio >= 1 - 1e-3, f"{a} -> {b}: shorter than the exact shortest path ({ratio})"
        ratios.append(ratio)
    assert ratios
    worst = max(ratios)
    print(f"{world.name}: {len(ratios)} pairs, median +{100 * (statistics.median(ratios) - 1):.2f} %, worst +{100 * (max(ratios) - 1):.2f} %")
    assert worst <= 1 + DISC_LENGTH_TOLERANCE, f"worst {100 * (worst - 1):.2f} % over the exact shortest path"


def test_pyrobosim_clearance_paths_pass_pyrobosims_check(world):
    from pyrobosim.utils.path import Path
    from pyrobosim.utils.pose import Pose
    from pyrobosim.utils.world_collision import is_path_collision_free

    robot = world.robots[0]
    exact_paths = ap.ExactShortestPaths(ap.configuration_space(world, "pyrobosim"))
    poses = ap.nav_poses(world)
    n = 0
    ratios = []
    for a, b in pairs(world):
        scene, best = plan_pair(world, a, b, "pyrobosim")
        exact = exact_paths.query(poses[a], poses[b])
        if exact is None:
            continue
        assert best is not None, f"{a} -> {b}: no plan"
        path = Path(poses=[Pose(x=float(x), y=float(y)) for x, y in best.path])
        assert is_path_collision_free(path, robot, step_dist=0.01), f"{a} -> {b}: pyrobosim rejects the path"
        ratio = best.length / exact[1] if exact[1] > 0 else 1.0
        ratios.append(ratio)
        n += 1
    assert n > 0
    print(f"{world.name} (pyrobosim clearance): {n} pairs, median +{100 * (statistics.median(ratios) - 1):.2f} %, worst +{100 * (max(ratios) - 1):.2f} %")
    assert max(ratios) <= 1 + LENGTH_TOLERANCE, f"worst {100 * (max(ratios) - 1):.2f} % over pyrobosim's shortest path"


def test_closed_door_is_opened():
    world = load("test_world.yaml")
    # close every hallway into the bedroom: the robot must open a door
    for h in world.get_hallways_attached_to_room(world.get_room_by_name("bedroom")):
        world.close_location(h)
    scene = ap.scene_from_world(world, start="kitchen", goal="bedroom")
    assert any(o["label"] == "door" for o in scene.to_dict()["objects"])
    plan = actgraph.Planner().plan(scene)
    assert plan.best is not None, plan.reason
    assert any(s.action == "open_door" for s in plan.best.steps)


def test_object_is_moved():
    world = load("test_world.yaml")
    scene = ap.scene_from_world(world, start="kitchen", relations=[["banana0", "on", "my_desk"]])
    # a location stands for any of its spawns
    assert ["banana0", "at", "my_desk"] in scene.to_dict()["task"]["goal"]["relations"]
    plan = actgraph.Planner().plan(scene)
    assert plan.best is not None, plan.reason
    actions = [s.action for s in plan.best.steps if s.action != "movement"]
    assert actions == ["pick_from_table", "place_on_desk"]
    assert plan.best.steps[[s.action for s in plan.best.steps].index("pick_from_table")].objects["item"] == "banana0"


# ---- household tasks that pyrobosim executes


def close_all(world, names):
    from pyrobosim.planning.actions import ExecutionStatus

    for n in names:
        result = world.close_location(n)
        assert result.status == ExecutionStatus.SUCCESS, f"{n}: {result.message}"
    return world


def execute(world, scene):
    """Plans the scene, executes the plan in pyrobosim and returns the plan."""
    # pyrobosim samples where on a spawn an item is placed: a fixed seed
    # makes the run the same every time
    np.random.seed(23)
    plan = PLANNER.plan(scene)
    assert plan.best is not None, plan.reason
    tp = ap.task_plan(world, plan)
    result, n_done = world.robots[0].execute_plan(tp, delay=0.0, realtime_factor=-1.0)
    assert result.is_success(), f"pyrobosim stopped after {n_done} of {len(tp.actions)} actions: {result.message}\n{tp}"
    return plan


def parent_of(world, obj):
    return world.get_object_by_name(obj).parent.name


HOUSEHOLD_TASKS = [
    # test_world: fuji is in the closed trash can in the kitchen; every
    # hallway and the desk are closed
    ("test_world.yaml", ["hall_bathroom_kitchen", "hall_bathroom_bedroom", "hall_bedroom_kitchen", "my_desk"],
     {"objects": {"fuji": "my_desk"}, "closed": ["my_desk", "trash"]}),
    # the same world: an item onto the table in the closed trash can, the
    # trash can closed afterwards
    ("test_world.yaml", ["hall_bathroom_kitchen", "hall_bathroom_bedroom", "hall_bedroom_kitchen"],
     {"objects": {"banana0": "trash_top"}, "closed": ["trash"]}),
    # pddlstream's world (table and counter locked open): the desk in the
    # bedroom closed, the robot opens a door and the desk, places, and
    # closes both
    ("pddlstream_simple_world.yaml", ["hall_bathroom_kitchen", "hall_bathroom_bedroom", "hall_bedroom_kitchen", "desk0"],
     {"objects": {"banana0": "desk0_desktop"}, "closed": ["desk0", "hall_bedroom_kitchen"]}),
]


@pytest.mark.parametrize("name,closed,task", HOUSEHOLD_TASKS, ids=["fuji-to-desk", "banana-to-trash", "banana-to-desk"])
def test_household_task_executes_to_the_goal(name, closed, task):
    world = close_all(load(name), closed)
    # pyrobosim's own clearance: its path executor checks our paths against
    # its inflated polygons while it drives
    scene = ap.scene_from_world(world, task=task, clearance="pyrobosim")
    plan = execute(world, scene)
    kinds = [s.action for s in plan.best.steps]
    assert any(k.startswith("open_") for k in kinds), kinds
    # pyrobosim's own state is the goal state
    for obj, target in task["objects"].items():
        spawn = parent_of(world, obj)
        assert spawn == target or world.get_entity_by_name(spawn).parent.name == target, (obj, spawn)
    for n in task.get("closed", []):
        assert not world.get_entity_by_name(n).is_open, n
    for n in task.get("open", []):
        assert world.get_entity_by_name(n).is_open, n
    world.shutdown()


def test_a_closed_container_is_opened_before_taking_out():
    world = load("test_world.yaml")
    scene = ap.scene_from_world(world, task={"objects": {"fuji": "table0"}})
    plan = PLANNER.plan(scene)
    assert plan.best is not None, plan.reason
    kinds = [s.action for s in plan.best.steps if s.kind != "movement"]
    assert kinds.index("open_trash_can") < kinds.index("take_out_of_trash_can"), kinds


def test_a_locked_door_is_gone_round():
    world = load("test_world.yaml")
    close_all(world, ["hall_bedroom_kitchen"])
    world.lock_location("hall_bedroom_kitchen")
    scene = ap.scene_from_world(world, task={"objects": {"banana0": "my_desk"}}, clearance="pyrobosim")
    plan = execute(world, scene)
    assert not any(s.objects.get("thing") == "hall_bedroom_kitchen" for s in plan.best.steps)
    assert parent_of(world, "banana0") == "my_desk_desktop"


def test_a_task_behind_locked_doors_says_why():
    world = load("test_world.yaml")
    for h in world.get_hallways_attached_to_room(world.get_room_by_name("bedroom")):
        world.close_location(h)
        world.lock_location(h)
    scene = ap.scene_from_world(world, task={"objects": {"banana0": "my_desk"}})
    with pytest.raises(actgraph.NoPlanError) as e:
        PLANNER.plan(scene, check=True)
    assert "locked" in e.value.reason, e.value.reason


@pytest.mark.parametrize("task,field", [
    ({"objects": {"nothing0": "table0"}}, "task.objects.nothing0"),
    ({"objects": {"banana0": "nowhere"}}, "task.objects.banana0"),
    ({"closed": ["table1"]}, "task.closed"),
    ({"closed": ["trash"], "open": ["trash"]}, "task.open"),
    ({"shut": ["trash"]}, "task.shut"),
])
def test_unknown_names_in_a_task_are_scene_errors(task, field):
    world = load("test_world.yaml")
    with pytest.raises(actgraph.SceneError) as e:
        ap.scene_from_world(world, task=task)
    assert e.value.field == field


# ---- the generated house (fixtures/generate/house.py): every fixture task
# with a plan, replayed in pyrobosim, reaches its goal


def house_tasks():
    import importlib.util

    spec = importlib.util.spec_from_file_location("house", PYROBOSIM.parent / "generate" / "house.py")
    house = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(house)
    return house


HOUSE = house_tasks()


@pytest.mark.parametrize("name", sorted(n for n in HOUSE.TASKS if n not in HOUSE.PENDING and "impossible" not in n))
def test_house_fixture_tasks_execute_to_the_goal(name):
    import json

    _, task, locked = HOUSE.TASKS[name]
    world = HOUSE.load_world()
    for h in locked or []:
        world.lock_location(h)
    # the fixture's scene is the adapter's scene of the world
    fixture = json.loads((PYROBOSIM.parent / "scenes" / f"{name}.json").read_text())
    scene = ap.scene_from_world(world, task=task, name=name, clearance="pyrobosim")
    ours = {(o["id"], o["label"], o.get("state")) for o in scene.to_dict()["objects"]}
    assert ours == {(o["id"], o["label"], o.get("state")) for o in fixture["objects"]}
    assert scene.to_dict()["task"] == actgraph.Scene.from_dict(fixture, path=name).to_dict()["task"]
    plan = execute(world, scene)
    assert plan.best is not None
    for obj, target in task["objects"].items():
        spawn = parent_of(world, obj)
        assert spawn == target or world.get_entity_by_name(spawn).parent.name == target, (obj, spawn)
    for n in task.get("closed", []):
        assert not world.get_entity_by_name(n).is_open, n
