#!/usr/bin/env python3
"""What a ROS user does without actgraph: inflate the occupancy grid by the
robot radius with scipy's exact Euclidean distance transform, then run a C++
8-connected A* (pyastar2d) on it. This is the Nav2 NavFn / Smac-2D way.

Run by `cargo xtask peer --grid-astar` (xtask/src/peer/grid_astar.rs), which
writes the job as JSON on stdin and reads the report as JSON on stdout:

    job    = {"repeat": N, "maps": [{"name", "yaml", "radius",
              "queries": [{"start": [x, y], "goal": [x, y]}]}]}
    report = {"versions": {...}, "maps": [{"name", "width", "height",
              "resolution", "inflation_ms", "queries": [{"found",
              "length", "query_ms", "cells", "note"}]}]}

Map decoding (map_server's rule, p = (255 - v) / 255, occupied above
occupied_thresh, free below free_thresh, colour channels averaged) is outside
every timed span, as on our side.

* inflation_ms: the minimum over `repeat` runs of the distance transform of
  the free cells and the weight grid made from it (a cell is traversable when
  its centre is at least `radius` from every blocked cell's square, taken as
  the transform's centre distance minus half a cell; others get weight inf).
* query_ms: the minimum over `repeat` runs of one `pyastar2d.astar_path` call
  (8-connected) on that weight grid, reused. One shot is inflation + query.
* length: the Euclidean length (metres) of the returned cell path, from the
  start point to the goal point (the first and last cell centres replaced by
  the query's points). pyastar2d charges every move, diagonal or not, the
  target cell's weight (1), so its path is shortest in moves, not in metres.
"""

import json
import os
import sys
import time

import numpy as np
import pyastar2d
import scipy
import yaml
from PIL import Image
from scipy.ndimage import distance_transform_edt


def load_map(path):
    """The map's free mask (row 0 = top image row), resolution and origin."""
    with open(path, encoding="utf-8") as f:
        meta = yaml.safe_load(f)
    image = os.path.join(os.path.dirname(path), meta["image"])
    pixels = np.asarray(Image.open(image).convert("RGB"), dtype=np.float64).mean(axis=2)
    p = pixels / 255.0 if int(meta.get("negate", 0)) else (255.0 - pixels) / 255.0
    free = p < float(meta["free_thresh"])
    origin = meta["origin"]
    if abs(float(origin[2])) > 1e-12:
        raise ValueError(f"{path}: origin: a turned map (yaw {origin[2]}) is not supported here")
    return free, float(meta["resolution"]), (float(origin[0]), float(origin[1]))


def inflate(free, resolution, radius):
    """Weights for pyastar2d: 1 where the disc fits, inf elsewhere."""
    distance = distance_transform_edt(free)
    fits = distance * resolution - 0.5 * resolution >= radius
    return np.where(fits, np.float32(1.0), np.float32(np.inf)).astype(np.float32)


def cell_of(point, shape, resolution, origin):
    """(row, col) of a map-frame point; row 0 is the top image row."""
    col = int(np.floor((point[0] - origin[0]) / resolution))
    iy = int(np.floor((point[1] - origin[1]) / resolution))
    return shape[0] - 1 - iy, col


def centre_of(cell, shape, resolution, origin):
    row, col = cell
    iy = shape[0] - 1 - row
    return origin[0] + (col + 0.5) * resolution, origin[1] + (iy + 0.5) * resolution


def path_length(path, start, goal, shape, resolution, origin):
    pts = [centre_of((int(r), int(c)), shape, resolution, origin) for r, c in path]
    pts[0] = tuple(start)
    pts[-1] = tuple(goal)
    return float(sum(np.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(pts, pts[1:])))


def best_ms(f, repeat):
    best, out = float("inf"), None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = f()
        best = min(best, (time.perf_counter() - t0) * 1e3)
    return best, out


def run_map(job, repeat):
    free, resolution, origin = load_map(job["yaml"])
    radius = float(job["radius"])
    inflation_ms, weights = best_ms(lambda: inflate(free, resolution, radius), repeat)
    rows = []
    for q in job["queries"]:
        start = cell_of(q["start"], free.shape, resolution, origin)
        goal = cell_of(q["goal"], free.shape, resolution, origin)
        row = {"found": False, "length": None, "query_ms": None, "cells": None, "note": None}
        inside = all(0 <= c[0] < free.shape[0] and 0 <= c[1] < free.shape[1] for c in (start, goal))
        if not inside:
            row["note"] = "start or goal outside the map"
        elif not (np.isfinite(weights[start]) and np.isfinite(weights[goal])):
            row["note"] = "start or goal cell not traversable after inflation"
        else:
            ms, path = best_ms(lambda: pyastar2d.astar_path(weights, start, goal, allow_diagonal=True), repeat)
            row["query_ms"] = ms
            if path is not None:
                row["found"] = True
                row["cells"] = int(len(path))
                row["length"] = path_length(path, q["start"], q["goal"], free.shape, resolution, origin)
        rows.append(row)
    height, width = free.shape
    return {
        "name": job["name"],
        "width": width,
        "height": height,
        "resolution": resolution,
        "inflation_ms": inflation_ms,
        "queries": rows,
    }


def job_from_queries(path, repeat):
    """The job of a query file (`queries.json`: `map` paths relative to the
    workspace root, the folder above `xtask/`); absent maps are left out."""
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    with open(path, encoding="utf-8") as f:
        queries = json.load(f)
    maps = []
    for m in queries["maps"]:
        yaml_path = os.path.join(root, m["map"])
        if not os.path.isfile(yaml_path):
            sys.stderr.write(f"note: skipping {m['name']}: no map at {yaml_path}\n")
            continue
        maps.append({"name": m["name"], "yaml": yaml_path, "radius": m["radius"], "queries": m["queries"]})
    return {"repeat": repeat, "maps": maps}


def main():
    # `grid_astar.py QUERIES.json [REPEAT]` reads a query file; without
    # arguments the job comes on stdin
    if len(sys.argv) > 1:
        job = job_from_queries(sys.argv[1], int(sys.argv[2]) if len(sys.argv) > 2 else 3)
    else:
        job = json.load(sys.stdin)
    repeat = max(1, int(job.get("repeat", 3)))
    versions = {
        "python": sys.version.split()[0],
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "pyastar2d": getattr(pyastar2d, "__version__", "unknown"),
    }
    try:
        from importlib.metadata import version

        versions["pyastar2d"] = version("pyastar2d")
    except Exception:  # noqa: BLE001 - the version is informative only
        pass
    maps = [run_map(m, repeat) for m in job["maps"]]
    json.dump({"versions": versions, "maps": maps}, sys.stdout)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
