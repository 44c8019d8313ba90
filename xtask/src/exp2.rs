//! The Exp. 2 part of `cargo xtask verify` (Section 4.6, Tables 4.5-4.6):
//! handing a bottle over to the seated Person 4 and to the group People 5
//! (`fixtures/scenes/exp2-handover-{p4,p5}.json`) with the three methods,
//! which are three settings of the same planner on the same scenes
//! ([`ModelUse`]):
//!
//! * Com. 1: no action model (the record's `N^p` positions at `d^a`);
//! * Com. 2: the action model's one best position;
//! * Pro.: the action model's candidates in the graph, the edge cost
//!   trading path against reliability.
//!
//! It prints each method's expected reliability per target and the summed
//! plan cost (movement and action costs, without the reliability term)
//! next to Table 4.6, and checks the orderings the dissertation reports:
//! reliability Com. 1 < Pro. <= Com. 2, cost Com. 1 <= Pro. < Com. 2, and
//! Pro.'s cost within 10 % of Com. 1's. Rows are (fixture, check, ours,
//! dissertation's, pass).

use actgraph::builder::{Method, ModelUse};
use anyhow::{Context, bail};
use std::path::Path;

/// One checked row.
#[derive(Debug, Clone)]
pub(crate) struct Exp2Row {
    /// The fixture (`exp2-handover`).
    pub(crate) fixture: String,
    /// What is checked.
    pub(crate) check: String,
    /// Our value.
    pub(crate) ours: String,
    /// Table 4.6's value.
    pub(crate) dissertation: String,
    /// Whether it holds.
    pub(crate) pass: bool,
}

/// One method's outcome.
#[derive(Debug, Clone, Copy)]
struct Outcome {
    /// The hand-over's expected reliability for Person 4 and People 5.
    reliability: [f64; 2],
    /// The two plans' summed cost without the reliability term.
    cost: f64,
}

/// The methods, their setting and Table 4.6's row (reliability P4, P5, cost).
const METHODS: [(&str, ModelUse, [f64; 3]); 3] = [
    ("Com. 1", ModelUse::Ignore, [0.30, 0.30, 7.25]),
    ("Com. 2", ModelUse::Best, [0.45, 0.45, 8.48]),
    ("Pro.", ModelUse::Candidates, [0.39, 0.40, 7.34]),
];

/// The two scenes, Person 4's and People 5's.
const SCENES: [&str; 2] = ["fixtures/scenes/exp2-handover-p4.json", "fixtures/scenes/exp2-handover-p5.json"];

/// Whether the Exp. 2 checks run under `--filter`.
pub(crate) fn selected(filter: Option<&str>) -> bool {
    filter.is_none_or(|f| "exp2-handover".contains(f) || f.contains("exp2"))
}

/// Plans both scenes with one method.
fn outcome(root: &Path, planner: &actgraph::Planner, use_model: ModelUse) -> anyhow::Result<Outcome> {
    let mut planner = planner.clone();
    planner.movement.action_models.use_model = use_model;
    let mut reliability = [0.0; 2];
    let mut cost = 0.0;
    for (i, scene) in SCENES.iter().enumerate() {
        let path = root.join(scene);
        let session = planner.load(&path).map_err(|e| anyhow::anyhow!("{e}"))?;
        let planned = session.plan(Method::Full).map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
        let Some(best) = planned.best else { bail!("{}: no plan with {}", path.display(), use_model.name()) };
        let s = &planned.strategies[best - 1];
        let step = s
            .steps
            .iter()
            .find(|st| st.action == "handover")
            .with_context(|| format!("{}: the best plan has no hand-over", path.display()))?;
        reliability[i] = step
            .reliability
            .with_context(|| format!("{}: the hand-over has no reliability", path.display()))?;
        let penalty: f64 = s.steps.iter().filter_map(|st| st.reliability_cost).sum();
        cost += s.cost.unwrap_or(f64::NAN) - penalty;
    }
    Ok(Outcome { reliability, cost })
}

/// Runs the three methods and checks the orderings.
pub(crate) fn run(
    root: &Path,
    planner: &actgraph::Planner,
) -> anyhow::Result<(Vec<[String; 4]>, Vec<Exp2Row>)> {
    let mut table = Vec::new();
    let mut got = Vec::new();
    for (name, use_model, diss) in METHODS {
        let o = outcome(root, planner, use_model)?;
        table.push([
            name.to_string(),
            format!("{:.2} ({:.2})", o.reliability[0], diss[0]),
            format!("{:.2} ({:.2})", o.reliability[1], diss[1]),
            format!("{:.2} ({:.2})", o.cost, diss[2]),
        ]);
        got.push(o);
    }
    let (c1, c2, pro) = (got[0], got[1], got[2]);
    let fixture = "exp2-handover".to_string();
    let mut rows = Vec::new();
    let mut row = |check: String, ours: String, dissertation: String, pass: bool| {
        rows.push(Exp2Row { fixture: fixture.clone(), check, ours, dissertation, pass });
    };
    for (i, who) in ["P4", "P5"].iter().enumerate() {
        let d = |m: usize| METHODS[m].2[i];
        row(
            format!("reliability {who}: Com. 1 < Pro. <= Com. 2"),
            format!("{:.3} < {:.3} <= {:.3}", c1.reliability[i], pro.reliability[i], c2.reliability[i]),
            format!("{:.2} < {:.2} <= {:.2}", d(0), d(2), d(1)),
            c1.reliability[i] < pro.reliability[i] && pro.reliability[i] <= c2.reliability[i] + 1e-9,
        );
    }
    let d = |m: usize| METHODS[m].2[2];
    row(
        "cost: Com. 1 <= Pro. < Com. 2".into(),
        format!("{:.2} <= {:.2} < {:.2}", c1.cost, pro.cost, c2.cost),
        format!("{:.2} <= {:.2} < {:.2}", d(0), d(2), d(1)),
        c1.cost <= pro.cost + 1e-9 && pro.cost < c2.cost,
    );
    row(
        "cost: Pro. within 10 % of Com. 1".into(),
        format!("{:+.1} %", 100.0 * (pro.cost - c1.cost) / c1.cost),
        format!("{:+.1} %", 100.0 * (d(2) - d(0)) / d(0)),
        pro.cost <= 1.10 * c1.cost,
    );
    Ok((table, rows))
}

/// Prints the side-by-side table and the checks; returns the number broken.
pub(crate) fn print(table: &[[String; 4]], rows: &[Exp2Row]) -> usize {
    if rows.is_empty() {
        return 0;
    }
    println!();
    println!("Exp. 2 (Table 4.6), hand-over to Person 4 and People 5: ours (dissertation's)");
    println!("{:<8} {:>16} {:>16} {:>16}", "method", "reliability P4", "reliability P5", "cost");
    for [m, r4, r5, c] in table {
        println!("{m:<8} {r4:>16} {r5:>16} {c:>16}");
    }
    println!("{:<16} {:<40} {:>26} {:>26}  status", "fixture", "check", "ours", "dissertation");
    let mut broken = 0;
    for r in rows {
        broken += usize::from(!r.pass);
        println!(
            "{:<16} {:<40} {:>26} {:>26}  {}",
            r.fixture,
            r.check,
            r.ours,
            r.dissertation,
            if r.pass { "ok" } else { "BROKEN" }
        );
    }
    broken
}
