//! `cargo xtask refine [--filter TEXT]`: the batch view of `plan --refine`:
//! the Clarabel action-position refinement (`actgraph::refine`) on the
//! execution positions of every ASTRON and WDAG fixture's best plan. For
//! each action step it prints the position before and after, the plan's
//! cost, the clearance, the distance to the target and, for people, the
//! angle off their facing, and the outcome (refined, or kept and why). It
//! re-checks every refined position with the exact geometry of its layer
//! and fails when one collides.

use actgraph::refine::{PlanRefinement, no_models, refine_strategy};
use actgraph_builder::{Method, RefineSettings};
use actgraph_geometry::Pose2;
use anyhow::Context;
use indicatif::ProgressBar;
use std::path::Path;

/// Runs the refinement; Ok(false) when a refined position collides.
pub(crate) fn run(root: &Path, filter: Option<&str>) -> anyhow::Result<bool> {
    let planner = actgraph::Planner::builtin()?;
    let dir = root.join("fixtures/scenes");
    let mut scenes: Vec<_> = std::fs::read_dir(&dir)
        .with_context(|| format!("reading {}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_name().is_some_and(|n| {
                let n = n.to_string_lossy();
                n.starts_with("astron-") || n.starts_with("wdag-")
            })
        })
        .filter(|p| filter.is_none_or(|f| p.to_string_lossy().contains(f)))
        .collect();
    scenes.sort();
    let bar = ProgressBar::new(scenes.len() as u64);
    let settings = RefineSettings::default();
    let mut rows: Vec<(String, PlanRefinement)> = Vec::new();
    let mut broken = 0;
    for path in &scenes {
        let name = path.file_stem().unwrap_or_default().to_string_lossy().to_string();
        bar.set_message(name.clone());
        let session = planner.load(path).map_err(|e| anyhow::anyhow!("{e}"))?;
        let scene = session.scene();
        let Some(knowledge) = session.knowledge() else {
            bar.inc(1);
            continue;
        };
        let planned = session.plan(Method::Full).map_err(|e| anyhow::anyhow!("{e}"))?;
        let Some(best) = planned.best else {
            bar.inc(1);
            continue;
        };
        let strategy = &planned.strategies[best - 1];
        let r = refine_strategy(&planned, scene, knowledge, strategy, &settings, &no_models)
            .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
        for s in r.steps.iter().filter(|s| s.refinement.kept.is_none()) {
            let [x, y] = s.refinement.after.position;
            let set = &planned.built.obstacles[s.layer as usize];
            if !set.pose_free(&Pose2::new(x, y, 0.0), &scene.robot.footprint) {
                broken += 1;
                println!("BROKEN: {name} step {}: the refined position ({x:.3}, {y:.3}) collides", s.step);
            }
        }
        rows.push((name, r));
        bar.inc(1);
    }
    bar.finish_and_clear();
    println!(
        "{:<18} {:<13} {:<8} {:>14} {:>14} {:>14} {:>13} {:>11} {:>13}  outcome",
        "fixture",
        "action",
        "target",
        "before",
        "after",
        "plan cost",
        "clearance",
        "distance",
        "facing (deg)"
    );
    let (mut refined, mut kept) = (0, 0);
    for (fixture, r) in &rows {
        for s in &r.steps {
            let (b, a) = (&s.refinement.before, &s.refinement.after);
            let facing = match (b.facing_angle_deg, a.facing_angle_deg) {
                (Some(x), Some(y)) => format!("{x:.0} -> {y:.0}"),
                _ => "-".to_string(),
            };
            match s.refinement.kept {
                None => refined += 1,
                Some(_) => kept += 1,
            }
            println!(
                "{:<18} {:<13} {:<8} {:>14} {:>14} {:>14} {:>13} {:>11} {:>13}  {}",
                fixture.trim_start_matches("astron-"),
                s.action,
                s.target,
                format!("({:.2}, {:.2})", b.position[0], b.position[1]),
                format!("({:.2}, {:.2})", a.position[0], a.position[1]),
                format!("{:.2} -> {:.2}", b.cost, a.cost),
                format!("{:.2} -> {:.2}", b.clearance, a.clearance),
                format!("{:.2} -> {:.2}", b.distance, a.distance),
                facing,
                s.refinement.kept.map_or("refined".to_string(), |k| format!("kept: {k}")),
            );
        }
    }
    println!("{refined} refined, {kept} kept, {broken} broken");
    Ok(broken == 0)
}
