//! The approaching-people part of `cargo xtask verify`: runs the approach
//! loop for every `fixtures/expect/hri-*.json` (format in `docs/hri.md`) and
//! checks it with `actgraph_hri::expect::check`, printing the final
//! reliabilities beside Table 4.4's.

use crate::verify::status_text;
use actgraph_hri::expect::{Expectation, check, mean_person_distance};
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
    problems: Vec<String>,
}

/// Table 4.4 of the dissertation: final image reliability per person when
/// serving drinks.
fn table_4_4(name: &str) -> &'static str {
    match name {
        "hri-1.2" => "0.45",
        "hri-2.2" => "0.43/0.45",
        "hri-3.2" => "0.43/0.48/0.50",
        _ => "-",
    }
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
    let mut runs: BTreeMap<String, (Expectation, ApproachReport)> = BTreeMap::new();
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
        runs.insert(name, (e, report));
        bar.inc(1);
    }
    let mut rows = Vec::new();
    for (name, (e, r)) in &runs {
        let other = e.nearer_than.as_ref().and_then(|n| runs.get(n)).map(|(_, r)| r);
        let mut problems = check(e, r, other);
        if e.nearer_than.as_ref().is_some_and(|n| !runs.contains_key(n)) {
            problems.push(format!(
                "nearer_than names an unknown run '{}'",
                e.nearer_than.as_deref().unwrap_or("")
            ));
        }
        rows.push(HriRow { name: name.clone(), report: r.clone(), problems });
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
        "{:<10} {:>8} {:>10} {:>9} {:>11} {:>18} {:>16}  status",
        "approach", "reached", "collision", "time s", "mean dist", "final held r", "Table 4.4"
    );
    let mut broken = 0;
    for r in rows {
        let held: Vec<String> =
            r.report.final_state.held_reliability.values().map(|v| format!("{v:.2}")).collect();
        let status = status_text(&r.problems);
        broken += usize::from(!r.problems.is_empty());
        println!(
            "{:<10} {:>8} {:>10} {:>9.1} {:>11.2} {:>18} {:>16}  {}",
            r.name,
            if r.report.reached { "yes" } else { "no" },
            if r.report.collision_free { "free" } else { "HIT" },
            r.report.duration_s,
            mean_person_distance(&r.report),
            held.join("/"),
            table_4_4(&r.name),
            status
        );
    }
    broken
}

/// The approaches' rows of the verify summary: the final held
/// reliabilities beside Table 4.4's; a row passes when every check of its
/// expectation holds.
pub(crate) fn summary_rows(rows: &[HriRow]) -> Vec<crate::summary::SummaryRow> {
    rows.iter()
        .map(|r| {
            let held: Vec<String> =
                r.report.final_state.held_reliability.values().map(|v| format!("{v:.2}")).collect();
            let table = table_4_4(&r.name);
            let name = if table == "-" { r.name.clone() } else { format!("{} (Table 4.4)", r.name) };
            crate::summary::SummaryRow::new(
                name,
                "approach: final held r",
                held.join("/"),
                (table != "-").then(|| table.to_string()),
                r.problems.is_empty(),
            )
        })
        .collect()
}
