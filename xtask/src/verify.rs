//! `cargo xtask verify`: every fixture expectation, with progress and a
//! table, exiting non-zero when one breaks.
//!
//! An expectation file (`fixtures/expect/*.json`, format in
//! `docs/formats.md`) names a scene and, per method, what must come out:
//! the number of strategies, which are feasible, the best one, and bounds
//! on the costs; `dissertation` gives the dissertation's value for the
//! side-by-side table. Every movement step of every feasible strategy is
//! also re-checked for collisions. The run ends with one summary table over
//! all chapters ([`crate::summary`]).

use crate::summary::SummaryRow;
use actgraph_builder::Method;
use anyhow::{Context, bail};
use indicatif::{ProgressBar, ProgressStyle};
use serde::Deserialize;
use std::path::{Path, PathBuf};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Expectation {
    scene: String,
    #[serde(default)]
    description: String,
    /// The dissertation's table the runs are compared with (`Table 2.10`).
    #[serde(default)]
    table: Option<String>,
    runs: Vec<Run>,
}

/// How far a cost may be from the dissertation's before it is a failure
/// (unless the run names it in `known_deviations`). Chapter 2's worst row
/// is 7 % away (`docs/reproduction.md`).
const DISSERTATION_TOLERANCE: f64 = 0.10;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Run {
    method: String,
    /// WDAG: the world-state search (`goal-directed`, the default, or
    /// `breadth-first`).
    #[serde(default)]
    search: Option<String>,
    /// WDAG: the goal-directed search's weight (default 1).
    #[serde(default)]
    weight: Option<f64>,
    /// WDAG, goal-directed: at most this many world states' layers built
    /// (the search is lazy).
    #[serde(default)]
    max_states_expanded: Option<usize>,
    /// The best strategy's number of non-movement steps.
    #[serde(default)]
    best_actions: Option<usize>,
    /// The number of strategies (not checked when absent).
    #[serde(default)]
    strategies: Option<usize>,
    #[serde(default)]
    feasible: Vec<bool>,
    /// The best strategy's id (not checked when `has_plan` is given instead).
    #[serde(default)]
    best: Option<usize>,
    /// Whether some strategy is feasible, whichever it is.
    #[serde(default)]
    has_plan: Option<bool>,
    /// Per strategy: `[min, max]` cost bounds, or null for no bound.
    #[serde(default)]
    cost_bounds: Vec<Option<[f64; 2]>>,
    /// Per strategy: the dissertation's cost; a cost more than 10 % away
    /// from it breaks the run unless `known_deviations` explains it.
    #[serde(default)]
    dissertation: Vec<Option<f64>>,
    /// Strategy id (as a string) -> why its cost is far from the dissertation's.
    #[serde(default)]
    known_deviations: std::collections::BTreeMap<String, String>,
    /// The actions associated in the initial state, in order, as
    /// `action target` or `action target -> influenced`.
    #[serde(default)]
    associated: Option<Vec<String>>,
    /// Whether some kept execution position collides (true only for `association`).
    #[serde(default)]
    colliding_positions: Option<bool>,
    /// Whether the best strategy changes the world.
    #[serde(default)]
    best_changes_state: Option<bool>,
    /// WDAG: the best strategy's non-movement steps, as `action target`.
    #[serde(default)]
    best_steps: Option<Vec<String>>,
    /// WDAG, no plan: words the reason must contain (the goal part and
    /// its cause, as the report prints it).
    #[serde(default)]
    no_plan_reason: Option<Vec<String>>,
    /// WDAG: `[min, max]` number of world states.
    #[serde(default)]
    world_states: Option<[usize; 2]>,
    /// WDAG: whether the bound on world states is hit.
    #[serde(default)]
    bound_hit: Option<bool>,
    /// WDAG: the matches left out by prohibitions (`speech person2`), sorted.
    #[serde(default)]
    prohibited: Option<Vec<String>>,
    /// Object id -> metres: every movement step of every feasible strategy
    /// keeps the robot's centre at least this far from the object's shape,
    /// and no action edge of the graph targets the object.
    #[serde(default)]
    keep_away: std::collections::BTreeMap<String, f64>,
}

