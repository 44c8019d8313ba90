//! `cargo xtask peer`: actgraph and the Python peer (`../shared/peers/python`,
//! scipy Voronoi + shapely + networkx) side by side, checking results as well
//! as time.
//!
//! **Timing: both sides the same way, as cold processes.** For every scene,
//! interleaved, the peer's `baseline.py plan SCENE --json` and our release
//! binary's `actgraph plan SCENE --method geometric --json` are each started
//! `--repeat` times as fresh processes, and each reports its own in-process
//! timer over the same span: `timing_ms.build`, from the parsed scene (map
//! decoded) to the finished graph. The minimum over the runs is kept.
//! Interpreter start-up, imports and file parsing are outside the span on
//! both sides. `timing_ms.plan` is shown but not comparable: the peer's is
//! one networkx Dijkstra, ours the any-angle search with path shortening.
//!
//! **Results are checked, not only time.** A scene fails (exit 1) when
//! * the two sides disagree on feasibility (exit 0 with a path against exit 3
//!   without one), or our side refuses a scene the peer accepts;
//! * our cost is more than 10 % above the peer's `smoothed_path` cost (its
//!   graph path shortened by line of sight with the same sweep test, the
//!   like-for-like figure: ours is after any-angle search and shortening),
//!   or more than 10 % above the exact shortest path of the disc
//!   (`tools/exact_check.py` of the peer: a visibility graph in the grown
//!   obstacle space, computed once per scene with a time limit,
//!   `--reference-timeout`; scenes with a map or without bounds have none);
//! * our cost is more than 1 % *below* the exact reference (a path that cuts
//!   through an obstacle);
//! * the build ratio (peer over ours) is below the target of 20x.
//!
//! The peer's raw graph-path cost is shown beside its smoothed one.
//!
//! The multimodal potential field is compared the same way (not gating):
//! the peer's `baseline.py field SCENE --json` against our `actgraph field
//! SCENE --json`, both cold processes reporting `timing_ms.field` (the
//! obstacle potential and the people terms), ours once with
//! `RAYON_NUM_THREADS=1` (the judged one-core time: the peer's numpy runs on
//! one core, target 10x) and once as the CLI runs by default (both cores for
//! large grids). The minima are compared by position and by value: our
//! field at the peer's minimum cell against our minimum (0 when the two
//! cells tie), from one untimed in-process evaluation. `--no-field` leaves it
//! out.
//!
//! The peer runs in a virtual environment (default `target/peer-venv`),
//! created with `python3 -m venv` and `pip install -r requirements.txt`
//! when it is missing. Our binary is built first with `cargo build
//! --release -p actgraph-cli`.
//!
//! `--grid-astar` runs the other side by side instead: scipy inflation and
//! the C++ grid A* pyastar2d against our build + plan on the real ROS maps'
//! start/goal queries, one shot and reused (`peer/grid_astar.rs`).
//!
//! Timings need optimised code: a debug build of the xtask (what the
//! `cargo xtask` alias runs) starts the release build of itself and
//! hands the job to it.

mod grid_astar;

use actgraph_builder::{Method, MovementSettings};
use actgraph_hri::field::{Field, evaluate_parallel};
use actgraph_hri::{HriSetup, ModelRegistry};
use actgraph_scene::{LoadOptions, Scene, SubsystemRegistry, load_scene, parse_scene_str};
use anyhow::{Context, bail};
use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The build-time target: the peer's `timing_ms.build` over ours.
const TARGET_RATIO: f64 = 20.0;
/// The field target of issue 5 (shown, not gating).
const FIELD_TARGET_RATIO: f64 = 10.0;
/// Our cost may be at most this fraction above the peer's smoothed cost and
/// above the exact reference.
const COST_TOLERANCE: f64 = 0.10;
/// Our cost more than this fraction below the exact reference means a path
/// through an obstacle (the reference's polygonised circles make it at most
/// a few millimetres short of the true optimum).
const BELOW_REFERENCE_TOLERANCE: f64 = 0.01;

/// Arguments of `cargo xtask peer`.
#[derive(Debug, clap::Args)]
pub(crate) struct PeerArgs {
    /// Folder of scenes (`*.json`, `*.yaml`). Default: the peer's scaling
    /// scenes, its occupancy examples and `fixtures/scenes/small-house.json`.
    #[arg(long)]
    pub(crate) scenes: Option<PathBuf>,
    /// Cold runs per scene and side; the minimum time is kept.
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..))]
    pub(crate) repeat: u32,
    /// Also write the results to this JSON file.
    #[arg(long)]
    pub(crate) json: Option<PathBuf>,
    /// The peer's Python virtual environment (created when missing).
    /// Default: `target/peer-venv`.
    #[arg(long)]
    pub(crate) venv: Option<PathBuf>,
    /// Leave out the potential-field comparison.
    #[arg(long)]
    pub(crate) no_field: bool,
    /// Seconds the exact reference (`tools/exact_check.py`) may take per
    /// scene; 0 leaves it out. Larger scenes are too slow for its all-pairs
    /// visibility test and go without it.
    #[arg(long, default_value_t = 20)]
    pub(crate) reference_timeout: u64,
    /// Instead of the Python peer: scipy inflation + pyastar2d (C++ grid
    /// A*) against our build + plan on the real ROS maps' queries
    /// (`grid_astar.rs`; `--repeat`, `--json` and `--venv` apply, the venv
    /// default being `target/grid-astar-venv`).
    #[arg(long)]
    pub(crate) grid_astar: bool,
    /// The query file of `--grid-astar`. Default: `xtask/grid-astar/queries.json`.
    #[arg(long, requires = "grid_astar")]
    pub(crate) queries: Option<PathBuf>,
}

