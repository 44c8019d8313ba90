//! Results as Python objects: attributes, with numpy arrays where the data
//! is numeric, and `to_json()` giving the command line's `--json` text.

use actgraph::builder::ActionGraph;
use actgraph::cli::json::FieldResult;
use actgraph::hri::ApproachReport;
use actgraph::{Planned, Step, Strategy};
use numpy::ndarray::Array2;
use numpy::prelude::*;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;

/// An `(N, 2)` float64 array of points.
fn points<'py>(py: Python<'py>, pts: &[[f64; 2]]) -> Bound<'py, PyArray2<f64>> {
    let mut a = Array2::<f64>::zeros((pts.len(), 2));
    for (i, p) in pts.iter().enumerate() {
        a[[i, 0]] = p[0];
        a[[i, 1]] = p[1];
    }
    a.to_pyarray(py)
}

/// The snake_case name serde gives an enum value.
fn serde_name<T: serde::Serialize>(v: &T) -> String {
    match serde_json::to_value(v) {
        Ok(serde_json::Value::String(s)) => s,
        Ok(other) => other.to_string(),
        Err(e) => e.to_string(),
    }
}

/// One step of a strategy: a movement (`from_` → `to`) or an action
/// (`at`, `target`).
#[pyclass(module = "actgraph", name = "Step", frozen, get_all)]
pub(crate) struct PyStep {
    /// `movement` or the action label.
    action: String,
    /// `movement` or `action` (the step's kind).
    kind: String,
    /// Movement: where it starts.
    from_: Option<(f64, f64)>,
    /// Movement: where it ends.
    to: Option<(f64, f64)>,
    /// Action: where it is executed.
    at: Option<(f64, f64)>,
    /// Action: its target object.
    target: Option<String>,
    /// The step's cost.
    cost: f64,
    /// The layer it starts in.
    layer: u32,
    /// Action: the objects bound to its roles, role name to object id.
    objects: std::collections::BTreeMap<String, String>,
}

#[pymethods]
impl PyStep {
    fn __repr__(&self) -> String {
        match (self.to, self.at) {
            (Some(to), _) => format!("Step(movement to ({:.3}, {:.3}), cost={:.3})", to.0, to.1, self.cost),
            (None, Some(at)) => format!(
                "Step({} {} at ({:.3}, {:.3}), cost={:.3})",
                self.action,
                self.target.as_deref().unwrap_or("-"),
                at.0,
                at.1,
                self.cost
            ),
            _ => format!("Step({}, cost={:.3})", self.action, self.cost),
        }
    }
}

fn pair(p: Option<[f64; 2]>) -> Option<(f64, f64)> {
    p.map(|q| (q[0], q[1]))
}

impl PyStep {
    fn of(s: &Step) -> Self {
        Self {
            action: s.action.clone(),
            kind: serde_name(&s.kind),
            from_: pair(s.from),
            to: pair(s.to),
            at: pair(s.at),
            target: s.target.clone(),
            cost: s.cost,
            layer: s.layer,
            objects: s.objects.clone(),
        }
    }
}

/// The robot's positions along a strategy: the start, then each point the
/// steps move to or act at (a point repeated by the next step is kept once).
fn path_of(s: &Strategy) -> Vec<[f64; 2]> {
    let mut out: Vec<[f64; 2]> = Vec::new();
    let mut push = |p: [f64; 2]| {
        if out.last() != Some(&p) {
            out.push(p);
        }
    };
    for st in &s.steps {
        if let Some(f) = st.from {
            push(f);
        }
        if let Some(t) = st.to {
            push(t);
        }
        if let Some(a) = st.at {
            push(a);
        }
    }
    out
}

/// One strategy: the cheapest way into one goal-satisfying world state.
#[pyclass(module = "actgraph", name = "Strategy", frozen, get_all)]
pub(crate) struct PyStrategy {
    /// 1-based id (1: the initial layer alone).
    id: usize,
    /// The sum of the step costs, or None when infeasible.
    cost: Option<f64>,
    /// Whether the goal is reachable this way.
    feasible: bool,
    /// The steps, from the start to the goal.
    steps: Vec<Py<PyStep>>,
    /// The robot's path, an `(N, 2)` float64 array (empty when infeasible).
    path: Py<PyArray2<f64>>,
    /// What changed in the world on the way (`person1 removed`).
    state_changes: Vec<String>,
    /// The goal layer.
    layer: u32,
    /// Whether the footprint fits at every node of the plan.
    collision_free: bool,
}

