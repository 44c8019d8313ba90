"""The Python API: scenes, plans, graphs, fields, approach runs, errors, threads."""

from __future__ import annotations

import json
import math
import subprocess
import threading
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

import actgraph
from conftest import ROOT, SCENES


def cli(*args: str) -> subprocess.CompletedProcess:
    """Runs the workspace's actgraph binary (built by cargo)."""
    exe = ROOT / "target" / "debug" / "actgraph"
    if not exe.exists():
        pytest.skip("target/debug/actgraph is not built (cargo build -p actgraph-cli)")
    return subprocess.run([str(exe), *args], capture_output=True, text=True, check=False)


def without_timing(text: str) -> dict:
    d = json.loads(text)
    d.pop("timing_ms", None)
    return d


def test_load_and_plan_household():
    scene = actgraph.Scene.load(SCENES / "household-blocked-door.json")
    assert scene.name == "household-blocked-door"
    plan = actgraph.Planner().plan(scene)
    best = plan.best
    assert best is not None and best.feasible
    assert isinstance(best.cost, float) and best.cost > 0
    assert best.path.dtype == np.float64 and best.path.ndim == 2 and best.path.shape[1] == 2
    # the path starts at the robot and its length is the movement steps' cost
    assert np.allclose(best.path[0], [1.0, 3.0], atol=1e-6)
    moves = sum(s.cost for s in best.steps if s.action == "movement")
    assert best.length == pytest.approx(moves, rel=1e-6, abs=1e-5)
    actions = [s.action for s in best.steps if s.action != "movement"]
    assert "pick_up" in actions and "place" in actions
    ids = [s.id for s in plan.strategies]
    assert ids == sorted(ids) and ids[0] == 1


def test_plan_json_is_the_clis():
    path = SCENES / "household-blocked-door.json"
    plan = actgraph.Planner().plan(actgraph.Scene.load(path))
    out = cli("plan", str(path), "--json")
    assert out.returncode == 0, out.stderr
    assert without_timing(plan.to_json()) == without_timing(out.stdout)
    # the same text apart from the measured times: same keys, order, format
    strip = lambda t: [l for l in t.splitlines() if not any(k in l for k in ('"build"', '"plan"'))]
    assert strip(plan.to_json()) == strip(out.stdout)
    assert plan.to_json().endswith("}\n")


def test_graph_arrays_and_json():
    path = SCENES / "narrow-door.yaml"
    scene = actgraph.Scene.load(path)
    g = actgraph.Planner().graph(scene)
    assert g.nodes.shape[1] == 2 and g.nodes.dtype == np.float64
    assert g.edges.shape == (len(g.costs), 2) and g.edges.dtype == np.int64
    assert g.node_layers.shape == (g.nodes.shape[0],)
    assert g.edges.max() < g.nodes.shape[0] and (g.costs >= 0).all()
    # movement edge costs are the distances between their nodes
    mv = np.array([a == "movement" for a in g.edge_actions])
    d = np.linalg.norm(g.nodes[g.edges[mv, 0]] - g.nodes[g.edges[mv, 1]], axis=1)
    assert np.allclose(d, g.costs[mv], atol=1e-6)
    out = cli("graph", str(path), "--json")
    assert out.returncode == 0, out.stderr
    assert without_timing(g.to_json()) == without_timing(out.stdout)


def test_field_and_approach():
    path = SCENES / "hri-1.1.json"
    scene = actgraph.Scene.load(path)
    planner = actgraph.Planner()
    f = planner.field(scene)
    h, w = f.values.shape
    assert f.extent[1] - f.extent[0] == pytest.approx(w * f.resolution)
    assert f.extent[3] - f.extent[2] == pytest.approx(h * f.resolution)
    assert f.minimum_value == pytest.approx(float(f.values.min()), abs=1e-6)
    iy, ix = np.unravel_index(np.argmin(f.values), f.values.shape)
    assert f.minimum[0] == pytest.approx(f.extent[0] + (ix + 0.5) * f.resolution)
    assert f.minimum[1] == pytest.approx(f.extent[2] + (iy + 0.5) * f.resolution)
    out = cli("field", str(path), "--json")
    assert without_timing(f.to_json()) == without_timing(out.stdout)
    a = planner.approach(scene, seed=7)
    assert a.trajectory.shape[1] == 3 and a.trajectory.shape[0] == a.times.shape[0]
    assert a.reliabilities.shape == (a.reliability_times.shape[0], len(a.people))
    assert json.loads(a.to_json())["seed"] == 7
    out = cli("approach", str(path), "--json", "--seed", "7")
    assert without_timing(a.to_json()) == without_timing(out.stdout)