/// Both sides of the field comparison on one scene.
#[derive(Debug, Clone, Serialize)]
struct FieldRow {
    /// Grid `[width, height]` (ours; the peer's shape is `[ny, nx]`).
    cells: [usize; 2],
    peer_ms: f64,
    /// Ours with `RAYON_NUM_THREADS=1`.
    ours_ms: f64,
    /// Of `ours_ms` (the same run): the obstacle potential and the people
    /// terms; and the model tables before them (outside `timing_ms.field`).
    ours_parts_ms: [f64; 3],
    /// Ours as the CLI runs by default (both cores for large grids).
    ours_cli_ms: f64,
    /// Peer over ours on one core (the judged ratio).
    ratio: f64,
    /// Peer over ours as the CLI runs by default.
    ratio_cli: f64,
    pass: bool,
    /// Distance between the two minima (m).
    minimum_offset: Option<f64>,
    peer_minimum: Option<[f64; 2]>,
    ours_minimum: [f64; 2],
    peer_minimum_value: Option<f64>,
    ours_minimum_value: f64,
    /// Our field at the peer's minimum cell less our minimum (0: a tie).
    ours_at_peer_minimum_gap: Option<f64>,
    /// How a map entered our obstacle term (`None`, `Exact`, `Estimate`).
    map_term: String,
}

/// What the peer reported (minimum times over the runs).
#[derive(Debug, Clone, Serialize)]
struct PeerResult {
    exit: i32,
    feasible: bool,
    sites: Option<u64>,
    nodes: u64,
    edges: u64,
    /// The graph path's cost.
    cost: Option<f64>,
    /// The graph path shortened by line of sight (`smoothed_path.cost`).
    smoothed_cost: Option<f64>,
    build_ms: f64,
    plan_ms: f64,
}

/// What our binary reported (minimum times over the runs).
#[derive(Debug, Clone, Serialize)]
struct OurResult {
    exit: i32,
    feasible: bool,
    /// Boundary samples of the GVD (from one untimed in-process build).
    sites: Option<usize>,
    nodes: u64,
    edges: u64,
    /// The best strategy's cost (after any-angle search and shortening).
    cost: Option<f64>,
    build_ms: f64,
    plan_ms: f64,
}

/// The exact shortest path of the disc, or why there is none.
#[derive(Debug, Clone, Serialize)]
struct Reference {
    cost: Option<f64>,
    note: Option<String>,
}

/// One compared scene.
#[derive(Debug, Clone, Serialize)]
struct Row {
    scene: String,
    path: PathBuf,
    peer: PeerResult,
    ours: OurResult,
    reference: Reference,
    /// Peer build over ours.
    ratio: f64,
    /// The build ratio reaches the target.
    time_pass: bool,
    /// Feasibility and cost agree (`failures` is empty).
    results_pass: bool,
    pass: bool,
    /// Why the results do not agree.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    failures: Vec<String>,
    /// The field comparison, when both sides computed it.
    field: Option<FieldRow>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    notes: Vec<String>,
}

/// A scene left out, and why; `fails` when it was our side that failed.
#[derive(Debug, Clone, Serialize)]
struct Skipped {
    scene: PathBuf,
    reason: String,
    fails: bool,
}

/// The whole run, as written by `--json`.
#[derive(Debug, Serialize)]
struct Report {
    unix_time: u64,
    repeat: u32,
    timing: &'static str,
    target_ratio: f64,
    cost_tolerance: f64,
    load_before: Option<[f64; 3]>,
    load_after: Option<[f64; 3]>,
    rows: Vec<Row>,
    skipped: Vec<Skipped>,
    field_target_ratio: f64,
}

/// How both sides are timed, for the table and the JSON.
const TIMING: &str = "both sides as cold processes, each reporting its in-process timing_ms \
    (build: parsed scene to finished graph); minimum over the runs";

pub(crate) fn run(root: &Path, args: &PeerArgs) -> anyhow::Result<bool> {
    if args.grid_astar {
        return grid_astar::run(root, args);
    }
    if cfg!(debug_assertions) {
        return rerun_release(root);
    }
    let peer = root.join("../shared/peers/python");
    let peer = std::fs::canonicalize(&peer).unwrap_or(peer);
    if !peer.join("baseline.py").is_file() {
        bail!("the Python peer is not there: {} has no baseline.py", peer.display());
    }
    let venv = args.venv.clone().unwrap_or_else(|| root.join("target/peer-venv"));
    let needs = VenvNeeds {
        label: "peer",
        requirements: peer.join("requirements.txt"),
        imports: "import numpy, scipy, shapely, networkx",
        packages: "numpy, scipy, shapely and networkx",
    };
    let python = ensure_venv(&needs, &venv)?;
    let ours = our_binary(root)?;
    let scenes = scene_list(root, &peer, args.scenes.as_deref())?;
    if scenes.is_empty() {
        bail!("no scenes to compare");
    }
    let reg = SubsystemRegistry::from_inventory().context("the subsystem registry")?;
    let models = if args.no_field {
        None
    } else {
        Some(ModelRegistry::from_inventory().map_err(|e| anyhow::anyhow!("the model registry: {e}"))?)
    };
    let repeat = args.repeat;
    let per_scene = u64::from(repeat) * if models.is_some() { 2 } else { 1 };
    let load_before = load_average();
    let cpu_before = cpu_times();
    if let Some(l) = load_before {
        println!("load average before: {:.2} {:.2} {:.2}", l[0], l[1], l[2]);
    }
    let scratch = root.join("target/peer-scenes");

    let bar = ProgressBar::new(scenes.len() as u64 * per_scene);
    bar.set_style(
        ProgressStyle::with_template("{bar:30} {pos}/{len} runs  {elapsed_precise}  {msg}")
            .expect("a valid template"),
    );
    let mut rows = Vec::new();
    let mut skipped = Vec::new();
    for path in &scenes {
        let name = path.file_stem().unwrap_or_default().to_string_lossy().into_owned();
        let side = Sides {
            python: &python,
            peer: &peer,
            ours: &ours,
            scratch: &scratch,
            repeat,
            bar: &bar,
            reference_timeout: Duration::from_secs(args.reference_timeout),
        };
        let done = bar.position();
        match compare(&side, path, &name, &reg, models.as_ref()) {
            Ok(row) => rows.push(row),
            Err(skip) => {
                let fails = matches!(skip, Skip::Ours(_));
                let reason = skip.reason();
                bar.println(format!("note: skipping {name}: {reason}"));
                skipped.push(Skipped { scene: path.clone(), reason, fails });
            }
        }
        bar.set_position(done + per_scene);
    }
    bar.finish_and_clear();
    let load_after = load_average();
    let steal = steal_share(cpu_before, cpu_times());

    print_tables(&rows, &skipped, repeat, models.is_some());
    if let Some(l) = load_after {
        println!("load average after: {:.2} {:.2} {:.2}", l[0], l[1], l[2]);
    }
    report_steal(steal);
    let busy = load_before.into_iter().chain(load_after).any(|l| l[0] > 1.0);
    if busy {
        println!("the machine was busy (1-minute load above 1.0): these numbers are preliminary");
    }
    let timed = rows.iter().filter(|r| r.time_pass).count();
    let agreed = rows.iter().filter(|r| r.results_pass).count();
    let ours_failed = skipped.iter().filter(|s| s.fails).count();
    println!("{timed} of {} scenes reach the {TARGET_RATIO}x build target", rows.len());
    println!(
        "{agreed} of {} scenes agree on results (feasibility; cost within {:.0} % of the peer's smoothed path and the exact reference)",
        rows.len(),
        COST_TOLERANCE * 100.0
    );
    if ours_failed > 0 {
        println!("{ours_failed} scenes failed on our side (see `skipped` above)");
    }

    if let Some(file) = &args.json {
        let report = Report {
            unix_time: unix_time(),
            repeat,
            timing: TIMING,
            target_ratio: TARGET_RATIO,
            cost_tolerance: COST_TOLERANCE,
            load_before,
            load_after,
            rows: rows.clone(),
            skipped,
            field_target_ratio: FIELD_TARGET_RATIO,
        };
        let text = serde_json::to_string_pretty(&report)?;
        std::fs::write(file, text + "\n").with_context(|| format!("writing {}", file.display()))?;
        println!("wrote {}", file.display());
    }
    Ok(!rows.is_empty() && rows.iter().all(|r| r.pass) && ours_failed == 0)
}