#[pymethods]
impl PyStrategy {
    /// The path's length in metres (the movement steps' costs are lengths).
    #[getter]
    fn length(&self, py: Python<'_>) -> f64 {
        let a = self.path.bind(py).readonly();
        let a = a.as_array();
        (1..a.nrows()).map(|i| (a[[i, 0]] - a[[i - 1, 0]]).hypot(a[[i, 1]] - a[[i - 1, 1]])).sum()
    }

    fn __repr__(&self) -> String {
        match self.cost {
            Some(c) => format!("Strategy(id={}, cost={c:.3}, steps={})", self.id, self.steps.len()),
            None => format!("Strategy(id={}, infeasible)", self.id),
        }
    }
}

impl PyStrategy {
    fn of(py: Python<'_>, s: &Strategy) -> PyResult<Self> {
        let steps = s.steps.iter().map(|st| Py::new(py, PyStep::of(st))).collect::<PyResult<_>>()?;
        Ok(Self {
            id: s.id,
            cost: s.cost,
            feasible: s.feasible,
            steps,
            path: points(py, &path_of(s)).unbind(),
            state_changes: s.state_changes.clone(),
            layer: s.layer,
            collision_free: s.collision_free,
        })
    }
}

/// A planned scene: every strategy and the best one.
#[pyclass(module = "actgraph", name = "Plan", frozen)]
pub(crate) struct PyPlan {
    strategies: Vec<Py<PyStrategy>>,
    best_id: Option<usize>,
    reason: Option<String>,
    warnings: Vec<String>,
    json: String,
}

impl PyPlan {
    pub(crate) fn new(py: Python<'_>, p: &Planned, json: String, reason: Option<String>) -> PyResult<Self> {
        let strategies =
            p.strategies.iter().map(|s| Py::new(py, PyStrategy::of(py, s)?)).collect::<PyResult<_>>()?;
        Ok(Self { strategies, best_id: p.best, reason, warnings: p.warnings.clone(), json })
    }
}

#[pymethods]
impl PyPlan {
    /// Every strategy, by id.
    #[getter]
    fn strategies(&self, py: Python<'_>) -> Vec<Py<PyStrategy>> {
        self.strategies.iter().map(|s| s.clone_ref(py)).collect()
    }

    /// The cheapest feasible strategy, or None.
    #[getter]
    fn best(&self, py: Python<'_>) -> Option<Py<PyStrategy>> {
        let id = self.best_id?;
        self.strategies.iter().find(|s| s.get().id == id).map(|s| s.clone_ref(py))
    }

    /// Why there is no plan (None when there is one).
    #[getter]
    fn reason(&self) -> Option<String> {
        self.reason.clone()
    }

    /// Associated actions that got no execution position, with the reason.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }

    /// The `actgraph plan SCENE --json` report, byte for byte (timings
    /// measured anew).
    fn to_json(&self) -> String {
        self.json.clone()
    }

    fn __repr__(&self) -> String {
        format!("Plan(strategies={}, best={:?})", self.strategies.len(), self.best_id)
    }
}