struct Row {
    fixture: String,
    table: String,
    method: String,
    strategy: usize,
    feasible: bool,
    cost: Option<f64>,
    bounds: Option<[f64; 2]>,
    dissertation: Option<f64>,
    problems: Vec<String>,
}

fn expectation_files(root: &Path, filter: Option<&str>) -> anyhow::Result<Vec<PathBuf>> {
    let dir = root.join("fixtures/expect");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .with_context(|| format!("reading {}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .filter(|p| filter.is_none_or(|f| p.file_name().is_some_and(|n| n.to_string_lossy().contains(f))))
        .collect();
    files.sort();
    Ok(files)
}

fn check_run(
    file: &Path,
    exp: &Expectation,
    run: &Run,
    planner: &actgraph::Planner,
) -> anyhow::Result<Vec<Row>> {
    let scene_path = file.parent().expect("expectation in a folder").join(&exp.scene);
    let mut planner = planner.clone();
    planner.states.search = match run.search.as_deref() {
        None | Some("goal-directed") => actgraph::builder::StateSearch::GoalDirected,
        Some("breadth-first") => actgraph::builder::StateSearch::BreadthFirst,
        Some(other) => bail!("{}: unknown search '{other}'", file.display()),
    };
    planner.states.weight = run.weight.unwrap_or(1.0);
    let session = planner.load(&scene_path).map_err(|e| anyhow::anyhow!("{e}"))?;
    let scene = session.scene();
    let Some(method) = Method::from_name(&run.method) else {
        bail!("{}: unknown method '{}'", file.display(), run.method);
    };
    let planned = session.plan(method).map_err(|e| anyhow::anyhow!("{}: {e}", scene_path.display()))?;
    let fixture = file.file_stem().unwrap_or_default().to_string_lossy().to_string();
    let mut rows = Vec::new();
    let mut general = Vec::new();
    if let Some(want) = run.strategies
        && planned.strategies.len() != want
    {
        general.push(format!("{} strategies, expected {want}", planned.strategies.len()));
    }
    match run.has_plan {
        Some(want) if planned.best.is_some() != want => {
            general.push(format!("a plan: {}, expected {want}", planned.best.is_some()))
        }
        Some(_) => {}
        None if planned.best != run.best => {
            general.push(format!("best {:?}, expected {:?}", planned.best, run.best))
        }
        None => {}
    }
    let graph = &planned.built.graph;
    if let Some(want) = &run.associated {
        let got: Vec<String> = graph
            .layers
            .first()
            .map_or_else(Vec::new, |l| l.actions.iter().map(|a| a.binding_text()).collect());
        if got != *want {
            general.push(format!("associated {got:?}, expected {want:?}"));
        }
    }
    if let Some(want) = run.colliding_positions {
        let n: usize = graph.layers.iter().flat_map(|l| &l.actions).map(|a| a.colliding).sum();
        if (n > 0) != want {
            general.push(format!(
                "{n} colliding execution positions, expected {}",
                if want { "some" } else { "none" }
            ));
        }
    }
    if let Some(want) = run.best_changes_state {
        let got = planned.best.is_some_and(|b| !planned.strategies[b - 1].state_changes.is_empty());
        if got != want {
            general.push(format!("best strategy changes the world: {got}, expected {want}"));
        }
    }
    if let Some(want) = &run.best_steps {
        let got: Vec<String> = planned.best.map_or_else(Vec::new, |b| {
            planned.strategies[b - 1]
                .steps
                .iter()
                .filter(|st| st.action != "movement")
                .map(|st| format!("{} {}", st.action, st.target.as_deref().unwrap_or("-")))
                .collect()
        });
        if got != *want {
            general.push(format!("best steps {got:?}, expected {want:?}"));
        }
    }
    let wdag = planned.built.states.as_ref();
    if let Some(max) = run.max_states_expanded {
        match wdag.and_then(|w| w.search.as_ref()) {
            Some(search) if search.states_expanded <= max => {}
            Some(search) => {
                general.push(format!("{} states expanded, expected at most {max}", search.states_expanded))
            }
            None => general.push("no goal-directed search report".to_string()),
        }
    }
    if let Some(want) = run.best_actions {
        let got = planned.best.map_or(0, |b| {
            planned.strategies[b - 1].steps.iter().filter(|st| st.action != "movement").count()
        });
        if got != want {
            general.push(format!("{got} actions in the best strategy, expected {want}"));
        }
    }
    if let Some(words) = &run.no_plan_reason {
        let why = wdag.and_then(|w| w.why_no_goal.clone());
        match why {
            Some(why) if words.iter().all(|w| why.contains(w.as_str())) => {}
            Some(why) => general.push(format!("no-plan reason {why:?}, expected it to name {words:?}")),
            None => general.push(format!("no no-plan reason, expected one naming {words:?}")),
        }
    }
    if let Some([lo, hi]) = run.world_states {
        let n = wdag.map_or(graph.layers.len(), |w| w.world_states);
        if n < lo || n > hi {
            general.push(format!("{n} world states, expected [{lo}, {hi}]"));
        }
    }
    if let Some(want) = run.bound_hit {
        let got = wdag.is_some_and(|w| w.bound_hit);
        if got != want {
            general.push(format!("bound hit {got}, expected {want}"));
        }
    }
    if let Some(want) = &run.prohibited {
        let mut got: Vec<String> =
            wdag.map_or_else(Vec::new, |w| w.states.iter().flat_map(|s| s.prohibited.clone()).collect());
        got.sort();
        got.dedup();
        if got != *want {
            general.push(format!("prohibited {got:?}, expected {want:?}"));
        }
    }
    for (id, d) in &run.keep_away {
        let Some(o) = scene.object(id) else {
            general.push(format!("keep_away names '{id}', which is no object"));
            continue;
        };
        if graph.edges.iter().any(|e| e.target.as_deref() == Some(id.as_str())) {
            general.push(format!("an action edge targets {id}"));
        }
        let alone = actgraph_geometry::ObstacleSet::new(
            vec![actgraph_geometry::Obstacle::new(
                id.clone(),
                actgraph_geometry::ObstacleKind::Object,
                o.shape.placed(&o.pose),
            )],
            None,
            None,
            1.0,
        );
        for s in planned.strategies.iter().filter(|s| s.feasible) {
            for st in &s.steps {
                let (Some(a), Some(b)) = (st.from, st.to) else { continue };
                let (a, b) =
                    (actgraph_geometry::Point::new(a[0], a[1]), actgraph_geometry::Point::new(b[0], b[1]));
                if !alone.capsule_free(&a, &b, d - 1e-5) {
                    let near = alone.clearance(&a, 10.0).min(alone.clearance(&b, 10.0));
                    general.push(format!(
                        "strategy {}: movement ({:.2}, {:.2}) -> ({:.2}, {:.2}) comes nearer than {d} m to {id} (ends {near:.3} m away)",
                        s.id, a.x, a.y, b.x, b.y
                    ));
                }
            }
        }
    }
    let n = planned.strategies.len().max(run.strategies.unwrap_or(0));
    for k in 0..n {
        let s = planned.strategies.get(k);
        let mut problems = if k == 0 { general.clone() } else { Vec::new() };
        let feasible = s.is_some_and(|s| s.feasible);
        if let Some(&want) = run.feasible.get(k)
            && want != feasible
        {
            problems.push(format!("feasible {feasible}, expected {want}"));
        }
        let cost = s.and_then(|s| s.cost);
        let bounds = run.cost_bounds.get(k).copied().flatten();
        if let (Some(c), Some([lo, hi])) = (cost, bounds)
            && (c < lo - 1e-9 || c > hi + 1e-9)
        {
            problems.push(format!("cost {c:.3} outside [{lo:.3}, {hi:.3}]"));
        }
        let dissertation = run.dissertation.get(k).copied().flatten();
        if let (Some(c), Some(d)) = (cost, dissertation)
            && (c - d).abs() > DISSERTATION_TOLERANCE * d
            && !run.known_deviations.contains_key(&(k + 1).to_string())
        {
            problems.push(format!(
                "cost {c:.2} is {:+.0} % from the dissertation's {d:.2} (more than {:.0} %, and not in known_deviations)",
                100.0 * (c - d) / d,
                100.0 * DISSERTATION_TOLERANCE
            ));
        }
        if let Some(s) = s {
            for st in s.steps.iter().filter(|st| st.action == "movement") {
                let (Some(a), Some(b)) = (st.from, st.to) else { continue };
                let set = &planned.built.obstacles[st.layer as usize];
                let (a, b) =
                    (actgraph_geometry::Point::new(a[0], a[1]), actgraph_geometry::Point::new(b[0], b[1]));
                // the report rounds to micrometres: allow that much
                let fp = &scene.robot.footprint;
                let free = if fp.is_circle() {
                    set.capsule_free(&a, &b, fp.radius() - 1e-5)
                } else {
                    set.sweep_free(&a, &b, fp)
                };
                if !free {
                    problems.push(format!(
                        "movement step ({:.3}, {:.3}) -> ({:.3}, {:.3}) collides",
                        a.x, a.y, b.x, b.y
                    ));
                }
            }
        }
        rows.push(Row {
            fixture: fixture.clone(),
            table: exp.table.clone().unwrap_or_default(),
            method: match (run.search.as_deref(), run.weight) {
                (Some("breadth-first"), _) => format!("{} bfs", run.method),
                (_, Some(w)) if w != 1.0 => format!("{} w={w}", run.method),
                _ => run.method.clone(),
            },
            strategy: k + 1,
            feasible,
            cost,
            bounds,
            dissertation,
            problems,
        });
    }
    Ok(rows)
}

/// `ok`, or `BROKEN: ` and the problems.
pub(crate) fn status_text(problems: &[String]) -> String {
    if problems.is_empty() { "ok".to_string() } else { format!("BROKEN: {}", problems.join("; ")) }
}

fn fmt_cost(c: Option<f64>) -> String {
    c.map_or("N/A".to_string(), |c| format!("{c:.2}"))
}

/// Runs every expectation; Ok(false) when one breaks.
pub(crate) fn run(root: &Path, filter: Option<&str>) -> anyhow::Result<bool> {
    let planner = actgraph::Planner::builtin()?;
    let registry = &planner.plugins().subsystems;
    let files = expectation_files(root, filter)?;
    if files.is_empty() && !crate::exp2::selected(filter) {
        bail!("no expectation files under fixtures/expect matched");
    }
    let mut jobs: Vec<(PathBuf, Expectation)> = Vec::new();
    let mut hri_files = Vec::new();
    for f in &files {
        let text = std::fs::read_to_string(f).with_context(|| format!("reading {}", f.display()))?;
        let value: serde_json::Value =
            serde_json::from_str(&text).with_context(|| format!("parsing {}", f.display()))?;
        // approaching-people expectations name a command (docs/hri.md)
        if value.get("command").is_some() {
            hri_files.push(f.clone());
            continue;
        }
        let exp: Expectation =
            serde_json::from_value(value).with_context(|| format!("parsing {}", f.display()))?;
        jobs.push((f.clone(), exp));
    }
    let total: usize = jobs.iter().map(|(_, e)| e.runs.len()).sum::<usize>() + hri_files.len();
    let bar = ProgressBar::new(total as u64);
    bar.set_style(
        ProgressStyle::with_template("{prefix:>8} [{bar:30}] {pos}/{len} {msg}")
            .expect("valid template")
            .progress_chars("=> "),
    );
    bar.set_prefix("verify");
    let mut rows = Vec::new();
    let mut errors = Vec::new();
    for (file, exp) in &jobs {
        for run in &exp.runs {
            bar.set_message(format!(
                "{} --method {}",
                file.file_stem().unwrap_or_default().to_string_lossy(),
                run.method
            ));
            match check_run(file, exp, run, &planner) {
                Ok(r) => rows.extend(r),
                Err(e) => errors.push(format!("{e:#}")),
            }
            bar.inc(1);
        }
        let _ = &exp.description;
    }
    let hri_rows = crate::hri_verify::run(&hri_files, registry, &bar)?;
    bar.set_message("exp2-handover (three methods)");
    let (exp2_table, exp2_rows) =
        if crate::exp2::selected(filter) { crate::exp2::run(root, &planner)? } else { Default::default() };
    bar.finish_and_clear();

    println!(
        "{:<28} {:<10} {:<12} {:>5} {:>9} {:>8} {:>17} {:>12} {:>6}  status",
        "fixture", "table", "method", "strat", "feasible", "cost", "expected", "dissertation", "dev"
    );
    let mut broken = 0;
    for r in &rows {
        let expected = r.bounds.map_or("-".to_string(), |[lo, hi]| format!("[{lo:.2}, {hi:.2}]"));
        let status = status_text(&r.problems);
        broken += usize::from(!r.problems.is_empty());
        let dev = match (r.cost, r.dissertation) {
            (Some(c), Some(d)) => format!("{:+.0}%", 100.0 * (c - d) / d),
            _ => "-".to_string(),
        };
        println!(
            "{:<28} {:<10} {:<12} {:>5} {:>9} {:>8} {:>17} {:>12} {:>6}  {}",
            r.fixture,
            r.table,
            r.method,
            r.strategy,
            if r.feasible { "yes" } else { "no" },
            fmt_cost(r.cost),
            expected,
            r.dissertation.map_or("-".to_string(), |d| format!("{d:.2}")),
            dev,
            status
        );
    }
    let hri_broken = crate::hri_verify::print(&hri_rows) + crate::exp2::print(&exp2_table, &exp2_rows);
    for e in &errors {
        println!("ERROR: {e}");
    }
    let ok = broken == 0 && hri_broken == 0 && errors.is_empty();
    let total_rows = rows.len() + hri_rows.len() + exp2_rows.len();
    println!("{} passed, {} failed", total_rows - broken - hri_broken, broken + hri_broken + errors.len());

    let mut summary: Vec<SummaryRow> = rows.iter().map(summary_row).collect();
    summary.extend(crate::hri_verify::summary_rows(&hri_rows));
    summary.extend(exp2_rows.iter().map(|r| {
        SummaryRow::new(
            r.fixture.clone(),
            r.check.clone(),
            r.ours.clone(),
            Some(r.dissertation.clone()),
            r.pass,
        )
    }));
    summary.extend(errors.iter().map(|e| SummaryRow::new("(error)", e.clone(), "-", None, false)));
    println!();
    print!("{}", crate::summary::render(&summary));
    Ok(ok && crate::summary::all_pass(&summary))
}

/// A strategy's row of the summary: its cost beside the dissertation's; it
/// passes when every expectation of the strategy holds (the 10 % band
/// around the dissertation's cost among them).
fn summary_row(r: &Row) -> SummaryRow {
    let fixture = if r.table.is_empty() { r.fixture.clone() } else { format!("{} ({})", r.fixture, r.table) };
    let ours = if r.feasible { fmt_cost(r.cost) } else { "N/A".to_string() };
    let dissertation = r.dissertation.map(|d| match r.cost {
        Some(c) => format!("{d:.2} ({:+.0} %)", 100.0 * (c - d) / d),
        None => format!("{d:.2}"),
    });
    SummaryRow::new(
        fixture,
        format!("{} strategy {} cost", r.method, r.strategy),
        ours,
        dissertation,
        r.problems.is_empty(),
    )
}