/// Builds our release binary and returns its path.
pub(crate) fn our_binary(root: &Path) -> anyhow::Result<PathBuf> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    println!("ours: cargo build --release -q -p actgraph-cli");
    let status = Command::new(cargo)
        .args(["build", "--release", "-q", "-p", "actgraph-cli"])
        .current_dir(root)
        .status()
        .context("cannot start cargo to build the actgraph binary")?;
    if !status.success() {
        bail!("building the actgraph binary failed ({status})");
    }
    let target = std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| root.join("target"), PathBuf::from);
    let bin = target.join("release/actgraph");
    if !bin.is_file() {
        bail!("no actgraph binary at {}", bin.display());
    }
    Ok(bin)
}

/// Runs the job again in the release build of the xtask (timings of a
/// debug build mean little) and returns its verdict.
fn rerun_release(root: &Path) -> anyhow::Result<bool> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let rest: Vec<String> = std::env::args().skip(1).collect();
    println!(
        "peer: timings need optimised code; running `cargo run --release -q -p xtask -- {}`",
        rest.join(" ")
    );
    let status = Command::new(cargo)
        .args(["run", "--release", "-q", "-p", "xtask", "--"])
        .args(&rest)
        .current_dir(root)
        .status()
        .context("cannot start cargo for the release build")?;
    match status.code() {
        Some(0) => Ok(true),
        Some(1) => Ok(false),
        _ => bail!("the release run failed ({status})"),
    }
}

/// The machine's CPU time counters so far (Linux `/proc/stat`, all CPUs):
/// user, nice, system, idle, iowait, irq, softirq, steal, in clock ticks.
pub(crate) fn cpu_times() -> Option<[u64; 8]> {
    parse_cpu_times(&std::fs::read_to_string("/proc/stat").ok()?)
}

/// The first (`cpu`) line of a `/proc/stat` text.
fn parse_cpu_times(text: &str) -> Option<[u64; 8]> {
    let line = text.lines().find(|l| l.starts_with("cpu "))?;
    let mut it = line.split_whitespace().skip(1).map(|v| v.parse::<u64>().ok());
    let mut out = [0u64; 8];
    for v in &mut out {
        *v = it.next()??;
    }
    Some(out)
}

/// The share of the CPU time between two [`cpu_times`] that the host of a
/// virtual machine took for others (steal): a run with more than a few
/// per cent of it was measured on a machine slower than it looks, by up to
/// that share, whatever the load average says.
pub(crate) fn steal_share(before: Option<[u64; 8]>, after: Option<[u64; 8]>) -> Option<f64> {
    let (b, a) = (before?, after?);
    let total: u64 = a.iter().zip(&b).map(|(x, y)| x.saturating_sub(*y)).sum();
    (total > 0).then(|| a[7].saturating_sub(b[7]) as f64 / total as f64)
}

/// Prints the steal share of a run, with a warning when it makes the run's
/// times untrustworthy (more than [`STEAL_LIMIT`]).
pub(crate) fn report_steal(steal: Option<f64>) {
    let Some(s) = steal else { return };
    println!("CPU time taken by the host (steal) during the run: {:.1} %", 100.0 * s);
    if s > STEAL_LIMIT {
        println!(
            "the host took more than {:.0} % of the CPU time: the times are slower than this machine is, and not comparable with other runs",
            100.0 * STEAL_LIMIT
        );
    }
}

/// The steal share above which a run's times are not to be quoted.
const STEAL_LIMIT: f64 = 0.05;

/// The 1-, 5- and 15-minute load averages (Linux).
fn load_average() -> Option<[f64; 3]> {
    let text = std::fs::read_to_string("/proc/loadavg").ok()?;
    let mut it = text.split_whitespace().map(|s| s.parse::<f64>().ok());
    Some([it.next()??, it.next()??, it.next()??])
}

/// Seconds since the Unix epoch (0 if the clock is before it), for the reports.
pub(crate) fn unix_time() -> u64 {
    std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map(|d| d.as_secs()).unwrap_or(0)
}

/// What a Python virtual environment is for: the name in its messages,
/// its `requirements.txt`, the import line that proves it works, and the
/// packages named in the error.
pub(crate) struct VenvNeeds<'a> {
    /// `peer`, `grid`: the prefix of every line printed.
    pub(crate) label: &'a str,
    /// The requirements file pip installs.
    pub(crate) requirements: PathBuf,
    /// The import statement checked with `python -c`.
    pub(crate) imports: &'a str,
    /// The packages in words, for messages.
    pub(crate) packages: &'a str,
}

/// Whether `imports` works with `python`.
fn imports_ok(python: &Path, imports: &str) -> bool {
    Command::new(python).args(["-c", imports]).output().is_ok_and(|o| o.status.success())
}

