"""pyrobosim's own planners and actgraph side by side on pyrobosim's example worlds.

    python bindings/python/bench/pyrobosim_bench.py [--worlds W ...] [--quiet]

(``cargo xtask pyrobosim`` sets up the venv, installs the package and runs
this.) Progress goes to stderr, one line per world and planner, the
Markdown table to stdout.

For every pair of nav poses (poses closer than a robot diameter count once)
of each world in fixtures/pyrobosim/, each planner plans start -> goal; the
table gives, per world and planner, the path length over the exact shortest
path (extremitypathfinder, in pyrobosim's configuration space), the time per
query, the failures, and the paths pyrobosim's ``is_path_collision_free``
rejects. Planners:

* ``astar``: pyrobosim's grid A* (resolution 0.05 m, inflation r, diagonal
  motion; the occupancy-grid values the test world's comment gives, with the
  inflation set to the robot's radius);
* ``prm``: pyrobosim's PRM with its defaults (50 nodes, 2 m connections);
* ``rrt``: pyrobosim's RRT as the world file configures it (RRT* and
  bidirectional where it says so);
* ``actgraph``: the movement graph (method ``geometric``) on
  ``scene_from_world(world, clearance="pyrobosim")``; its time includes
  building the graph for every query (no prepared map).
"""

from __future__ import annotations

import argparse
import itertools
import math
import statistics
import sys
import time
from pathlib import Path

import actgraph
import actgraph.pyrobosim as ap

ROOT = Path(__file__).resolve().parents[3]
WORLDS = ["test_world.yaml", "pddlstream_simple_world.yaml", "roscon_2024_workshop_world.yaml"]


def pairs(world):
    poses = ap.nav_poses(world)
    r = world.robots[0].radius
    names = sorted(poses)
    return [(a, b) for a, b in itertools.combinations(names, 2)
            if math.hypot(poses[a][0] - poses[b][0], poses[a][1] - poses[b][1]) > 2 * r]


def pyrobosim_planners(world):
    from pyrobosim.navigation.a_star import AStarPlanner
    from pyrobosim.navigation.prm import PRMPlanner

    r = world.robots[0].radius
    out = {
        "astar": AStarPlanner(grid_resolution=0.05, grid_inflation_radius=r, diagonal_motion=True, compress_path=False),
        "prm": PRMPlanner(),
    }
    if world.robots[0].path_planner is not None:
        out["rrt"] = world.robots[0].path_planner
    return out


def progress(quiet: bool, text: str) -> None:
    if not quiet:
        print(text, file=sys.stderr, flush=True)


def run(world_file: str, quiet: bool = False):
    from pyrobosim.core import WorldYamlLoader
    from pyrobosim.utils.path import Path as PyPath
    from pyrobosim.utils.pose import Pose
    from pyrobosim.utils.world_collision import is_path_collision_free

    world = WorldYamlLoader().from_file(str(ROOT / "fixtures" / "pyrobosim" / world_file))
    robot = world.robots[0]
    rrt = robot.path_planner
    poses = ap.nav_poses(world)
    cspace = ap.configuration_space(world, "pyrobosim")
    todo = pairs(world)
    exact = {p: ap.exact_shortest_path(cspace, poses[p[0]], poses[p[1]]) for p in todo}
    todo = [p for p in todo if exact[p] is not None]
    progress(quiet, f"{world.name}: {len(todo)} connected pairs")
    rows = []
    planners = pyrobosim_planners(world)
    for name, planner in planners.items():
        robot.set_path_planner(planner)
        t_start = time.perf_counter()
        ratios, times, fails, collisions = [], [], 0, 0
        for a, b in todo:
            s, g = poses[a], poses[b]
            t0 = time.perf_counter()
            path = planner.plan(Pose(x=s[0], y=s[1], yaw=s[2]), Pose(x=g[0], y=g[1], yaw=g[2]))
            times.append(time.perf_counter() - t0)
            if path is None or path.num_poses < 2:
                fails += 1
                continue
            ratios.append(path.length / exact[(a, b)][1])
            if not is_path_collision_free(path, robot, step_dist=0.01):
                collisions += 1
        rows.append((name, ratios, times, fails, collisions, len(todo)))
        progress(quiet, f"  {name}: {len(todo)} pairs in {time.perf_counter() - t_start:.0f} s")
    robot.set_path_planner(rrt)
    ag = actgraph.Planner()
    t_start = time.perf_counter()
    ratios, times, fails, collisions = [], [], 0, 0
    for a, b in todo:
        t0 = time.perf_counter()
        scene = ap.scene_from_world(world, clearance="pyrobosim", start=a, goal=b)
        best = ag.plan(scene, method="geometric").best
        times.append(time.perf_counter() - t0)
        if best is None:
            fails += 1
            continue
        ratios.append(best.length / exact[(a, b)][1])
        path = PyPath(poses=[Pose(x=float(x), y=float(y)) for x, y in best.path])
        if not is_path_collision_free(path, robot, step_dist=0.01):
            collisions += 1
    rows.append(("actgraph", ratios, times, fails, collisions, len(todo)))
    progress(quiet, f"  actgraph: {len(todo)} pairs in {time.perf_counter() - t_start:.0f} s")
    # stop the sensors' non-daemon threads (the roscon world's lidar), or
    # the interpreter never exits
    world.shutdown()
    return world.name, rows


def main() -> int:
    ap_ = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap_.add_argument("--worlds", nargs="*", default=WORLDS,
                     help="world files in fixtures/pyrobosim/ (default: all three)")
    ap_.add_argument("--quiet", action="store_true", help="no progress on stderr")
    args = ap_.parse_args()
    print("| world | planner | pairs | length / exact, median | worst | time per query, median (ms) | failed | rejected by pyrobosim |")
    print("|---|---|---|---|---|---|---|---|")
    for w in args.worlds:
        name, rows = run(w, args.quiet)
        for planner, ratios, times, fails, collisions, n in rows:
            med = f"{statistics.median(ratios):.4f}" if ratios else "-"
            worst = f"{max(ratios):.4f}" if ratios else "-"
            print(f"| {name} | {planner} | {n} | {med} | {worst} | {1e3 * statistics.median(times):.1f} | {fails} | {collisions} |")
        sys.stdout.flush()
    return 0


if __name__ == "__main__":
    sys.exit(main())
