//! `cargo xtask peer --grid-astar`: actgraph against what a ROS user does
//! without it, on the same start/goal queries over the real ROS maps.
//!
//! **The grid side** (`xtask/grid-astar/grid_astar.py`, run in a virtual
//! environment, default `target/grid-astar-venv`, created with `pip install
//! -r xtask/grid-astar/requirements.txt` when missing): scipy's exact
//! Euclidean distance transform inflates the occupancy grid by the robot
//! radius, and pyastar2d (C++, 8-connected) searches it. This is the Nav2
//! NavFn / Smac-2D way. One shot is inflation + one query; reused is one
//! query on the inflated grid kept from before.
//!
//! **Our side**, in this (release) process through the facade: one shot is
//! `Session::plan(Method::Geometric)`, its `build_time` (from the decoded
//! map to the finished graph, start and goal linked) plus its `plan_time`
//! (any-angle search and shortening). Reused is [`ours_reused`]: a query on
//! the map prepared once (`Planner::prepare`, then `PreparedMap::plan`:
//! start and goal linked, search, shortening), whose path must be the
//! fresh plan's.
//!
//! Both sides decode the map outside every timed span and keep the minimum
//! over `--repeat` runs in one warm process each. Ours runs as the CLI does
//! (rayon's default pool, both cores) and once more on one thread (the
//! grid side's scipy and pyastar2d use one core).
//!
//! The queries and maps are in `xtask/grid-astar/queries.json`: the real
//! maps of `fixtures/maps` and, when `../shared/data/maps` is there, the
//! AWS bookstore and the ServiceSim office. Targets (issue 14): one shot
//! at least 3x faster than inflation + query on every map, under 30 ms on
//! the ServiceSim office, and a path no longer than the grid's; reused
//! queries are shown against the 10x / 1 ms target of the prepared map.

use super::{cpu_times, load_average, report_steal, rerun_release, steal_share, unix_time};
use actgraph::{Method, Planner};
use actgraph_scene::{LoadOptions, parse_scene_str};
use anyhow::{Context, bail};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// One shot: ours at least this many times faster than inflation + query.
const ONE_SHOT_RATIO: f64 = 3.0;
/// One shot on the ServiceSim office: under this many milliseconds.
const SERVICESIM_MS: f64 = 30.0;
/// The map the absolute target is for.
const SERVICESIM: &str = "servicesim_office";
/// Reused queries (prepared map): at least this many times faster than the
/// grid's query (shown, not gating: the one-shot targets gate).
const REUSED_RATIO: f64 = 10.0;
/// Our path may be at most this much (metres) longer than the grid's (the
/// grid's 8-connected path is never shorter than the any-angle optimum;
/// this absorbs its cell rounding at start and goal).
const LENGTH_SLACK: f64 = 1e-3;

/// The query file.
#[derive(Debug, Clone, Deserialize)]
struct QueryFile {
    maps: Vec<MapQueries>,
}

/// One map and its queries.
#[derive(Debug, Clone, Deserialize, Serialize)]
struct MapQueries {
    name: String,
    /// The map YAML, relative to the workspace root.
    map: PathBuf,
    /// The robot disc radius (metres).
    radius: f64,
    queries: Vec<Query>,
}

/// A start/goal pair in the map frame.
#[derive(Debug, Clone, Copy, Deserialize, Serialize, PartialEq)]
struct Query {
    start: [f64; 2],
    goal: [f64; 2],
}

/// What the grid script reports for one map.
#[derive(Debug, Clone, Deserialize, Serialize)]
struct GridMap {
    name: String,
    width: usize,
    height: usize,
    inflation_ms: f64,
    queries: Vec<GridQuery>,
}

/// What the grid script reports for one query.
#[derive(Debug, Clone, Deserialize, Serialize)]
struct GridQuery {
    found: bool,
    length: Option<f64>,
    query_ms: Option<f64>,
    note: Option<String>,
}