/// Finds the virtual environment `venv`, or creates it and installs
/// `needs.requirements` (printing each step and pip's own progress);
/// returns its python.
pub(crate) fn ensure_venv(needs: &VenvNeeds<'_>, venv: &Path) -> anyhow::Result<PathBuf> {
    let (label, req) = (needs.label, &needs.requirements);
    let python = venv.join("bin/python");
    if python.exists() && imports_ok(&python, needs.imports) {
        println!("{label}: using the virtual environment {}", venv.display());
        return Ok(python);
    }
    if !python.exists() {
        println!("{label}: [1/2] creating a virtual environment: python3 -m venv {}", venv.display());
        let status = Command::new("python3").args(["-m", "venv"]).arg(venv).status().with_context(|| {
            format!("cannot run python3: the {label} side needs Python 3 with the venv module")
        })?;
        if !status.success() {
            bail!(
                "`python3 -m venv {}` failed ({status}); install Python's venv module (Debian: python3-venv)",
                venv.display()
            );
        }
    }
    println!(
        "{label}: [2/2] installing its requirements ({}): {} -m pip install -r {}",
        needs.packages,
        python.display(),
        req.display()
    );
    let status = Command::new(&python)
        .args(["-m", "pip", "install", "--disable-pip-version-check", "--progress-bar", "on", "-r"])
        .arg(req)
        .status()
        .context("cannot run pip in the virtual environment")?;
    if !status.success() || !imports_ok(&python, needs.imports) {
        bail!(
            "pip could not install {} ({status}; see pip's output above); install it by hand with \
             `{} -m pip install -r {}`, or pass --venv with an environment that has {}",
            req.display(),
            python.display(),
            req.display(),
            needs.packages
        );
    }
    println!("{label}: the virtual environment is ready");
    Ok(python)
}

/// Sort key `(L, N, name)` of `room-L{L}-n{N}`; other names sort after the rooms.
fn room_key(p: &Path) -> (u32, u32, String) {
    let stem = p.file_stem().unwrap_or_default().to_string_lossy().into_owned();
    let num = |tag: &str| {
        stem.split('-')
            .find_map(|part| part.strip_prefix(tag).and_then(|n| n.parse().ok()))
            .unwrap_or(u32::MAX)
    };
    (num("L"), num("n"), stem.clone())
}

/// Scene files of a folder, rooms by size first.
fn scenes_in(dir: &Path) -> anyhow::Result<Vec<PathBuf>> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .with_context(|| format!("reading {}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "json" || x == "yaml" || x == "yml"))
        .collect();
    v.sort_by_key(|p| room_key(p));
    Ok(v)
}

/// The scenes to compare.
fn scene_list(root: &Path, peer: &Path, dir: Option<&Path>) -> anyhow::Result<Vec<PathBuf>> {
    if let Some(dir) = dir {
        return scenes_in(dir);
    }
    let mut v = scenes_in(&peer.join("scenes"))?;
    // the occupancy folder also holds the maps' YAML files: only the scenes
    v.extend(
        scenes_in(&peer.join("examples/occupancy"))?
            .into_iter()
            .filter(|p| p.extension().is_some_and(|x| x == "json")),
    );
    v.push(root.join("fixtures/scenes/small-house.json"));
    Ok(v)
}

/// Loads a scene for us. A JSON scene whose knowledge cannot be read is
/// loaded without it (the geometric build never reads knowledge, and the
/// peer ignores it too); the note says so, and the stripped scene is what
/// our binary is run on too.
/// Our movement graph of a scene, as `actgraph graph --method geometric` builds it.
fn ours_build(scene: &Scene, movement: &MovementSettings) -> Result<actgraph::Built, actgraph::Error> {
    let mut planner = actgraph::Planner::builtin()?;
    planner.movement = movement.clone();
    planner.session(scene.clone())?.build(Method::Geometric)
}

fn load_ours(path: &Path, reg: &SubsystemRegistry) -> Result<(Scene, Option<String>), String> {
    let opts = LoadOptions { subsystems: reg, check_positions: true };
    match load_scene(path, &opts) {
        Ok(s) => Ok((s, None)),
        Err(e) if e.field.starts_with("knowledge") && path.extension().is_some_and(|x| x == "json") => {
            let v = without_knowledge(path)?;
            let scene =
                parse_scene_str(&v.to_string(), false, path, &opts).map_err(|e| format!("ours: {e}"))?;
            Ok((scene, Some(format!("ours without its knowledge ({})", e.message))))
        }
        Err(e) => Err(format!("ours: {e}")),
    }
}

/// The JSON scene without its `knowledge` member.
fn without_knowledge(path: &Path) -> Result<serde_json::Value, String> {
    let text = std::fs::read_to_string(path).map_err(|e| e.to_string())?;
    let mut v: serde_json::Value = serde_json::from_str(&text).map_err(|e| e.to_string())?;
    if let Some(o) = v.as_object_mut() {
        o.remove("knowledge");
    }
    Ok(v)
}

/// The scene file our binary reads: the scene itself, or (when its
/// knowledge had to go) a copy without it in `scratch`, with the map path
/// made absolute.
fn scene_for_binary(path: &Path, stripped: bool, scratch: &Path) -> Result<PathBuf, String> {
    if !stripped {
        return Ok(path.to_path_buf());
    }
    let mut v = without_knowledge(path)?;
    let folder = path.parent().unwrap_or(Path::new("."));
    if let Some(occ) = v.get("occupancy").and_then(serde_json::Value::as_str) {
        let abs = std::fs::canonicalize(folder.join(occ)).map_err(|e| format!("{occ}: {e}"))?;
        v["occupancy"] = serde_json::Value::String(abs.to_string_lossy().into_owned());
    }
    std::fs::create_dir_all(scratch).map_err(|e| format!("{}: {e}", scratch.display()))?;
    let out = scratch.join(path.file_name().unwrap_or_default());
    std::fs::write(&out, v.to_string()).map_err(|e| format!("{}: {e}", out.display()))?;
    Ok(out)
}

/// The programs, the repeat count, the progress bar and the reference's
/// time limit.
struct Sides<'a> {
    python: &'a Path,
    peer: &'a Path,
    ours: &'a Path,
    scratch: &'a Path,
    repeat: u32,
    bar: &'a ProgressBar,
    reference_timeout: Duration,
}