def test_scene_dict_round_trip_and_goal_change():
    scene = actgraph.Scene.load(SCENES / "narrow-door.yaml")
    d = scene.to_dict()
    assert isinstance(d, dict) and d["name"] == scene.name
    again = actgraph.Scene.from_dict(d, path=SCENES / "narrow-door.yaml")
    p1 = actgraph.Planner().plan(scene).best
    p2 = actgraph.Planner().plan(again).best
    assert p1.cost == pytest.approx(p2.cost)


def test_scene_error_names_file_and_field():
    d = actgraph.Scene.load(SCENES / "narrow-door.yaml").to_dict()
    d["robot"]["footprint"] = {"circle": float("nan")}
    with pytest.raises(actgraph.SceneError) as e:
        actgraph.Scene.from_dict(d, path="my-scene.yaml")
    assert e.value.file == "my-scene.yaml"
    assert e.value.field.startswith("robot.footprint")
    assert e.value.message
    with pytest.raises(actgraph.SceneError) as e:
        actgraph.Scene.load(ROOT / "no-such-scene.json")
    assert "no-such-scene.json" in e.value.file
    d = actgraph.Scene.load(SCENES / "narrow-door.yaml").to_dict()
    d["robot"]["pose"] = d["objects"][0]["pose"] if d.get("objects") else [1e6, 1e6, 0.0]
    with pytest.raises(actgraph.SceneError):
        actgraph.Scene.from_dict(d, path="start-inside.yaml")
    with pytest.raises(actgraph.SceneError) as e:
        actgraph.Scene.from_dict({"name": "x", "objects": [{"id": "a", "label": "t", "pose": [0, 0, 0], "shape": {"star": 1}}]})
    assert e.value.file == "<dict>"


def test_no_plan_error():
    d = actgraph.Scene.load(SCENES / "enclosed-goal.json").to_dict()
    scene = actgraph.Scene.from_dict(d, path=SCENES / "enclosed-goal.json")
    plan = actgraph.Planner().plan(scene)
    assert plan.best is None and plan.reason
    with pytest.raises(actgraph.NoPlanError) as e:
        actgraph.Planner().plan(scene, check=True)
    assert e.value.plan is not None and e.value.plan.best is None


def test_bad_method_and_settings():
    scene = actgraph.Scene.load(SCENES / "narrow-door.yaml")
    with pytest.raises(ValueError, match="method"):
        actgraph.Planner().plan(scene, method="fastest")
    with pytest.raises(ValueError, match="unknown key"):
        actgraph.Planner(settings={"speed": 1})
    plain = actgraph.Planner(settings={"shorten": False}).plan(scene).best
    short = actgraph.Planner().plan(scene).best
    assert short.cost <= plain.cost + 1e-9
    assert set(actgraph.methods()) >= {"full", "geometric", "association", "namo", "prior-only"}


def test_threads_plan_in_parallel_with_the_gil_released():
    """Two threads planning at once: while one is inside Rust the other runs
    Python (the GIL is released), and the results equal a serial run's."""
    scene = actgraph.Scene.load(SCENES / "household-blocked-door.json")
    planner = actgraph.Planner()
    serial = planner.plan(scene).best.cost
    ticks = []
    stop = threading.Event()

    def ticker():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    t = threading.Thread(target=ticker)
    t.start()
    t0 = time.perf_counter()
    with ThreadPoolExecutor(max_workers=2) as ex:
        costs = list(ex.map(lambda _: planner.plan(scene).best.cost, range(4)))
    t1 = time.perf_counter()
    stop.set()
    t.join()
    assert all(c == pytest.approx(serial) for c in costs)
    # Python kept running during the Rust calls: ticks all through, no gap
    # as long as a plan (a held GIL would stop the ticker for whole plans)
    inside = [x for x in ticks if t0 <= x <= t1]
    assert len(inside) >= 5
    gaps = np.diff(inside) if len(inside) > 1 else np.array([t1 - t0])
    assert gaps.max() < (t1 - t0) / 2


