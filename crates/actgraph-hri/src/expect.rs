//! Expectations of the HRI fixtures (`fixtures/expect/hri-*.json`, format
//! in `docs/hri.md`): checked by this crate's integration test now and
//! meant for `cargo xtask verify` later.

use crate::ApproachReport;
use serde::Deserialize;

/// An inclusive range.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Range {
    /// Lower end.
    pub min: f64,
    /// Upper end.
    pub max: f64,
}

/// One expectation file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Expectation {
    /// The scene, relative to the expectation file.
    pub scene: String,
    /// `approach` (the only command checked so far).
    pub command: String,
    /// The noise seed of the run.
    #[serde(default)]
    pub seed: Option<u64>,
    /// Required `reached`.
    #[serde(default)]
    pub reached: Option<bool>,
    /// Required `collision_free`.
    #[serde(default)]
    pub collision_free: Option<bool>,
    /// Every person's final held reliability must lie in this range.
    #[serde(default)]
    pub final_held_reliability: Option<Range>,
    /// The run must end with a smaller mean distance to the people than the
    /// run of this other expectation (file stem, e.g. `hri-1.2`).
    #[serde(default)]
    pub nearer_than: Option<String>,
    /// The simulated duration must not exceed this (s).
    #[serde(default)]
    pub max_duration_s: Option<f64>,
}

/// Mean distance from the final robot position to the people.
pub fn mean_person_distance(r: &ApproachReport) -> f64 {
    if r.people.is_empty() {
        return 0.0;
    }
    r.people.iter().map(|p| p.distance).sum::<f64>() / r.people.len() as f64
}

/// The broken expectations of one run (empty: all hold). `other` is the
/// report of `nearer_than`'s run, when that is set.
pub fn check(e: &Expectation, r: &ApproachReport, other: Option<&ApproachReport>) -> Vec<String> {
    let mut out = Vec::new();
    if let Some(want) = e.reached
        && r.reached != want
    {
        out.push(format!("reached is {}, expected {want} ({})", r.reached, r.stop_reason));
    }
    if let Some(want) = e.collision_free
        && r.collision_free != want
    {
        out.push(format!("collision_free is {}, expected {want}", r.collision_free));
    }
    if let Some(range) = e.final_held_reliability {
        for (id, v) in &r.final_state.held_reliability {
            if !(range.min..=range.max).contains(v) {
                out.push(format!(
                    "final held reliability of {id} is {v}, expected {}..{}",
                    range.min, range.max
                ));
            }
        }
    }
    if let Some(max) = e.max_duration_s
        && r.duration_s > max
    {
        out.push(format!("duration {} s exceeds {max} s", r.duration_s));
    }
    match (&e.nearer_than, other) {
        (Some(name), Some(o)) => {
            let (a, b) = (mean_person_distance(r), mean_person_distance(o));
            if a >= b {
                out.push(format!("mean distance to the people {a:.3} m is not below {b:.3} m of {name}"));
            }
        }
        (Some(name), None) => out.push(format!("nearer_than: no run of '{name}' to compare with")),
        _ => {}
    }
    out
}
