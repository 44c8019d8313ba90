//! `cargo xtask refine [--filter TEXT]`: the Clarabel action-position
//! refinement (`actgraph_builder::refine`) on the execution positions of
//! every ASTRON fixture's best plan. For each action step it prints the
//! position before and after, the clearance, the distance to the target and,
//! for people, the angle off their facing; and whether the refined position
//! still joins the plan (the movement in and out sweeps free). Fails when a
//! refined position collides or leaves the plan.

use actgraph_builder::{Method, RefineProblem, RefineSettings, refine_position};
use actgraph_geometry::Point;
use anyhow::Context;
use indicatif::ProgressBar;
use std::path::Path;

/// Runs the refinement; Ok(false) when a refined position breaks the plan.
pub(crate) fn run(root: &Path, filter: Option<&str>) -> anyhow::Result<bool> {
    let planner = actgraph::Planner::builtin()?;
    let dir = root.join("fixtures/scenes");
    let mut scenes: Vec<_> = std::fs::read_dir(&dir)
        .with_context(|| format!("reading {}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.file_name().is_some_and(|n| n.to_string_lossy().starts_with("astron-")))
        .filter(|p| filter.is_none_or(|f| p.to_string_lossy().contains(f)))
        .collect();
    scenes.sort();
    let bar = ProgressBar::new(scenes.len() as u64);
    let settings = RefineSettings::default();
    let mut rows = Vec::new();
    let mut broken = 0;
    for path in &scenes {
        bar.set_message(path.file_stem().unwrap_or_default().to_string_lossy().to_string());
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
        let steps = &planned.strategies[best - 1].steps;
        for (i, st) in steps.iter().enumerate() {
            let (Some(at), Some(target)) = (st.at, st.target.as_deref()) else { continue };
            let object = scene.object(target).context("a plan's target is a scene object")?;
            let record = knowledge.action(&st.action).context("a plan's action has a record")?;
            let facing = object.label.eq_ignore_ascii_case("person").then_some(object.pose.yaw);
            let set = &planned.built.obstacles[st.layer as usize];
            let problem = RefineProblem {
                candidate: Point::new(at[0], at[1]),
                target: object.pose.position(),
                facing,
                // the record's d^a is from the target's outline; the program keeps a centre distance
                appropriate_distance: record.appropriate_distance + object.shape.circumradius(),
                obstacles: set,
                footprint: &scene.robot.footprint,
            };
            let r = refine_position(&problem, &settings);
            // the movement into the action and out of it (in the next layer) must still be free
            let into = steps[..i].iter().rev().find_map(|s| s.from.map(|f| (f, s.layer)));
            let out_of = steps[i + 1..].iter().find_map(|s| s.to.map(|t| (t, s.layer)));
            let fp = &scene.robot.footprint;
            let joins = into.is_none_or(|(f, l)| {
                planned.built.obstacles[l as usize].sweep_free(&Point::new(f[0], f[1]), &r.position, fp)
            }) && out_of.is_none_or(|(t, l)| {
                planned.built.obstacles[l as usize].sweep_free(&r.position, &Point::new(t[0], t[1]), fp)
            });
            let ok = r.outcome != "refined" || joins;
            broken += usize::from(!ok);
            rows.push((
                path.file_stem().unwrap_or_default().to_string_lossy().to_string(),
                st.clone(),
                r,
                joins,
            ));
        }
        bar.inc(1);
    }
    bar.finish_and_clear();
    println!(
        "{:<22} {:<13} {:<8} {:>16} {:>16} {:>13} {:>11} {:>13}  outcome",
        "fixture", "action", "target", "before", "after", "clearance", "distance", "facing (deg)"
    );
    for (fixture, st, r, joins) in &rows {
        let at = st.at.unwrap_or_default();
        let facing = r.facing_angle_deg.map_or("-".to_string(), |[a, b]| format!("{a:.0} -> {b:.0}"));
        println!(
            "{:<22} {:<13} {:<8} {:>16} {:>16} {:>13} {:>11} {:>13}  {}{}",
            fixture.trim_start_matches("astron-"),
            st.action,
            st.target.as_deref().unwrap_or("-"),
            format!("({:.2}, {:.2})", at[0], at[1]),
            format!("({:.2}, {:.2})", r.position.x, r.position.y),
            format!("{:.2} -> {:.2}", r.clearance[0], r.clearance[1]),
            format!("{:.2} -> {:.2}", r.distance[0], r.distance[1]),
            facing,
            r.outcome,
            if *joins { "" } else { ", BROKEN: no longer joins the plan" }
        );
    }
    println!(
        "{} refined, {} kept, {} broken",
        rows.iter().filter(|r| r.2.outcome == "refined").count(),
        rows.iter().filter(|r| r.2.outcome != "refined").count(),
        broken
    );
    Ok(broken == 0)
}