/// The action graph: nodes, edges, layers.
#[pyclass(module = "actgraph", name = "Graph", frozen)]
pub(crate) struct PyGraph {
    /// Node positions, `(N, 2)` float64.
    #[pyo3(get)]
    nodes: Py<PyArray2<f64>>,
    /// The layer of each node, `(N,)` int64.
    #[pyo3(get)]
    node_layers: Py<PyArray1<i64>>,
    /// The kind of each node (`gvd`, `corner`, `start`, `goal`, `action`, ...).
    #[pyo3(get)]
    node_kinds: Vec<String>,
    /// Edges as node index pairs, `(E, 2)` int64.
    #[pyo3(get)]
    edges: Py<PyArray2<i64>>,
    /// Edge costs, `(E,)` float64.
    #[pyo3(get)]
    costs: Py<PyArray1<f64>>,
    /// The kind of each edge.
    #[pyo3(get)]
    edge_kinds: Vec<String>,
    /// The action of each edge (`movement` or an action label).
    #[pyo3(get)]
    edge_actions: Vec<String>,
    /// The start node.
    #[pyo3(get)]
    start: u32,
    /// The number of layers (world states).
    #[pyo3(get)]
    layers: usize,
    /// Objects removed in each layer relative to the initial state.
    #[pyo3(get)]
    removed: Vec<Vec<String>>,
    /// Each layer's goal node, if the goal is reachable within it.
    #[pyo3(get)]
    goals: Vec<Option<u32>>,
    /// The command line's `--json` report.
    json: String,
}

impl PyGraph {
    pub(crate) fn new(py: Python<'_>, g: &ActionGraph, json: String) -> PyResult<Py<Self>> {
        let pts: Vec<[f64; 2]> = g.nodes.iter().map(|n| [n.position.x, n.position.y]).collect();
        let mut edges = Array2::<i64>::zeros((g.edges.len(), 2));
        for (i, e) in g.edges.iter().enumerate() {
            edges[[i, 0]] = i64::from(e.from);
            edges[[i, 1]] = i64::from(e.to);
        }
        let layers: Vec<i64> = g.nodes.iter().map(|n| i64::from(n.layer)).collect();
        let costs: Vec<f64> = g.edges.iter().map(|e| e.cost).collect();
        let graph = Self {
            nodes: points(py, &pts).unbind(),
            node_layers: PyArray1::from_vec(py, layers).unbind(),
            node_kinds: g.nodes.iter().map(|n| serde_name(&n.kind)).collect(),
            edges: edges.to_pyarray(py).unbind(),
            costs: PyArray1::from_vec(py, costs).unbind(),
            edge_kinds: g.edges.iter().map(|e| serde_name(&e.kind)).collect(),
            edge_actions: g.edges.iter().map(|e| e.action.to_string()).collect(),
            start: g.start,
            layers: g.layers.len(),
            removed: g.layers.iter().map(|l| l.removed.clone()).collect(),
            goals: g.layers.iter().map(|l| l.goal).collect(),
            json,
        };
        Py::new(py, graph)
    }
}

#[pymethods]
impl PyGraph {
    /// The command line's `--json` report, byte for byte (timings measured anew).
    fn to_json(&self) -> String {
        self.json.clone()
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "Graph(layers={}, nodes={}, edges={})",
            self.layers,
            self.node_kinds.len(),
            self.costs.bind(py).len()
        )
    }
}

/// The multimodal potential field on its grid.
#[pyclass(module = "actgraph", name = "Field", frozen)]
pub(crate) struct PyField {
    /// The field values, `(H, W)` float64, row 0 at the bottom (`y` = ymin).
    #[pyo3(get)]
    values: Py<PyArray2<f64>>,
    /// `(xmin, xmax, ymin, ymax)` of the grid, for matplotlib's `imshow(extent=..., origin="lower")`.
    #[pyo3(get)]
    extent: (f64, f64, f64, f64),
    /// The grid spacing (m).
    #[pyo3(get)]
    resolution: f64,
    /// The centre of the minimum cell.
    #[pyo3(get)]
    minimum: (f64, f64),
    /// The field's value there.
    #[pyo3(get)]
    minimum_value: f64,
    /// The people's ids.
    #[pyo3(get)]
    people: Vec<String>,
    /// The people's positions, `(P, 2)`.
    #[pyo3(get)]
    people_positions: Py<PyArray2<f64>>,
    /// The command line's `--json` report.
    json: String,
}