/// Why a scene was not compared: the peer failed (left out), or our side
/// failed (left out and counted as a failure).
enum Skip {
    Peer(String),
    Ours(String),
}

impl Skip {
    fn reason(&self) -> String {
        match self {
            Skip::Peer(r) => r.clone(),
            Skip::Ours(r) => format!("ours: {r}"),
        }
    }
}

/// One run of a peer command (`plan` or `field`) with `--json`; exit 0 and
/// (for `plan`) exit 3, no path, give a report.
fn run_peer(side: &Sides<'_>, command: &str, scene: &Path) -> Result<serde_json::Value, String> {
    let mut cmd = Command::new(side.python);
    cmd.arg(side.peer.join("baseline.py"))
        .arg(command)
        .arg(scene)
        .arg("--json")
        .current_dir(side.peer)
        // these slow a current numpy down (see the machine notes); for this run only
        .env_remove("OPENBLAS_CORETYPE")
        .env_remove("OPENBLAS_L2_SIZE");
    json_of(cmd, &format!("the peer's {command}"), command == "plan")
}

/// One run of our binary with `args`; exit 0 and (for `plan`) exit 3 give a
/// report. `one_core` sets `RAYON_NUM_THREADS=1`.
fn run_ours(
    side: &Sides<'_>,
    args: &[&str],
    scene: &Path,
    one_core: bool,
) -> Result<serde_json::Value, String> {
    let mut cmd = Command::new(side.ours);
    cmd.arg(args[0]).arg(scene).args(&args[1..]);
    if one_core {
        cmd.env("RAYON_NUM_THREADS", "1");
    }
    json_of(cmd, &format!("actgraph {}", args[0]), args[0] == "plan")
}

/// Runs `cmd` and parses its stdout as JSON, with its exit code added as
/// `exit`; exit 3 counts as a report when `exit_3_reports`.
fn json_of(mut cmd: Command, what: &str, exit_3_reports: bool) -> Result<serde_json::Value, String> {
    let out = cmd.output().map_err(|e| format!("cannot run {what}: {e}"))?;
    let code = out.status.code().unwrap_or(-1);
    if code != 0 && !(code == 3 && exit_3_reports) {
        let err = String::from_utf8_lossy(&out.stderr);
        let last = err.lines().rev().find(|l| !l.trim().is_empty()).unwrap_or("no message");
        return Err(format!("{what} exits {code}: {last}"));
    }
    let mut v: serde_json::Value =
        serde_json::from_slice(&out.stdout).map_err(|e| format!("{what}: the JSON does not parse: {e}"))?;
    if let Some(o) = v.as_object_mut() {
        o.insert("exit".into(), code.into());
    }
    Ok(v)
}

fn num(v: &serde_json::Value, pointer: &str) -> Option<f64> {
    v.pointer(pointer).and_then(serde_json::Value::as_f64)
}

fn count(v: &serde_json::Value, pointer: &str) -> Option<u64> {
    v.pointer(pointer).and_then(serde_json::Value::as_u64)
}

/// The cost of the strategy `best` names, if any.
fn best_cost(v: &serde_json::Value) -> Option<f64> {
    let best = v.get("best")?.as_u64()?;
    v.get("strategies")?.as_array()?.iter().find(|s| s["id"].as_u64() == Some(best))?.get("cost")?.as_f64()
}

fn peer_plan(v: &serde_json::Value) -> Result<PeerResult, String> {
    let exit = count(v, "/exit").unwrap_or(0) as i32;
    let cost = best_cost(v);
    Ok(PeerResult {
        exit,
        feasible: exit == 0 && cost.is_some(),
        sites: count(v, "/stats/sites"),
        nodes: count(v, "/graph/nodes").unwrap_or(0),
        edges: count(v, "/graph/edges").unwrap_or(0),
        cost,
        smoothed_cost: num(v, "/smoothed_path/cost"),
        build_ms: num(v, "/timing_ms/build").ok_or("the peer gave no timing_ms.build")?,
        plan_ms: num(v, "/timing_ms/plan").unwrap_or(f64::NAN),
    })
}

fn our_plan(v: &serde_json::Value) -> Result<OurResult, String> {
    let exit = count(v, "/exit").unwrap_or(0) as i32;
    let cost = best_cost(v);
    Ok(OurResult {
        exit,
        feasible: exit == 0 && cost.is_some(),
        sites: None,
        nodes: count(v, "/graph/nodes").unwrap_or(0),
        edges: count(v, "/graph/edges").unwrap_or(0),
        cost,
        build_ms: num(v, "/timing_ms/build").ok_or("actgraph gave no timing_ms.build")?,
        plan_ms: num(v, "/timing_ms/plan").unwrap_or(f64::NAN),
    })
}

/// The peer's exact reference (`tools/exact_check.py`'s `reference_cost`)
/// for one scene, within the time limit.
fn exact_reference(side: &Sides<'_>, scene: &Path) -> Reference {
    let none = |note: String| Reference { cost: None, note: Some(note) };
    if side.reference_timeout.is_zero() {
        return none("not computed (--reference-timeout 0)".into());
    }
    const SCRIPT: &str = "import json, sys\n\
        peer, scene = sys.argv[1], sys.argv[2]\n\
        sys.path.insert(0, peer + '/tools'); sys.path.insert(0, peer)\n\
        import baseline as bl, exact_check as ec\n\
        sc = bl.load_scene(scene, need_goal=True)\n\
        if sc.occupancy is not None or sc.bounds is None:\n    print(json.dumps({'skipped': 'a map or no bounds'}))\n\
        else:\n    c, n = ec.reference_cost(sc)\n    print(json.dumps({'cost': c, 'vertices': n}))\n";
    let child = Command::new(side.python)
        .arg("-c")
        .arg(SCRIPT)
        .arg(side.peer)
        .arg(scene)
        .current_dir(side.peer)
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn();
    let mut child = match child {
        Ok(c) => c,
        Err(e) => return none(format!("cannot run the exact reference: {e}")),
    };
    let t0 = Instant::now();
    loop {
        match child.try_wait() {
            Ok(Some(_)) => break,
            Ok(None) if t0.elapsed() > side.reference_timeout => {
                let _ = child.kill();
                let _ = child.wait();
                return none(format!("too slow (over {} s)", side.reference_timeout.as_secs()));
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(50)),
            Err(e) => return none(format!("the exact reference: {e}")),
        }
    }
    let out = match child.wait_with_output() {
        Ok(o) if o.status.success() => o,
        Ok(o) => return none(format!("the exact reference exits {}", o.status)),
        Err(e) => return none(format!("the exact reference: {e}")),
    };
    let v: serde_json::Value = match serde_json::from_slice(&out.stdout) {
        Ok(v) => v,
        Err(e) => return none(format!("the exact reference's output does not parse: {e}")),
    };
    match (v.get("cost").and_then(serde_json::Value::as_f64), v.get("skipped")) {
        (Some(c), _) => Reference { cost: Some(c), note: None },
        (None, Some(s)) => none(format!("none for a scene with {}", s.as_str().unwrap_or("?"))),
        (None, None) => none("no path in the exact reference".into()),
    }
}