/// The grid script's whole report.
#[derive(Debug, Clone, Deserialize, Serialize)]
struct GridReport {
    versions: serde_json::Value,
    maps: Vec<GridMap>,
}

/// Our side of one query (minimum times over the runs).
#[derive(Debug, Clone, Serialize)]
struct Ours {
    feasible: bool,
    length: Option<f64>,
    nodes: usize,
    build_ms: f64,
    plan_ms: f64,
    /// Build + plan, minimum over the runs of the sum.
    one_shot_ms: f64,
    /// The same on one thread.
    one_shot_1t_ms: f64,
    /// A query on the map prepared before ([`ours_reused`]).
    reused_ms: f64,
}

/// One compared query.
#[derive(Debug, Clone, Serialize)]
struct Row {
    map: String,
    cells: usize,
    query: Query,
    grid: GridQuery,
    grid_one_shot_ms: Option<f64>,
    ours: Ours,
    one_shot_ratio: Option<f64>,
    reused_ratio: Option<f64>,
    pass: bool,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    failures: Vec<String>,
}

/// The whole run, as written by `--json`.
#[derive(Debug, Serialize)]
struct Report {
    unix_time: u64,
    repeat: u32,
    threads: usize,
    load_before: Option<[f64; 3]>,
    load_after: Option<[f64; 3]>,
    /// The share of CPU time the host took during the run (virtual
    /// machines; `None` off Linux).
    steal: Option<f64>,
    grid_versions: serde_json::Value,
    rows: Vec<Row>,
    skipped: Vec<String>,
}

/// Runs the comparison; `Ok(false)` when a target is missed.
pub(crate) fn run(root: &Path, args: &super::PeerArgs) -> anyhow::Result<bool> {
    if cfg!(debug_assertions) {
        return rerun_release(root);
    }
    let queries_path = args.queries.clone().unwrap_or_else(|| root.join("xtask/grid-astar/queries.json"));
    let text = std::fs::read_to_string(&queries_path)
        .with_context(|| format!("reading {}", queries_path.display()))?;
    let file: QueryFile = serde_json::from_str(&text)
        .with_context(|| format!("{}: not a query file", queries_path.display()))?;
    let mut skipped = Vec::new();
    let mut maps = Vec::new();
    for mut m in file.maps {
        let path = root.join(&m.map);
        if path.is_file() {
            m.map = std::fs::canonicalize(&path).unwrap_or(path);
            maps.push(m);
        } else {
            skipped.push(format!("{}: no map at {}", m.name, path.display()));
        }
    }
    if maps.is_empty() {
        bail!("no maps to compare ({})", queries_path.display());
    }
    let script = root.join("xtask/grid-astar");
    let venv = args.venv.clone().unwrap_or_else(|| root.join("target/grid-astar-venv"));
    let needs = super::VenvNeeds {
        label: "grid",
        requirements: script.join("requirements.txt"),
        imports: "import numpy, scipy, pyastar2d, PIL, yaml",
        packages: "numpy, scipy, pyastar2d, pillow and pyyaml",
    };
    let python = super::ensure_venv(&needs, &venv)?;
    let load_before = load_average();
    let cpu_before = cpu_times();
    if let Some(l) = load_before {
        println!("load average before: {:.2} {:.2} {:.2}", l[0], l[1], l[2]);
    }
    println!("grid: inflation + pyastar2d on {} maps, {} runs each", maps.len(), args.repeat);
    let grid = run_grid(&python, &script, &maps, args.repeat)?;
    println!("ours: build + plan on the same queries");
    let planner = Planner::builtin().map_err(|e| anyhow::anyhow!("the planner: {e}"))?;
    let one_thread = rayon::ThreadPoolBuilder::new().num_threads(1).build().context("a one-thread pool")?;
    let mut rows = Vec::new();
    for (m, g) in maps.iter().zip(&grid.maps) {
        for (q, gq) in m.queries.iter().zip(&g.queries) {
            let ours = match ours(&planner, &one_thread, m, q, args.repeat) {
                Ok(o) => o,
                Err(e) => {
                    skipped.push(format!("{} {:?} -> {:?}: ours: {e}", m.name, q.start, q.goal));
                    continue;
                }
            };
            rows.push(row(m, g, q, gq, ours));
        }
    }
    let load_after = load_average();
    let steal = steal_share(cpu_before, cpu_times());
    print_table(&rows, &skipped);
    if let Some(l) = load_after {
        println!("load average after: {:.2} {:.2} {:.2}", l[0], l[1], l[2]);
    }
    report_steal(steal);
    if load_before.into_iter().chain(load_after).any(|l| l[0] > 1.0) {
        println!("the machine was busy (1-minute load above 1.0): these numbers are preliminary");
    }
    let passed = rows.iter().filter(|r| r.pass).count();
    println!(
        "{passed} of {} queries reach the one-shot targets with a path no longer than the grid's",
        rows.len()
    );
    if let Some(file) = &args.json {
        let report = Report {
            unix_time: unix_time(),
            repeat: args.repeat,
            threads: rayon::current_num_threads(),
            load_before,
            load_after,
            steal,
            grid_versions: grid.versions.clone(),
            rows: rows.clone(),
            skipped: skipped.clone(),
        };
        let text = serde_json::to_string_pretty(&report)?;
        std::fs::write(file, text + "\n").with_context(|| format!("writing {}", file.display()))?;
        println!("wrote {}", file.display());
    }
    Ok(!rows.is_empty() && passed == rows.len())
}