class Doubler:
    """A Python action plugin that returns the record's own poses."""

    description = "speech, from Python"

    def __init__(self):
        self.calls = 0

    def execution_poses(self, request):
        self.calls += 1
        assert request["action"] and request["target"]
        return list(request["default"])


def speech_scene(plugin: str) -> actgraph.Scene:
    """wdag-d-speech with its knowledge inline, `speech` executed by `plugin`."""
    d = actgraph.Scene.load(SCENES / "wdag-d-speech.json").to_dict()
    k = json.loads((ROOT / "fixtures" / "knowledge" / "wdag.json").read_text())
    for a in k["actions"]:
        if a["label"] == "speech":
            a["plugin"] = plugin
    d["knowledge"] = k
    return actgraph.Scene.from_dict(d, path=SCENES / "wdag-d-speech.json")


def test_python_action_plugin_is_called():
    scene = actgraph.Scene.load(SCENES / "wdag-d-speech.json")
    base = actgraph.Planner().plan(scene).best
    plug = Doubler()
    planner = actgraph.Planner(plugins={"py_speech": plug})
    assert "py_speech" in planner.actions and "speech" in planner.actions
    scene = speech_scene("py_speech")
    best = planner.plan(scene).best
    assert plug.calls > 0
    assert best.cost == pytest.approx(base.cost, rel=1e-6)


class Refuser:
    """Vetoes every binding."""

    def allows(self, match):
        return False


class Broken:
    """Raises in execution_poses."""

    def execution_poses(self, request):
        raise RuntimeError("plugin bug")


def test_python_plugin_veto_and_exception():
    scene = speech_scene("py_speech")
    used = [s.action for s in actgraph.Planner(plugins={"py_speech": Doubler()}).plan(scene).best.steps]
    assert "speech" in used
    plan = actgraph.Planner(plugins={"py_speech": Refuser()}).plan(scene)
    assert all("speech" != s.action for st in plan.strategies for s in st.steps)
    with pytest.raises(RuntimeError, match="plugin bug"):
        actgraph.Planner(plugins={"py_speech": Broken()}).plan(scene)
    with pytest.raises(TypeError):
        actgraph.Planner(plugins={"py_speech": object()})
    with pytest.raises(ValueError, match="plugins"):
        actgraph.Planner(plugins={"speech": Doubler()})  # a built-in name


def test_prepared_map_answers_queries_like_plan_queries(tmp_path):
    scene = actgraph.Scene.load(str(SCENES / "small-house.json"))
    planner = actgraph.Planner()
    prepared = planner.prepare(scene)
    assert prepared.prepare_time > 0.0
    visitor = {"add": {"id": "visitor", "label": "person", "pose": [3.0, 1.5], "shape": {"circle": 0.3}}}
    queries = [
        {"start": [0.0, 0.0, 0.0], "goal": [6.0, 2.5]},
        {"start": [0.0, 0.0, 0.0], "goal": [6.0, 2.5], "changes": [visitor]},
    ]
    plans = [prepared.plan(q["start"], q["goal"], q.get("changes")) for q in queries]
    for p in plans:
        assert p.best is not None and p.best.path.shape[1] == 2
    # the query without changes is the scene's own plan
    fresh = planner.plan(scene)
    assert plans[0].best.cost == pytest.approx(fresh.best.cost, abs=1e-9)
    # each plan's JSON is its line of `plan --queries`
    lines = tmp_path / "queries.jsonl"
    lines.write_text("".join(json.dumps(q) + "\n" for q in queries))
    run = cli("plan", str(SCENES / "small-house.json"), "--queries", str(lines))
    assert run.returncode == 0, run.stderr
    for ours, theirs in zip(plans, run.stdout.splitlines()):
        assert without_timing(ours.to_json()) == without_timing(theirs)
    # a bad query is a SceneError naming the query's field
    with pytest.raises(actgraph.SceneError) as e:
        prepared.plan([0.0, 0.0], [6.0])
    assert e.value.field == "query.goal"
