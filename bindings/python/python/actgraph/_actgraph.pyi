"""Type stubs of actgraph's native module (``actgraph._actgraph``)."""

from os import PathLike
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

_Path = Union[str, "PathLike[str]"]

def methods() -> List[str]:
    """The methods ``Planner.plan`` and ``Planner.graph`` accept."""

class Scene:
    """A scene, read and validated once (start and goal checked for collisions)."""

    @staticmethod
    def load(path: _Path) -> Scene:
        """Reads and validates a scene file; raises ``SceneError``."""
    @staticmethod
    def from_dict(d: Mapping[str, Any], path: Optional[_Path] = None) -> Scene:
        """A scene from a dict of the scene format; ``path`` names it and is the base of relative paths."""
    def to_dict(self) -> Dict[str, Any]:
        """The scene as a dict of the scene format."""
    @property
    def name(self) -> str:
        """The scene's name."""
    @property
    def path(self) -> str:
        """The file the scene came from (``<dict>`` for ``from_dict``)."""
    @property
    def robot_radius(self) -> float:
        """The robot footprint's bounding radius."""
    @property
    def object_ids(self) -> List[str]:
        """The object ids, in scene order."""

class Step:
    """One step: a movement (``from_`` to ``to``) or an action (``at``, ``target``)."""

    action: str
    """``movement`` or the action label."""
    kind: str
    """``movement`` or ``action``."""
    from_: Optional[Tuple[float, float]]
    """Movement: where it starts."""
    to: Optional[Tuple[float, float]]
    """Movement: where it ends."""
    at: Optional[Tuple[float, float]]
    """Action: where it is executed."""
    target: Optional[str]
    """Action: its target object."""
    cost: float
    """The step's cost."""
    layer: int
    """The layer it starts in."""
    objects: Dict[str, str]
    """Action: the objects bound to its roles, role name to object id (empty for movement)."""

class Strategy:
    """One strategy: the cheapest way into one goal-satisfying world state."""

    id: int
    """1-based id (1: the initial layer alone)."""
    cost: Optional[float]
    """The sum of the step costs, None when infeasible."""
    feasible: bool
    """Whether the goal is reachable this way."""
    steps: List[Step]
    """The steps from the start to the goal."""
    path: npt.NDArray[np.float64]
    """The robot's path, ``(N, 2)``."""
    state_changes: List[str]
    """What changed in the world on the way."""
    layer: int
    """The goal layer."""
    collision_free: bool
    """Whether the footprint fits at every node of the plan."""
    @property
    def length(self) -> float:
        """The path's length (m)."""

class Plan:
    """Every strategy of a planned scene and the best one."""

    @property
    def strategies(self) -> List[Strategy]:
        """Every strategy, by id."""
    @property
    def best(self) -> Optional[Strategy]:
        """The cheapest feasible strategy, or None."""
    @property
    def reason(self) -> Optional[str]:
        """Why there is no plan (None when there is one)."""
    @property
    def warnings(self) -> List[str]:
        """Associated actions that got no execution position."""
    def to_json(self) -> str:
        """What ``actgraph plan SCENE --json`` prints."""

class Graph:
    """The action graph."""

    nodes: npt.NDArray[np.float64]
    """Node positions, ``(N, 2)``."""
    node_layers: npt.NDArray[np.int64]
    """Each node's layer, ``(N,)``."""
    node_kinds: List[str]
    """Each node's kind."""
    edges: npt.NDArray[np.int64]
    """Edges as node index pairs, ``(E, 2)``."""
    costs: npt.NDArray[np.float64]
    """Edge costs, ``(E,)``."""
    edge_kinds: List[str]
    """Each edge's kind."""
    edge_actions: List[str]
    """Each edge's action (``movement`` or a label)."""
    start: int
    """The start node."""
    layers: int
    """The number of layers."""
    removed: List[List[str]]
    """Objects removed in each layer."""
    goals: List[Optional[int]]
    """Each layer's goal node."""
    def to_json(self) -> str:
        """What ``actgraph graph SCENE --json`` prints."""

class Field:
    """The multimodal potential field."""

    values: npt.NDArray[np.float64]
    """``(H, W)``, row 0 at ``ymin``."""
    extent: Tuple[float, float, float, float]
    """``(xmin, xmax, ymin, ymax)`` for ``imshow(..., origin="lower")``."""
    resolution: float
    """The grid spacing (m)."""
    minimum: Tuple[float, float]
    """The centre of the minimum cell."""
    minimum_value: float
    """The field's value there."""
    people: List[str]
    """The people's ids."""
    people_positions: npt.NDArray[np.float64]
    """The people's positions, ``(P, 2)``."""
    def to_json(self) -> str:
        """What ``actgraph field SCENE --json`` prints."""

class Approach:
    """A simulated approach run."""

    trajectory: npt.NDArray[np.float64]
    """``(T, 3)``: x, y, yaw."""
    times: npt.NDArray[np.float64]
    """``(T,)`` times (s)."""
    reliabilities: npt.NDArray[np.float64]
    """``(T', P)`` held reliability per perception step and person."""
    reliability_times: npt.NDArray[np.float64]
    """``(T',)`` perception times (s)."""
    people: List[str]
    """The people's ids (columns of ``reliabilities``)."""
    reached: bool
    """Whether the stop rule held in time."""
    collision_free: bool
    """Whether every step is free for the footprint."""
    duration_s: float
    """Simulated time (s)."""
    path_length: float
    """Path length travelled (m)."""
    stop_reason: str
    """Why it stopped."""
    def to_json(self) -> str:
        """What ``actgraph approach SCENE --json`` prints."""

class Planner:
    """Plugins and settings; plans scenes. Releases the GIL while planning."""

    def __init__(
        self,
        plugins: Optional[Mapping[str, Any]] = None,
        settings: Optional[Mapping[str, Any]] = None,
    ) -> None:
        """``plugins``: action name to a Python action plugin; ``settings``: see docs/python.md."""
    @property
    def actions(self) -> List[str]:
        """The registered action names."""
    def plan(self, scene: Scene, method: str = "full", check: bool = False) -> Plan:
        """Builds and plans; ``check=True`` raises ``NoPlanError`` when no strategy reaches the goal."""
    def prepare(self, scene: Scene, method: str = "full") -> PreparedMap:
        """Prepares the scene's map once; ``PreparedMap.plan`` then answers queries on it."""
    def graph(self, scene: Scene, method: str = "full") -> Graph:
        """Builds the action graph only."""
    def field(self, scene: Scene) -> Field:
        """The potential field of a scene with people."""
    def approach(self, scene: Scene, seed: Optional[int] = None) -> Approach:
        """The approaching-people loop in simulation."""


class PreparedMap:
    """A map prepared once by ``Planner.prepare``: many start/goal queries, each with its own object changes."""

    @property
    def prepare_time(self) -> float:
        """Seconds the preparation (the movement graph's build) took."""
    def plan(
        self,
        start: Sequence[float],
        goal: Sequence[float],
        changes: Optional[List[Dict[str, Any]]] = None,
        check: bool = False,
    ) -> Plan:
        """Plans one query (``start`` ``[x, y]`` or ``[x, y, yaw]``, ``goal`` ``[x, y]``, ``changes`` as in ``plan --queries``); ``to_json()`` is its line of ``plan --queries``."""