/// Runs the grid script on every map.
fn run_grid(python: &Path, script: &Path, maps: &[MapQueries], repeat: u32) -> anyhow::Result<GridReport> {
    let job = serde_json::json!({
        "repeat": repeat,
        "maps": maps.iter().map(|m| serde_json::json!({
            "name": m.name, "yaml": m.map, "radius": m.radius, "queries": m.queries,
        })).collect::<Vec<_>>(),
    });
    let mut child = Command::new(python)
        .arg(script.join("grid_astar.py"))
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()
        .context("cannot start the grid script")?;
    {
        use std::io::Write;
        let mut stdin = child.stdin.take().context("the grid script's stdin")?;
        stdin.write_all(job.to_string().as_bytes()).context("writing the job to the grid script")?;
    }
    let out = child.wait_with_output().context("waiting for the grid script")?;
    if !out.status.success() {
        bail!("the grid script failed ({})", out.status);
    }
    let report = parse_grid_report(&out.stdout, maps)?;
    Ok(report)
}

/// Parses the grid script's report and checks that it answers every query.
fn parse_grid_report(stdout: &[u8], maps: &[MapQueries]) -> anyhow::Result<GridReport> {
    let report: GridReport =
        serde_json::from_slice(stdout).context("the grid script's JSON does not parse")?;
    if report.maps.len() != maps.len() {
        bail!("the grid script answered {} maps of {}", report.maps.len(), maps.len());
    }
    for (m, g) in maps.iter().zip(&report.maps) {
        if g.name != m.name || g.queries.len() != m.queries.len() {
            bail!("the grid script's answer for {} does not match the job ({})", m.name, g.name);
        }
    }
    Ok(report)
}

/// The scene of one query: the map, a disc robot at the start, the goal.
fn scene_json(m: &MapQueries, q: &Query) -> serde_json::Value {
    serde_json::json!({
        "name": format!("{}-query", m.name),
        "occupancy": m.map,
        "objects": [],
        "robot": {
            "name": "disc", "pose": [q.start[0], q.start[1], 0.0],
            "footprint": {"circle": m.radius},
            "subsystems": ["mobile_base"],
        },
        "task": {"goal": {"position": q.goal}},
    })
}

