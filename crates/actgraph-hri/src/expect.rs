//! Expectations of the HRI fixtures (`fixtures/expect/hri-*.json`, format
//! in `docs/hri.md`): checked by this crate's integration test and by
//! `cargo xtask verify`, one [`CheckRow`] per check (fixture, check, ours,
//! the expected value and where it comes from, pass).

use crate::ApproachReport;
use serde::{Deserialize, Serialize};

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
    /// With `nearer_than`: an equal mean distance passes too (the view
    /// rule can pin both runs to the same cell, `docs/hri.md`).
    #[serde(default)]
    pub or_as_near: bool,
    /// The simulated duration must not exceed this (s); below the
    /// simulation's own cap (`approach.max_duration`), else the check could
    /// not fail and is reported broken.
    #[serde(default)]
    pub max_duration_s: Option<f64>,
    /// The dissertation's result for the same scenario.
    #[serde(default)]
    pub reference: Option<Reference>,
}

/// A published result to compare with (Table 4.4).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Reference {
    /// Where the numbers come from (`"Table 4.4"`).
    pub source: String,
    /// The final image reliability of each person. The dissertation does
    /// not say which person is which, so ours and these are compared in
    /// ascending order, plus their means.
    pub final_held_reliability: Vec<f64>,
    /// The largest difference that passes, per person and for the mean.
    pub tolerance: f64,
}

/// One check of one run: the shape of a row of a one-table summary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CheckRow {
    /// What is checked (`reached`, `held rank 1 of 2`, ...).
    pub check: String,
    /// Our value.
    pub ours: String,
    /// The expected value or range.
    pub expected: String,
    /// Where the expected value comes from (`fixture`, `Table 4.4`, another run).
    pub source: String,
    /// Whether the check holds.
    pub pass: bool,
    /// More about a failure (the run's reason, a check that cannot fail).
    pub note: Option<String>,
}

impl CheckRow {
    fn new(check: impl Into<String>, ours: String, expected: String, source: &str, pass: bool) -> Self {
        Self { check: check.into(), ours, expected, source: source.into(), pass, note: None }
    }

    fn note(mut self, note: Option<String>) -> Self {
        self.note = note;
        self
    }

    /// The failure as one line (for test messages and the verify table).
    pub fn problem(&self) -> String {
        let note = self.note.as_deref().map(|n| format!(" ({n})")).unwrap_or_default();
        format!("{}: {}, expected {} ({}){note}", self.check, self.ours, self.expected, self.source)
    }
}

/// Mean distance from the final robot position to the people.
pub fn mean_person_distance(r: &ApproachReport) -> f64 {
    if r.people.is_empty() {
        return 0.0;
    }
    r.people.iter().map(|p| p.distance).sum::<f64>() / r.people.len() as f64
}

fn mean(v: &[f64]) -> f64 {
    if v.is_empty() { 0.0 } else { v.iter().sum::<f64>() / v.len() as f64 }
}