/// What is wrong with our results next to the peer's and the reference.
fn result_failures(peer: &PeerResult, ours: &OurResult, reference: &Reference) -> Vec<String> {
    let mut out = Vec::new();
    if peer.feasible != ours.feasible {
        out.push(format!(
            "feasibility differs: the peer {} (exit {}), ours {} (exit {})",
            if peer.feasible { "finds a path" } else { "finds none" },
            peer.exit,
            if ours.feasible { "finds a path" } else { "finds none" },
            ours.exit
        ));
    }
    let Some(c) = ours.cost.filter(|_| ours.feasible) else { return out };
    let above = |what: &str, r: f64, out: &mut Vec<String>| {
        if c > r * (1.0 + COST_TOLERANCE) {
            out.push(format!(
                "cost {c:.3} is {:+.1} % against {what} {r:.3} (allowed: +{:.0} %)",
                (c / r - 1.0) * 100.0,
                COST_TOLERANCE * 100.0
            ));
        }
    };
    if let Some(s) = peer.smoothed_cost {
        above("the peer's smoothed path", s, &mut out);
    } else if let Some(p) = peer.cost {
        above("the peer's path", p, &mut out);
    }
    if let Some(r) = reference.cost {
        above("the exact reference", r, &mut out);
        if c < r * (1.0 - BELOW_REFERENCE_TOLERANCE) {
            out.push(format!(
                "cost {c:.3} is {:.1} % below the exact reference {r:.3}: a path through an obstacle?",
                (1.0 - c / r) * 100.0
            ));
        }
    }
    out
}

/// Both sides on one scene, `repeat` cold runs each, interleaved.
fn compare(
    side: &Sides<'_>,
    path: &Path,
    name: &str,
    reg: &SubsystemRegistry,
    models: Option<&ModelRegistry>,
) -> Result<Row, Skip> {
    let (scene, note) = load_ours(path, reg).map_err(Skip::Ours)?;
    let ours_scene = scene_for_binary(path, note.is_some(), side.scratch).map_err(Skip::Ours)?;
    let mut notes: Vec<String> = note.into_iter().collect();
    let (repeat, bar) = (side.repeat, side.bar);
    let mut best_peer: Option<PeerResult> = None;
    let mut best_ours: Option<OurResult> = None;
    for r in 0..repeat {
        bar.set_message(format!("{name}: peer plan {}/{repeat}", r + 1));
        let p = peer_plan(&run_peer(side, "plan", path).map_err(Skip::Peer)?).map_err(Skip::Peer)?;
        best_peer = Some(match best_peer {
            Some(b) if b.build_ms <= p.build_ms => PeerResult { plan_ms: b.plan_ms.min(p.plan_ms), ..b },
            Some(b) => PeerResult { plan_ms: b.plan_ms.min(p.plan_ms), ..p },
            None => p,
        });
        bar.set_message(format!("{name}: ours plan {}/{repeat}", r + 1));
        let args = ["plan", "--method", "geometric", "--json"];
        let o =
            our_plan(&run_ours(side, &args, &ours_scene, false).map_err(Skip::Ours)?).map_err(Skip::Ours)?;
        best_ours = Some(match best_ours {
            Some(b) if b.build_ms <= o.build_ms => OurResult { plan_ms: b.plan_ms.min(o.plan_ms), ..b },
            Some(b) => OurResult { plan_ms: b.plan_ms.min(o.plan_ms), ..o },
            None => o,
        });
        bar.inc(1);
    }
    let peer_r = best_peer.expect("at least one run");
    let mut ours = best_ours.expect("at least one run");
    // the sites count is not in the report: one untimed in-process build
    ours.sites = ours_build(&scene, &MovementSettings::default())
        .ok()
        .and_then(|b| b.graph.layers.first().map(|l| l.movement.gvd.sites));
    bar.set_message(format!("{name}: exact reference"));
    let reference = exact_reference(side, path);
    if let Some(n) = &reference.note {
        notes.push(format!("exact reference: {n}"));
    }
    let failures = result_failures(&peer_r, &ours, &reference);
    let ratio = peer_r.build_ms / ours.build_ms;
    let field = match models {
        None => None,
        Some(m) => match compare_field(side, path, &ours_scene, name, &scene, m) {
            Ok(f) => Some(f),
            Err(e) => {
                notes.push(format!("field not compared: {e}"));
                None
            }
        },
    };
    let (time_pass, results_pass) = (ratio >= TARGET_RATIO, failures.is_empty());
    Ok(Row {
        scene: name.to_string(),
        path: path.to_path_buf(),
        ratio,
        time_pass,
        results_pass,
        pass: time_pass && results_pass,
        failures,
        peer: peer_r,
        ours,
        reference,
        field,
        notes,
    })
}

/// Our field, evaluated once in this process (untimed) for the comparison
/// of the minima.
struct OurField {
    field: Field,
    map_term: String,
}

/// Our field from the parsed scene, as the CLI computes it.
fn field_ours(scene: &Scene, models: &ModelRegistry) -> Result<OurField, String> {
    let setup = HriSetup::new(scene, models).map_err(|e| format!("ours: {e}"))?;
    let kernel = setup.kernel();
    let po = setup.obstacle_potential();
    let field = evaluate_parallel(&po, &kernel, &setup.people, setup.w_s);
    Ok(OurField { field, map_term: format!("{:?}", po.map_term()) })
}