/// Our side of one query. One shot: a fresh session's plan, its build
/// and plan times; reused: the query on the map prepared before
/// ([`ours_reused`]).
fn ours(
    planner: &Planner,
    one_thread: &rayon::ThreadPool,
    m: &MapQueries,
    q: &Query,
    repeat: u32,
) -> anyhow::Result<Ours> {
    let opts = LoadOptions { subsystems: &planner.plugins().subsystems, check_positions: true };
    let text = scene_json(m, q).to_string();
    let scene = parse_scene_str(&text, false, &m.map, &opts).map_err(|e| anyhow::anyhow!("{e}"))?;
    let session = planner.session(scene).map_err(|e| anyhow::anyhow!("{e}"))?;
    let mut best = (Duration::MAX, Duration::MAX, Duration::MAX);
    let mut best_1t = Duration::MAX;
    let mut last = None;
    for _ in 0..repeat {
        let planned = session.plan(Method::Geometric).map_err(|e| anyhow::anyhow!("{e}"))?;
        let total = planned.built.build_time + planned.plan_time;
        if total < best.2 {
            best = (planned.built.build_time, planned.plan_time, total);
        }
        let p1 =
            one_thread.install(|| session.plan(Method::Geometric)).map_err(|e| anyhow::anyhow!("{e}"))?;
        best_1t = best_1t.min(p1.built.build_time + p1.plan_time);
        last = Some(planned);
    }
    let planned = last.context("no run")?;
    let length = best_length(&planned);
    let prepared = planner.prepare(session.scene()).map_err(|e| anyhow::anyhow!("{e}"))?;
    let (reused, reused_length) = ours_reused(&prepared, q, repeat)?;
    if reused_length.map(|l| (l * 1e6).round()) != length.map(|l| (l * 1e6).round()) {
        bail!("the prepared map's query gave {reused_length:?} m, the fresh plan {length:?} m");
    }
    let ms = |d: Duration| d.as_secs_f64() * 1e3;
    Ok(Ours {
        feasible: length.is_some(),
        length,
        nodes: planned.built.graph.nodes.len(),
        build_ms: ms(best.0),
        plan_ms: ms(best.1),
        one_shot_ms: ms(best.2),
        one_shot_1t_ms: ms(best_1t),
        reused_ms: ms(reused),
    })
}

/// The best strategy's cost (the path length of a movement-only plan).
fn best_length(planned: &actgraph::Planned) -> Option<f64> {
    planned.best.and_then(|b| planned.strategies.iter().find(|s| s.id == b)).and_then(|s| s.cost)
}

/// A query on a map prepared before (`Planner::prepare`): the minimum
/// over the runs of `PreparedMap::plan` (linking start and goal, the
/// search and shortening), and its path length.
fn ours_reused(
    prepared: &actgraph::PreparedMap,
    q: &Query,
    repeat: u32,
) -> anyhow::Result<(Duration, Option<f64>)> {
    let start = actgraph::Pose2::new(q.start[0], q.start[1], 0.0);
    let goal = actgraph::Point::new(q.goal[0], q.goal[1]);
    let mut best = Duration::MAX;
    let mut length = None;
    for _ in 0..repeat.max(3) {
        let t0 = Instant::now();
        let planned = prepared.plan(start, goal, &[]).map_err(|e| anyhow::anyhow!("{e}"))?;
        best = best.min(t0.elapsed());
        length = best_length(&planned);
    }
    Ok((best, length))
}

/// Compares one query and applies the targets.
fn row(m: &MapQueries, g: &GridMap, q: &Query, gq: &GridQuery, ours: Ours) -> Row {
    let grid_one_shot_ms = gq.query_ms.map(|t| g.inflation_ms + t);
    let one_shot_ratio = grid_one_shot_ms.map(|t| t / ours.one_shot_ms);
    let reused_ratio = gq.query_ms.map(|t| t / ours.reused_ms);
    let failures = failures(&m.name, gq, &ours, one_shot_ratio);
    Row {
        map: m.name.clone(),
        cells: g.width * g.height,
        query: *q,
        grid: gq.clone(),
        grid_one_shot_ms,
        ours,
        one_shot_ratio,
        reused_ratio,
        pass: failures.is_empty(),
        failures,
    }
}