/// Every check of one run. `other` is the report of `nearer_than`'s run,
/// when that is set; `time_limit_s` is the run's `approach.max_duration`.
pub fn checks(
    e: &Expectation,
    r: &ApproachReport,
    other: Option<&ApproachReport>,
    time_limit_s: f64,
) -> Vec<CheckRow> {
    let mut out = Vec::new();
    let yes = |b: bool| b.to_string();
    if let Some(want) = e.reached {
        let note = r.reason.clone().or_else(|| Some(r.stop_reason.clone()));
        out.push(
            CheckRow::new("reached", yes(r.reached), yes(want), "fixture", r.reached == want)
                .note(note.filter(|_| r.reached != want)),
        );
    }
    if let Some(want) = e.collision_free {
        out.push(CheckRow::new(
            "collision_free",
            yes(r.collision_free),
            yes(want),
            "fixture",
            r.collision_free == want,
        ));
    }
    if let Some(range) = e.final_held_reliability {
        for (id, v) in &r.final_state.held_reliability {
            out.push(CheckRow::new(
                format!("held {id}"),
                format!("{v:.3}"),
                format!("{}..{}", range.min, range.max),
                "fixture",
                (range.min..=range.max).contains(v),
            ));
        }
    }
    if let Some(reference) = &e.reference {
        let mut ours: Vec<f64> = r.final_state.held_reliability.values().copied().collect();
        let mut theirs = reference.final_held_reliability.clone();
        ours.sort_by(f64::total_cmp);
        theirs.sort_by(f64::total_cmp);
        let tol = reference.tolerance;
        let src = reference.source.as_str();
        if ours.len() != theirs.len() {
            out.push(CheckRow::new("people", ours.len().to_string(), theirs.len().to_string(), src, false));
        } else {
            let n = ours.len();
            for (k, (a, b)) in ours.iter().zip(&theirs).enumerate() {
                out.push(CheckRow::new(
                    format!("held rank {} of {n}", k + 1),
                    format!("{a:.3}"),
                    format!("{b:.2} +- {tol}"),
                    src,
                    (a - b).abs() <= tol,
                ));
            }
            if n > 1 {
                let (a, b) = (mean(&ours), mean(&theirs));
                out.push(CheckRow::new(
                    "held mean",
                    format!("{a:.3}"),
                    format!("{b:.3} +- {tol}"),
                    src,
                    (a - b).abs() <= tol,
                ));
            }
        }
    }
    if let Some(max) = e.max_duration_s {
        let vacuous = max >= time_limit_s;
        out.push(
            CheckRow::new(
                "duration s",
                format!("{}", r.duration_s),
                format!("<= {max}"),
                "fixture",
                !vacuous && r.duration_s <= max,
            )
            .note(vacuous.then(|| {
                format!(
                    "max_duration_s is not below the simulation's own cap of {time_limit_s} s: it cannot fail"
                )
            })),
        );
    }
    match (&e.nearer_than, other) {
        (Some(name), Some(o)) => {
            let (a, b) = (mean_person_distance(r), mean_person_distance(o));
            let (op, pass) = if e.or_as_near { ("<=", a <= b + 1e-9) } else { ("<", a < b) };
            out.push(CheckRow::new(
                "mean distance m",
                format!("{a:.3}"),
                format!("{op} {b:.3}"),
                &format!("run {name}"),
                pass,
            ));
        }
        (Some(name), None) => out.push(
            CheckRow::new(
                "mean distance m",
                format!("{:.3}", mean_person_distance(r)),
                "-".into(),
                name,
                false,
            )
            .note(Some(format!("nearer_than: no run of '{name}' to compare with"))),
        ),
        _ => {}
    }
    out
}

