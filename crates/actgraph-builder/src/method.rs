//! The planning methods of the dissertation's comparisons, and which graph
//! each one builds.

use serde::{Deserialize, Serialize};

/// A planning method (`--method`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// Prior and posterior layers (the dissertation's Pro.).
    Full,
    /// Movement only (Com. 1.1).
    Geometric,
    /// Actions without geometric feasibility (Com. 1.2).
    Association,
    /// Remove the obstacle on the shortest path, one state (Com. 2.1).
    Namo,
    /// Actions in the prior graph, no posterior layers (Com. 2.2).
    PriorOnly,
}

impl Method {
    /// Every method, in the order of the dissertation's tables.
    pub const ALL: [Method; 5] =
        [Method::Geometric, Method::Association, Method::Namo, Method::PriorOnly, Method::Full];

    /// The name used on the command line and in reports.
    pub fn name(self) -> &'static str {
        match self {
            Method::Full => "full",
            Method::Geometric => "geometric",
            Method::Association => "association",
            Method::Namo => "namo",
            Method::PriorOnly => "prior-only",
        }
    }

    /// The method with this name.
    pub fn from_name(name: &str) -> Option<Method> {
        Method::ALL.into_iter().find(|m| m.name() == name)
    }
}
