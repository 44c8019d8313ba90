"""actgraph: plan what a service robot does, in which order and where, in one search.

Quick start (``docs/python.md``)::

    import actgraph
    scene = actgraph.Scene.load("fixtures/scenes/household-blocked-door.json")
    plan = actgraph.Planner().plan(scene)
    print(plan.best.cost, plan.best.path)      # (N, 2) numpy array
    print(plan.to_json())                      # what `actgraph plan --json` prints

``actgraph.pyrobosim.scene_from_world(world)`` turns a pyrobosim world into a
scene (``pip install ./bindings/python[pyrobosim]``).
"""

from __future__ import annotations

from ._actgraph import (
    Approach,
    Field,
    Graph,
    Plan,
    Planner,
    PreparedMap,
    Scene,
    Step,
    Strategy,
    methods,
)
from .errors import ActgraphError, NoPlanError, SceneError

__all__ = [
    "ActgraphError",
    "Approach",
    "Field",
    "Graph",
    "NoPlanError",
    "Plan",
    "Planner",
    "PreparedMap",
    "Scene",
    "SceneError",
    "Step",
    "Strategy",
    "methods",
]