impl PyField {
    pub(crate) fn new(py: Python<'_>, r: &FieldResult) -> PyResult<Py<Self>> {
        let g = &r.field.grid;
        let mut a = Array2::<f64>::zeros((g.height, g.width));
        for (k, v) in r.field.values.iter().enumerate() {
            a[[k / g.width, k % g.width]] = f64::from(*v);
        }
        let m = r.field.min_position();
        let extent = (
            g.min[0],
            g.min[0] + g.width as f64 * g.resolution,
            g.min[1],
            g.min[1] + g.height as f64 * g.resolution,
        );
        let people_pts: Vec<[f64; 2]> = r.setup.people.iter().map(|p| [p.position.x, p.position.y]).collect();
        let f = Self {
            values: a.to_pyarray(py).unbind(),
            extent,
            resolution: g.resolution,
            minimum: (m.x, m.y),
            minimum_value: f64::from(r.field.min_value()),
            people: r.setup.people.iter().map(|p| p.id.clone()).collect(),
            people_positions: points(py, &people_pts).unbind(),
            json: r.json.clone(),
        };
        Py::new(py, f)
    }
}

#[pymethods]
impl PyField {
    /// The command line's `--json` report, byte for byte (timings measured anew).
    fn to_json(&self) -> String {
        self.json.clone()
    }

    fn __repr__(&self) -> String {
        format!(
            "Field(minimum=({:.3}, {:.3}), value={:.6})",
            self.minimum.0, self.minimum.1, self.minimum_value
        )
    }
}

/// A simulated approach run.
#[pyclass(module = "actgraph", name = "Approach", frozen)]
pub(crate) struct PyApproach {
    /// `(T, 3)` float64: x, y, yaw per control step.
    #[pyo3(get)]
    trajectory: Py<PyArray2<f64>>,
    /// `(T,)` the times of the trajectory's rows (s).
    #[pyo3(get)]
    times: Py<PyArray1<f64>>,
    /// `(T', P)` held reliability per perception step and person.
    #[pyo3(get)]
    reliabilities: Py<PyArray2<f64>>,
    /// `(T',)` the perception times (s).
    #[pyo3(get)]
    reliability_times: Py<PyArray1<f64>>,
    /// The people's ids (the columns of `reliabilities`).
    #[pyo3(get)]
    people: Vec<String>,
    /// Whether the stop rule held before the time limit.
    #[pyo3(get)]
    reached: bool,
    /// Whether every step is free for the footprint.
    #[pyo3(get)]
    collision_free: bool,
    /// Simulated time (s).
    #[pyo3(get)]
    duration_s: f64,
    /// Path length travelled (m).
    #[pyo3(get)]
    path_length: f64,
    /// Why it stopped.
    #[pyo3(get)]
    stop_reason: String,
    /// The command line's `--json` report.
    json: String,
}

impl PyApproach {
    pub(crate) fn new(py: Python<'_>, r: &ApproachReport, json: String) -> PyResult<Py<Self>> {
        let t = r.trajectory.len();
        let mut traj = Array2::<f64>::zeros((t, 3));
        for (i, row) in r.trajectory.iter().enumerate() {
            traj[[i, 0]] = row[1];
            traj[[i, 1]] = row[2];
            traj[[i, 2]] = row[3];
        }
        let people: Vec<String> = r.reliability.held.keys().cloned().collect();
        let n = r.reliability.t.len();
        let mut rel = Array2::<f64>::zeros((n, people.len()));
        for (j, id) in people.iter().enumerate() {
            for (i, v) in r.reliability.held[id].iter().enumerate().take(n) {
                rel[[i, j]] = *v;
            }
        }
        let a = Self {
            trajectory: traj.to_pyarray(py).unbind(),
            times: PyArray1::from_vec(py, r.trajectory.iter().map(|row| row[0]).collect()).unbind(),
            reliabilities: rel.to_pyarray(py).unbind(),
            reliability_times: PyArray1::from_vec(py, r.reliability.t.clone()).unbind(),
            people,
            reached: r.reached,
            collision_free: r.collision_free,
            duration_s: r.duration_s,
            path_length: r.path_length,
            stop_reason: r.stop_reason.clone(),
            json,
        };
        Py::new(py, a)
    }
}

#[pymethods]
impl PyApproach {
    /// The command line's `--json` report, byte for byte (timings measured anew).
    fn to_json(&self) -> String {
        self.json.clone()
    }

    fn __repr__(&self) -> String {
        format!("Approach(reached={}, duration_s={:.1})", self.reached, self.duration_s)
    }
}