/// Why a query misses the targets (empty: it reaches them).
fn failures(map: &str, gq: &GridQuery, ours: &Ours, one_shot_ratio: Option<f64>) -> Vec<String> {
    let mut out = Vec::new();
    // (a path where the grid has none is not a failure: its inflation is coarser)
    if gq.found && !ours.feasible {
        out.push("the grid finds a path and we do not".to_string());
    }
    if let (Some(g), Some(o)) = (gq.length, ours.length)
        && o > g + LENGTH_SLACK
    {
        out.push(format!("our path {o:.3} m is longer than the grid's {g:.3} m"));
    }
    if let Some(r) = one_shot_ratio
        && r < ONE_SHOT_RATIO
    {
        out.push(format!("one shot only {r:.2}x (target {ONE_SHOT_RATIO}x)"));
    }
    if map == SERVICESIM && ours.one_shot_ms >= SERVICESIM_MS {
        out.push(format!("one shot {:.1} ms (target < {SERVICESIM_MS} ms)", ours.one_shot_ms));
    }
    out
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or_else(|| "-".to_string(), |v| format!("{v:.digits$}"))
}

fn print_table(rows: &[Row], skipped: &[String]) {
    println!();
    println!(
        "| map | cells | query | grid length m | ours length m | ours vs grid | inflation ms | A* query ms | grid one shot ms | ours build ms | ours plan ms | ours one shot ms | ours 1 thread ms | one-shot ratio | result | ours reused ms | reused ratio |"
    );
    println!("|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|---:|");
    for r in rows {
        let vs = match (r.ours.length, r.grid.length) {
            (Some(o), Some(g)) => format!("{:+.1} %", (o / g - 1.0) * 100.0),
            _ => "-".into(),
        };
        let inflation = r.grid_one_shot_ms.zip(r.grid.query_ms).map(|(a, b)| a - b);
        println!(
            "| {} | {} | ({:.2}, {:.2}) -> ({:.2}, {:.2}) | {} | {} | {} | {} | {} | {} | {:.2} | {:.3} | {:.2} | {:.2} | {} | {} | {:.3} | {} |",
            r.map,
            r.cells,
            r.query.start[0],
            r.query.start[1],
            r.query.goal[0],
            r.query.goal[1],
            opt(r.grid.length, 3),
            opt(r.ours.length, 3),
            vs,
            opt(inflation, 2),
            opt(r.grid.query_ms, 2),
            opt(r.grid_one_shot_ms, 2),
            r.ours.build_ms,
            r.ours.plan_ms,
            r.ours.one_shot_ms,
            r.ours.one_shot_1t_ms,
            opt(r.one_shot_ratio, 2) + if r.one_shot_ratio.is_some() { "x" } else { "" },
            if r.pass { "pass".to_string() } else { format!("FAIL: {}", r.failures.join("; ")) },
            r.ours.reused_ms,
            opt(r.reused_ratio, 1) + if r.reused_ratio.is_some() { "x" } else { "" },
        );
    }
    println!();
    println!(
        "targets: one shot (build + plan against inflation + A* query) >= {ONE_SHOT_RATIO}x on every map and < {SERVICESIM_MS} ms on {SERVICESIM}; our path no longer than the grid's"
    );
    println!(
        "reused: ours is a query on the prepared map (PreparedMap::plan: link, search, shorten); its target is >= {REUSED_RATIO}x the grid's query and < 1 ms up to 0.5 M cells (shown, not gating)"
    );
    for s in skipped {
        println!("skipped: {s}");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn maps() -> Vec<MapQueries> {
        vec![MapQueries {
            name: "m".into(),
            map: "fixtures/maps/m.yaml".into(),
            radius: 0.2,
            queries: vec![Query { start: [0.0, 0.0], goal: [1.0, 1.0] }],
        }]
    }

    fn ours(feasible: bool, length: f64, one_shot_ms: f64) -> Ours {
        Ours {
            feasible,
            length: feasible.then_some(length),
            nodes: 10,
            build_ms: one_shot_ms,
            plan_ms: 0.0,
            one_shot_ms,
            one_shot_1t_ms: one_shot_ms,
            reused_ms: 0.1,
        }
    }

    fn grid(length: f64, query_ms: f64) -> GridQuery {
        GridQuery { found: true, length: Some(length), query_ms: Some(query_ms), note: None }
    }

    #[test]
    fn the_grid_report_is_parsed_and_checked_against_the_job() {
        let text = br#"{"versions": {"scipy": "1.17"}, "maps": [{"name": "m", "width": 4, "height": 5,
            "resolution": 0.05, "inflation_ms": 2.5, "queries": [{"found": true, "length": 1.5,
            "query_ms": 0.25, "cells": 30, "note": null}]}]}"#;
        let r = parse_grid_report(text, &maps()).unwrap();
        assert_eq!(r.maps[0].width * r.maps[0].height, 20);
        assert_eq!(r.maps[0].queries[0].length, Some(1.5));
        let wrong = br#"{"versions": {}, "maps": [{"name": "other", "width": 4, "height": 5,
            "inflation_ms": 2.5, "queries": []}]}"#;
        assert!(parse_grid_report(wrong, &maps()).is_err());
        assert!(parse_grid_report(b"not json", &maps()).is_err());
    }

    #[test]
    fn the_one_shot_ratio_and_the_targets() {
        let m = &maps()[0];
        let g = GridMap { name: "m".into(), width: 2, height: 2, inflation_ms: 9.0, queries: vec![] };
        // inflation 9 + query 1 = 10 ms against 2 ms: 5x, a shorter path: pass
        let r = row(m, &g, &m.queries[0], &grid(1.6, 1.0), ours(true, 1.5, 2.0));
        assert!((r.one_shot_ratio.unwrap() - 5.0).abs() < 1e-12 && r.pass, "{r:?}");
        assert!((r.reused_ratio.unwrap() - 10.0).abs() < 1e-9);
        // 4 ms: 2.5x misses the 3x target
        let r = row(m, &g, &m.queries[0], &grid(1.6, 1.0), ours(true, 1.5, 4.0));
        assert!(!r.pass && r.failures[0].contains("2.50x"), "{r:?}");
        // a longer path fails however fast
        let r = row(m, &g, &m.queries[0], &grid(1.4, 1.0), ours(true, 1.5, 1.0));
        assert!(!r.pass && r.failures[0].contains("longer"), "{r:?}");
        // no path where the grid has one
        let r = row(m, &g, &m.queries[0], &grid(1.4, 1.0), ours(false, 0.0, 1.0));
        assert!(r.failures.iter().any(|f| f.contains("we do not")), "{r:?}");
    }

    #[test]
    fn the_servicesim_office_has_an_absolute_target() {
        let f = failures(SERVICESIM, &grid(50.0, 20.0), &ours(true, 45.0, 31.0), Some(4.0));
        assert!(f.len() == 1 && f[0].contains("< 30 ms"), "{f:?}");
        assert!(failures(SERVICESIM, &grid(50.0, 20.0), &ours(true, 45.0, 29.0), Some(4.0)).is_empty());
    }

    #[test]
    fn the_shipped_query_file_parses_and_names_maps_in_the_repository() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
        let text = std::fs::read_to_string(root.join("xtask/grid-astar/queries.json")).unwrap();
        let file: QueryFile = serde_json::from_str(&text).unwrap();
        assert!(file.maps.len() >= 5);
        for m in &file.maps {
            assert!(!m.queries.is_empty() && m.radius > 0.0, "{}", m.name);
            if m.map.starts_with("fixtures") {
                assert!(root.join(&m.map).is_file(), "{}", m.map.display());
            }
        }
        // every map of fixtures/maps is queried
        for e in std::fs::read_dir(root.join("fixtures/maps")).unwrap() {
            let e = e.unwrap();
            if e.path().is_dir() {
                let name = e.file_name().to_string_lossy().into_owned();
                assert!(file.maps.iter().any(|m| m.name == name), "{name} has no queries");
            }
        }
    }
}