/// The field on one scene, `repeat` cold runs each side, interleaved.
fn compare_field(
    side: &Sides<'_>,
    path: &Path,
    ours_scene: &Path,
    name: &str,
    scene: &Scene,
    models: &ModelRegistry,
) -> Result<FieldRow, String> {
    let (repeat, bar) = (side.repeat, side.bar);
    let mut peer_ms = f64::INFINITY;
    let mut ours_ms = f64::INFINITY;
    let mut ours_cli_ms = f64::INFINITY;
    let mut ours_parts_ms = [f64::NAN; 3];
    let mut peer_min = None;
    let mut peer_value = None;
    let mut ours_report = None;
    let args = ["field", "--json"];
    for r in 0..repeat {
        bar.set_message(format!("{name}: peer field {}/{repeat}", r + 1));
        let v = run_peer(side, "field", path)?;
        peer_ms = peer_ms.min(num(&v, "/timing_ms/field").ok_or("the peer gave no timing_ms.field")?);
        peer_min = match (num(&v, "/minimum/position/0"), num(&v, "/minimum/position/1")) {
            (Some(x), Some(y)) => Some([x, y]),
            _ => None,
        };
        peer_value = num(&v, "/minimum/value");
        bar.set_message(format!("{name}: ours field {}/{repeat}", r + 1));
        let one = run_ours(side, &args, ours_scene, true)?;
        let t = num(&one, "/timing_ms/field").ok_or("actgraph gave no timing_ms.field")?;
        if t < ours_ms {
            ours_ms = t;
            ours_parts_ms = [
                num(&one, "/timing_ms/obstacles").unwrap_or(f64::NAN),
                num(&one, "/timing_ms/potential").unwrap_or(f64::NAN),
                num(&one, "/timing_ms/tables").unwrap_or(f64::NAN),
            ];
        }
        let cli = run_ours(side, &args, ours_scene, false)?;
        ours_cli_ms =
            ours_cli_ms.min(num(&cli, "/timing_ms/field").ok_or("actgraph gave no timing_ms.field")?);
        ours_report = Some(one);
        bar.inc(1);
    }
    let report = ours_report.ok_or("no run")?;
    let ours_min = [
        num(&report, "/minimum/position/0").ok_or("no minimum")?,
        num(&report, "/minimum/position/1").ok_or("no minimum")?,
    ];
    let cells = [
        count(&report, "/grid/width").unwrap_or(0) as usize,
        count(&report, "/grid/height").unwrap_or(0) as usize,
    ];
    // our field's values at the peer's minimum: one untimed evaluation in this process
    let ours = field_ours(scene, models)?;
    let f = &ours.field;
    let gap = peer_min.map(|p| {
        let (ix, iy) = f.grid.cell_of(&actgraph_geometry::Point::new(p[0], p[1]));
        f64::from(f.values[iy * f.grid.width + ix]) - f64::from(f.min_value())
    });
    let ratio = peer_ms / ours_ms;
    Ok(FieldRow {
        cells,
        peer_ms,
        ours_ms,
        ours_parts_ms,
        ours_cli_ms,
        ratio,
        ratio_cli: peer_ms / ours_cli_ms,
        pass: ratio >= FIELD_TARGET_RATIO,
        minimum_offset: peer_min.map(|p| (p[0] - ours_min[0]).hypot(p[1] - ours_min[1])),
        peer_minimum: peer_min,
        ours_minimum: ours_min,
        peer_minimum_value: peer_value,
        ours_minimum_value: num(&report, "/minimum/value").unwrap_or(f64::NAN),
        ours_at_peer_minimum_gap: gap,
        map_term: ours.map_term.clone(),
    })
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or_else(|| "none".to_string(), |v| format!("{v:.digits$}"))
}

/// `ours / other - 1` as a signed percentage, or `-`.
fn rel(ours: Option<f64>, other: Option<f64>) -> String {
    match (ours, other) {
        (Some(o), Some(p)) => format!("{:+.1} %", (o / p - 1.0) * 100.0),
        _ => "-".to_string(),
    }
}