/// The broken expectations of one run as lines (empty: all hold); see [`checks`].
pub fn check(
    e: &Expectation,
    r: &ApproachReport,
    other: Option<&ApproachReport>,
    time_limit_s: f64,
) -> Vec<String> {
    checks(e, r, other, time_limit_s).iter().filter(|c| !c.pass).map(CheckRow::problem).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::approach::{ApproachTiming, FinalPerson, FinalState, ReliabilityLog, ViewReport};

    fn report(held: &[(&str, f64, f64)], reached: bool, duration_s: f64) -> ApproachReport {
        ApproachReport {
            scene: "t".into(),
            reached,
            collision_free: true,
            duration_s,
            trajectory: Vec::new(),
            final_state: FinalState {
                position: [0.0, 0.0],
                yaw: 0.0,
                held_reliability: held.iter().map(|&(id, v, _)| (id.to_string(), v)).collect(),
                destination: [0.0, 0.0],
                view_spread_deg: 0.0,
            },
            w_s: 0.1,
            w_s_source: "default".into(),
            seed: 1,
            people: held
                .iter()
                .map(|&(id, _, d)| FinalPerson {
                    id: id.into(),
                    distance: d,
                    angle_deg: 0.0,
                    image_reliability: 0.4,
                    voice_reliability: 0.5,
                    bearing_deg: 0.0,
                    in_view: true,
                })
                .collect(),
            reliability: ReliabilityLog::default(),
            replans: 1,
            path_length: 0.0,
            stop_reason: "time limit 60 s".into(),
            reason: (!reached).then(|| "time limit 60 s: p1 was never seen".to_string()),
            view: ViewReport { fov_deg: 60.0, max_spread_deg: 54.3, fits_somewhere: true },
            timing_ms: ApproachTiming { total: 0.0, obstacles: 0.0, field_mean: 0.0, plan_mean: 0.0 },
        }
    }

    fn expectation(text: &str) -> Expectation {
        serde_json::from_str(text).unwrap()
    }

    #[test]
    fn table_4_4_values_are_compared_in_order_and_by_their_mean() {
        let e = expectation(
            r#"{"scene": "s", "command": "approach", "reference":
               {"source": "Table 4.4", "final_held_reliability": [0.50, 0.43, 0.48], "tolerance": 0.05}}"#,
        );
        let r = report(&[("a", 0.46, 1.0), ("b", 0.42, 1.0), ("c", 0.44, 1.0)], true, 20.0);
        let rows = checks(&e, &r, None, 60.0);
        let got: Vec<(&str, &str, &str, bool)> =
            rows.iter().map(|c| (c.check.as_str(), c.ours.as_str(), c.expected.as_str(), c.pass)).collect();
        assert_eq!(
            got,
            [
                ("held rank 1 of 3", "0.420", "0.43 +- 0.05", true),
                ("held rank 2 of 3", "0.440", "0.48 +- 0.05", true),
                ("held rank 3 of 3", "0.460", "0.50 +- 0.05", true),
                ("held mean", "0.440", "0.470 +- 0.05", true),
            ]
        );
        assert!(rows.iter().all(|c| c.source == "Table 4.4"));
        // a run that stops too far away fails, though inside a loose band
        let far = report(&[("a", 0.40, 2.0), ("b", 0.37, 2.0), ("c", 0.41, 2.0)], true, 20.0);
        let problems = check(&e, &far, None, 60.0);
        assert_eq!(problems.len(), 4, "{problems:?}");
        assert!(
            problems[0].starts_with("held rank 1 of 3: 0.370, expected 0.43 +- 0.05 (Table 4.4)"),
            "{problems:?}"
        );
        assert!(problems[3].starts_with("held mean: 0.393, expected 0.470 +- 0.05"), "{problems:?}");
        // a different number of people is a failure, not a partial comparison
        let two = report(&[("a", 0.45, 1.0), ("b", 0.45, 1.0)], true, 20.0);
        assert_eq!(check(&e, &two, None, 60.0), ["people: 2, expected 3 (Table 4.4)"]);
    }

    #[test]
    fn a_duration_bound_at_the_simulation_cap_is_reported_as_vacuous() {
        let e = expectation(r#"{"scene": "s", "command": "approach", "max_duration_s": 60.0}"#);
        let r = report(&[("a", 0.45, 1.0)], true, 12.0);
        let p = check(&e, &r, None, 60.0);
        assert_eq!(p.len(), 1);
        assert!(p[0].contains("not below the simulation's own cap of 60 s: it cannot fail"), "{p:?}");
        assert!(check(&e, &r, None, 90.0).is_empty());
        assert_eq!(check(&e, &report(&[("a", 0.45, 1.0)], true, 61.0), None, 90.0).len(), 1);
    }

    #[test]
    fn reached_nearer_than_and_band_rows() {
        let e = expectation(
            r#"{"scene": "s", "command": "approach", "reached": true, "collision_free": true,
               "final_held_reliability": {"min": 0.4, "max": 0.5}, "nearer_than": "other"}"#,
        );
        let near = report(&[("a", 0.45, 0.9)], true, 12.0);
        let far = report(&[("a", 0.30, 1.2)], false, 60.0);
        assert!(check(&e, &near, Some(&far), 60.0).is_empty());
        let p = check(&e, &far, Some(&near), 60.0);
        assert_eq!(p.len(), 3, "{p:?}");
        assert!(
            p[0].starts_with("reached: false, expected true (fixture) (time limit 60 s: p1 was never seen)")
        );
        assert!(p[1].starts_with("held a: 0.300, expected 0.4..0.5"), "{p:?}");
        assert!(p[2].starts_with("mean distance m: 1.200, expected < 0.900 (run other)"), "{p:?}");
        assert_eq!(check(&e, &near, None, 60.0).len(), 1);
        // a tie fails unless `or_as_near` allows it; farther fails always
        assert_eq!(check(&e, &near, Some(&near), 60.0).len(), 1);
        let tie = Expectation { or_as_near: true, ..e.clone() };
        assert!(check(&tie, &near, Some(&near), 60.0).is_empty());
        assert_eq!(check(&tie, &far, Some(&near), 60.0).len(), 3);
    }
}
