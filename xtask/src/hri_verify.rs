//! The approaching-people part of `cargo xtask verify`: runs the approach
//! loop for every `fixtures/expect/hri-*.json` (format in `docs/hri.md`) and
//! checks it with `actgraph_hri::expect::checks`: a summary line per run,
//! then one row per check (fixture, check, ours, expected, source, pass),
//! Table 4.4's reliabilities among them.

use crate::verify::status_text;
use actgraph_hri::expect::{CheckRow, Expectation, checks, mean_person_distance};
use actgraph_hri::{ApproachReport, HriSetup, ModelRegistry, run_approach};
use actgraph_scene::{LoadOptions, SubsystemRegistry, load_scene};
use anyhow::Context;
use indicatif::ProgressBar;
use std::collections::BTreeMap;
use std::path::PathBuf;

/// One checked approach run.
pub(crate) struct HriRow {
    name: String,
    report: ApproachReport,
    /// Every check of the run, in the shape of a one-table summary's rows.
    checks: Vec<CheckRow>,
    problems: Vec<String>,
}

/// Runs every HRI expectation file.
pub(crate) fn run(
    files: &[PathBuf],
    registry: &SubsystemRegistry,
    bar: &ProgressBar,
) -> anyhow::Result<Vec<HriRow>> {
    if files.is_empty() {
        return Ok(Vec::new());
    }
    let models = ModelRegistry::from_inventory().map_err(|e| anyhow::anyhow!("{e}"))?;
    let mut runs: BTreeMap<String, (Expectation, ApproachReport, f64)> = BTreeMap::new();
    for f in files {
        let name = f.file_stem().unwrap_or_default().to_string_lossy().to_string();
        bar.set_message(format!("{name} (approach)"));
        let text = std::fs::read_to_string(f).with_context(|| format!("reading {}", f.display()))?;
        let e: Expectation =
            serde_json::from_str(&text).with_context(|| format!("parsing {}", f.display()))?;
        let scene_path = f.parent().expect("expectation in a folder").join(&e.scene);
        let scene = load_scene(&scene_path, &LoadOptions { subsystems: registry, check_positions: true })
            .map_err(|err| anyhow::anyhow!("{err}"))?;
        let setup = HriSetup::new(&scene, &models).map_err(|err| anyhow::anyhow!("{err}"))?;
        let report = run_approach(&scene.name, &setup, scene.robot.pose, &scene.robot.footprint, e.seed);
        runs.insert(name, (e, report, setup.knowledge.approach.max_duration));
        bar.inc(1);
    }
    let mut rows = Vec::new();
    for (name, (e, r, limit)) in &runs {
        let other = e.nearer_than.as_ref().and_then(|n| runs.get(n)).map(|(_, r, _)| r);
        let checks = checks(e, r, other, *limit);
        let mut problems: Vec<String> = checks.iter().filter(|c| !c.pass).map(CheckRow::problem).collect();
        if e.nearer_than.as_ref().is_some_and(|n| !runs.contains_key(n)) {
            problems.push(format!(
                "nearer_than names an unknown run '{}'",
                e.nearer_than.as_deref().unwrap_or("")
            ));
        }
        rows.push(HriRow { name: name.clone(), report: r.clone(), checks, problems });
    }
    Ok(rows)
}

/// Prints the HRI table; returns how many rows are broken.
pub(crate) fn print(rows: &[HriRow]) -> usize {
    if rows.is_empty() {
        return 0;
    }
    println!();
    println!(
        "{:<22} {:>8} {:>10} {:>9} {:>11} {:>9} {:>18}  status",
        "approach", "reached", "collision", "time s", "mean dist", "spread", "final held r"
    );
    let mut broken = 0;
    for r in rows {
        let held: Vec<String> =
            r.report.final_state.held_reliability.values().map(|v| format!("{v:.2}")).collect();
        let status = status_text(&r.problems);
        broken += usize::from(!r.problems.is_empty());
        println!(
            "{:<22} {:>8} {:>10} {:>9.1} {:>11.2} {:>9} {:>18}  {}",
            r.name,
            if r.report.reached { "yes" } else { "no" },
            if r.report.collision_free { "free" } else { "HIT" },
            r.report.duration_s,
            mean_person_distance(&r.report),
            format!("{:.0} deg", r.report.final_state.view_spread_deg),
            held.join("/"),
            status
        );
    }
    println!();
    println!("{:<22} {:<20} {:>8} {:>14} {:<12} pass", "approach", "check", "ours", "expected", "source");
    for r in rows {
        for c in &r.checks {
            println!(
                "{:<22} {:<20} {:>8} {:>14} {:<12} {}",
                r.name,
                c.check,
                c.ours,
                c.expected,
                c.source,
                if c.pass { "yes" } else { "NO" }
            );
        }
    }
    broken
}

/// The approaches' rows of the verify summary: one row per check of each
/// run's expectation (Table 4.4's reliabilities among them); the
/// dissertation's column names the expected value and where it comes from.
pub(crate) fn summary_rows(rows: &[HriRow]) -> Vec<crate::summary::SummaryRow> {
    rows.iter()
        .flat_map(|r| {
            r.checks.iter().map(|c| {
                crate::summary::SummaryRow::new(
                    r.name.clone(),
                    c.check.clone(),
                    c.ours.clone(),
                    Some(format!("{} ({})", c.expected, c.source)),
                    c.pass,
                )
            })
        })
        .collect()
}
