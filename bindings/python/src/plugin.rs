//! Action plugins written in Python (`docs/python.md`, "Plugins from
//! Python").
//!
//! A Python action plugin is any object with some of these methods, each
//! optional (a missing one keeps the record's default):
//!
//! * `allows(match: dict) -> bool`: the veto on a binding (the issue's
//!   `bind`): `{"action", "target", "state"}`;
//! * `execution_poses(request: dict) -> list[(x, y, yaw)]`: candidate
//!   execution poses: `{"action", "target", "pose", "appropriate_distance",
//!   "toward", "default"}` (`default` holds the record's own poses);
//! * `follows_record() -> bool` (or an attribute): whether the plugin keeps
//!   the record's poses and effect (the goal-directed search's lower bound
//!   needs it); default False when `execution_poses` is defined;
//! * `description`: a string attribute.
//!
//! The builder calls a plugin from Rust with the GIL released; each call
//! takes the GIL back for the Python method. A Python exception cannot
//! cross the Rust trait, so the plugin keeps the first one, answers with
//! the record's default, and the planner raises it when the call ends.

use actgraph::{
    ActionPlugin, ExecutionPose, MatchContext, Point, Pose2, PoseRequest, default_execution_poses,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::{Arc, Mutex};

/// One Python object serving as an action plugin.
pub(crate) struct PyActionPlugin {
    name: String,
    obj: Py<PyAny>,
    has_allows: bool,
    has_poses: bool,
    follows: bool,
    description: String,
    error: Mutex<Option<PyErr>>,
}

impl std::fmt::Debug for PyActionPlugin {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "PyActionPlugin({})", self.name)
    }
}

impl PyActionPlugin {
    /// Wraps `obj`; it needs at least one of `allows` and `execution_poses`.
    pub(crate) fn new(name: &str, obj: Bound<'_, PyAny>) -> PyResult<Self> {
        let callable = |m: &str| obj.getattr(m).map(|a| a.is_callable()).unwrap_or(false);
        let has_allows = callable("allows");
        let has_poses = callable("execution_poses");
        if !has_allows && !has_poses {
            return Err(pyo3::exceptions::PyTypeError::new_err(format!(
                "plugins[{name:?}]: an action plugin needs an `allows` or an `execution_poses` method"
            )));
        }
        let follows = match obj.getattr("follows_record") {
            Ok(a) if a.is_callable() => a.call0()?.is_truthy()?,
            Ok(a) => a.is_truthy()?,
            Err(_) => !has_poses,
        };
        let description = match obj.getattr("description") {
            Ok(d) => d.extract::<String>().unwrap_or_else(|_| format!("Python plugin {name}")),
            Err(_) => format!("Python plugin {name}"),
        };
        Ok(Self {
            name: name.to_string(),
            obj: obj.unbind(),
            has_allows,
            has_poses,
            follows,
            description,
            error: Mutex::new(None),
        })
    }

    /// Its description.
    pub(crate) fn description(&self) -> String {
        self.description.clone()
    }

    /// The first exception since the last call, taken out.
    pub(crate) fn take_error(&self) -> Option<PyErr> {
        self.error.lock().ok().and_then(|mut e| e.take())
    }

    fn keep(&self, e: PyErr) {
        if let Ok(mut slot) = self.error.lock()
            && slot.is_none()
        {
            *slot = Some(e);
        }
    }
}

fn pose_tuple(p: &Pose2) -> (f64, f64, f64) {
    (p.x, p.y, p.yaw)
}

fn poses_from(list: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<ExecutionPose>> {
    let mut out = Vec::new();
    for item in list.try_iter()? {
        let (x, y, yaw): (f64, f64, f64) = item?.extract().map_err(|e| {
            pyo3::exceptions::PyTypeError::new_err(format!(
                "plugin {name:?}: execution_poses must return (x, y, yaw) tuples: {e}"
            ))
        })?;
        if !(x.is_finite() && y.is_finite() && yaw.is_finite()) {
            return Err(pyo3::exceptions::PyValueError::new_err(format!(
                "plugin {name:?}: execution_poses returned a non-finite pose ({x}, {y}, {yaw})"
            )));
        }
        out.push(ExecutionPose { pose: Pose2::new(x, y, yaw), via: None });
    }
    Ok(out)
}

/// The plugin as the registry holds it (shared with the planner, which
/// reads its errors).
#[derive(Debug, Clone)]
pub(crate) struct Shared(pub(crate) Arc<PyActionPlugin>);

impl ActionPlugin for Shared {
    fn allows(&self, ctx: &MatchContext<'_>) -> bool {
        let p = &self.0;
        if !p.has_allows {
            return true;
        }
        Python::attach(|py| {
            let call = || -> PyResult<bool> {
                let d = PyDict::new(py);
                d.set_item("action", &ctx.action.label)?;
                d.set_item("target", ctx.target_name())?;
                p.obj.call_method1(py, "allows", (d,))?.bind(py).is_truthy()
            };
            call().unwrap_or_else(|e| {
                p.keep(e);
                true
            })
        })
    }

    fn execution_poses(&self, req: &PoseRequest<'_>) -> Vec<ExecutionPose> {
        let p = &self.0;
        let default = default_execution_poses(req);
        if !p.has_poses {
            return default;
        }
        Python::attach(|py| {
            let call = || -> PyResult<Vec<ExecutionPose>> {
                let d = PyDict::new(py);
                d.set_item("action", &req.action.label)?;
                d.set_item("target", req.state.model().name(req.target))?;
                d.set_item("pose", pose_tuple(&req.pose))?;
                d.set_item("appropriate_distance", req.action.appropriate_distance)?;
                let toward: Vec<(f64, f64)> = req.toward.iter().map(|q: &Point| (q.x, q.y)).collect();
                d.set_item("toward", toward)?;
                let def: Vec<(f64, f64, f64)> = default.iter().map(|e| pose_tuple(&e.pose)).collect();
                d.set_item("default", def)?;
                let r = p.obj.call_method1(py, "execution_poses", (d,))?;
                poses_from(r.bind(py), &p.name)
            };
            call().unwrap_or_else(|e| {
                p.keep(e);
                default.clone()
            })
        })
    }

    fn follows_record(&self) -> bool {
        self.0.follows
    }
}