fn print_tables(rows: &[Row], skipped: &[Skipped], repeat: u32, with_field: bool) {
    println!();
    println!("Timing: {TIMING} ({repeat} runs per side).");
    println!();
    println!("Graph build (peer: baseline.py plan; ours: actgraph plan --method geometric)");
    println!();
    println!(
        "| scene | sites peer / ours | peer nodes / edges | ours nodes / edges | peer build ms | ours build ms | ratio | target | time |"
    );
    println!("|---|---:|---:|---:|---:|---:|---:|---:|---|");
    for r in rows {
        println!(
            "| {} | {} / {} | {} / {} | {} / {} | {:.1} | {:.3} | {:.1}x | >= {TARGET_RATIO}x | {} |",
            r.scene,
            r.peer.sites.map_or("?".to_string(), |s| s.to_string()),
            r.ours.sites.map_or("?".to_string(), |s| s.to_string()),
            r.peer.nodes,
            r.peer.edges,
            r.ours.nodes,
            r.ours.edges,
            r.peer.build_ms,
            r.ours.build_ms,
            r.ratio,
            if r.time_pass { "pass" } else { "FAIL" }
        );
    }
    println!();
    println!(
        "Results: feasibility and path cost (metres); ours must be within +{:.0} % of the peer's smoothed path and the exact reference",
        COST_TOLERANCE * 100.0
    );
    println!();
    println!(
        "| scene | feasible peer / ours | peer path | peer smoothed | exact reference | ours | ours vs peer path | ours vs smoothed | ours vs reference | peer plan ms | ours plan ms | results |"
    );
    println!("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|");
    let yes = |b: bool| if b { "yes" } else { "no" };
    for r in rows {
        println!(
            "| {} | {} / {} | {} | {} | {} | {} | {} | {} | {} | {:.1} | {:.3} | {} |",
            r.scene,
            yes(r.peer.feasible),
            yes(r.ours.feasible),
            opt(r.peer.cost, 3),
            opt(r.peer.smoothed_cost, 3),
            opt(r.reference.cost, 3),
            opt(r.ours.cost, 3),
            rel(r.ours.cost, r.peer.cost),
            rel(r.ours.cost, r.peer.smoothed_cost),
            rel(r.ours.cost, r.reference.cost),
            r.peer.plan_ms,
            r.ours.plan_ms,
            if r.results_pass { "pass" } else { "FAIL" }
        );
    }
    if with_field {
        println!();
        println!(
            "Potential field (peer: baseline.py field, numpy on one core; ours: actgraph field with RAYON_NUM_THREADS=1 and as the CLI runs by default; both timing_ms.field)"
        );
        println!();
        println!(
            "| scene | grid | peer field ms | ours 1 core ms | ours: obstacles / potential (tables) ms | ratio (1 core) | ours CLI ms | ratio (CLI) | target | result | minima apart (m) | peer / ours minimum value | ours at peer's minimum - ours minimum |"
        );
        println!("|---|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|---:|---:|");
        for r in rows {
            let Some(f) = &r.field else { continue };
            println!(
                "| {} | {}x{} | {:.1} | {:.3} | {:.2} / {:.2} ({:.2}) | {:.1}x | {:.3} | {:.1}x | >= {FIELD_TARGET_RATIO}x | {} | {} | {} / {:.6} | {} |",
                r.scene,
                f.cells[0],
                f.cells[1],
                f.peer_ms,
                f.ours_ms,
                f.ours_parts_ms[0],
                f.ours_parts_ms[1],
                f.ours_parts_ms[2],
                f.ratio,
                f.ours_cli_ms,
                f.ratio_cli,
                if f.pass { "pass" } else { "FAIL" },
                opt(f.minimum_offset, 3),
                opt(f.peer_minimum_value, 6),
                f.ours_minimum_value,
                f.ours_at_peer_minimum_gap.map_or_else(|| "none".to_string(), |g| format!("{g:.1e}")),
            );
        }
        let maps: Vec<String> = rows
            .iter()
            .filter_map(|r| {
                r.field
                    .as_ref()
                    .filter(|f| f.map_term != "None")
                    .map(|f| format!("{} {}", r.scene, f.map_term))
            })
            .collect();
        if !maps.is_empty() {
            println!();
            println!("map distances in our obstacle term: {}", maps.join(", "));
        }
    }
    println!();
    for r in rows {
        for f in &r.failures {
            println!("FAIL: {}: {f}", r.scene);
        }
        for n in &r.notes {
            println!("note: {}: {n}", r.scene);
        }
    }
    for s in skipped {
        let tag = if s.fails { "FAIL (skipped)" } else { "skipped" };
        println!("{tag}: {}: {}", s.scene.display(), s.reason);
    }
    if !with_field {
        println!("field: not compared (--no-field)");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steal_is_the_share_of_stolen_ticks() {
        let stat = |steal: u64| {
            format!("cpu  100 0 50 800 10 0 0 {steal} 0 0\ncpu0 50 0 25 400 5 0 0 {steal} 0 0\nintr 1 2 3\n")
        };
        let before = parse_cpu_times(&stat(40)).unwrap();
        assert_eq!(before, [100, 0, 50, 800, 10, 0, 0, 40]);
        // 100 more ticks in all, 40 of them stolen
        let mut after = before;
        after[0] += 50;
        after[3] += 10;
        after[7] += 40;
        let share = steal_share(Some(before), Some(after)).unwrap();
        assert!((share - 0.4).abs() < 1e-12, "{share}");
        assert_eq!(steal_share(Some(before), Some(before)), None);
        assert_eq!(parse_cpu_times("intr 1 2\n"), None);
        assert_eq!(parse_cpu_times("cpu  1 2 3\n"), None);
    }

    fn peer(feasible: bool, cost: f64, smoothed: f64) -> PeerResult {
        PeerResult {
            exit: if feasible { 0 } else { 3 },
            feasible,
            sites: None,
            nodes: 10,
            edges: 20,
            cost: feasible.then_some(cost),
            smoothed_cost: feasible.then_some(smoothed),
            build_ms: 1.0,
            plan_ms: 1.0,
        }
    }

    fn ours(feasible: bool, cost: f64) -> OurResult {
        OurResult {
            exit: if feasible { 0 } else { 3 },
            feasible,
            sites: None,
            nodes: 10,
            edges: 20,
            cost: feasible.then_some(cost),
            build_ms: 1.0,
            plan_ms: 1.0,
        }
    }

    fn reference(cost: Option<f64>) -> Reference {
        Reference { cost, note: None }
    }

    #[test]
    fn agreeing_results_pass() {
        assert!(
            result_failures(&peer(true, 10.5, 10.0), &ours(true, 10.1), &reference(Some(10.0))).is_empty()
        );
        assert!(result_failures(&peer(false, 0.0, 0.0), &ours(false, 0.0), &reference(None)).is_empty());
        // 10 % above the smoothed path is still allowed
        assert!(result_failures(&peer(true, 12.0, 10.0), &ours(true, 10.99), &reference(None)).is_empty());
    }

    #[test]
    fn feasibility_that_differs_fails() {
        let f = result_failures(&peer(true, 10.5, 10.0), &ours(false, 0.0), &reference(None));
        assert!(f.len() == 1 && f[0].contains("feasibility differs"), "{f:?}");
        let f = result_failures(&peer(false, 0.0, 0.0), &ours(true, 10.0), &reference(None));
        assert!(f[0].contains("the peer finds none"), "{f:?}");
    }

    #[test]
    fn a_cost_too_far_above_the_smoothed_path_or_the_reference_fails() {
        let f = result_failures(&peer(true, 12.0, 10.0), &ours(true, 11.2), &reference(None));
        assert!(f.len() == 1 && f[0].contains("the peer's smoothed path 10.000"), "{f:?}");
        let f = result_failures(&peer(true, 13.0, 12.5), &ours(true, 11.2), &reference(Some(10.0)));
        assert!(f.len() == 1 && f[0].contains("the exact reference 10.000"), "{f:?}");
    }

    #[test]
    fn a_cost_below_the_exact_reference_fails() {
        let f = result_failures(&peer(true, 10.5, 10.0), &ours(true, 9.8), &reference(Some(10.0)));
        assert!(f.len() == 1 && f[0].contains("below the exact reference"), "{f:?}");
    }

    #[test]
    fn the_best_strategy_s_cost_is_read() {
        let v =
            serde_json::json!({"best": 2, "strategies": [{"id": 1, "cost": 5.0}, {"id": 2, "cost": 4.0}]});
        assert_eq!(best_cost(&v), Some(4.0));
        assert_eq!(best_cost(&serde_json::json!({"best": null, "strategies": []})), None);
    }
}
