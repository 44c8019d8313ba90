//! `cargo xtask peer`: side-by-side timings with the Python peer
//! (`../shared/peers/python`, scipy Voronoi + shapely + networkx).
//!
//! For every scene, one after the other in the same run, the peer's
//! `baseline.py plan SCENE --json` is run `--repeat` times (its in-process
//! `timing_ms.build`, the minimum is kept) and so is our
//! `actgraph_planner::build` with `Method::Geometric` (in this process, the
//! same span: from the parsed scene, map decoded, to the finished graph;
//! the minimum is kept). The table gives the counts and costs of both, the
//! build times and their ratio against the target of 20x, and the planning
//! time of `plan_strategies` on our graph. The run fails (exit 1) when a
//! build ratio is below the target.
//!
//! The multimodal potential field is compared the same way: the peer's
//! `baseline.py field SCENE --json` (`timing_ms.field`) against ours from
//! the parsed scene to the minima (`HriSetup::new`, the model tables, the
//! obstacle potential, the evaluation, the plain and the footprint-free
//! minimum), twice per repeat: on one core (`ObstaclePotential::compute`,
//! `evaluate`) and as the CLI runs it (`HriSetup::obstacle_potential` and
//! `evaluate_parallel`: rows on both cores for grids of 32 768 cells or
//! more). The peer's numpy runs on one core. Its target (issue 5: at least
//! 10x) is judged on the one-core time, shown but does not decide the exit
//! code; `--no-field` leaves it out. The minima are compared by position
//! and by value: our field at the peer's minimum cell against our minimum
//! (0 when the two cells tie in our field).
//!
//! The peer runs in a virtual environment (default `target/peer-venv`),
//! created with `python3 -m venv` and `pip install -r requirements.txt`
//! when it is missing.
//!
//! Timings need optimised code: a debug build of the xtask (what the
//! `cargo xtask` alias runs) starts the release build of itself and
//! hands the job to it.

use actgraph_builder::{Method, MovementSettings};
use actgraph_hri::field::{Field, ObstaclePotential, evaluate, evaluate_parallel};
use actgraph_hri::{HriSetup, ModelRegistry};
use actgraph_planner::{PlanSettings, best_strategy, plan_strategies};
use actgraph_scene::{LoadOptions, Scene, SubsystemRegistry, load_scene, parse_scene_str};
use anyhow::{Context, bail};
use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

/// The build-time target: the peer's `timing_ms.build` over ours.
const TARGET_RATIO: f64 = 20.0;
/// The field target of issue 5 (shown, not gating).
const FIELD_TARGET_RATIO: f64 = 10.0;

/// Arguments of `cargo xtask peer`.
#[derive(Debug, clap::Args)]
pub(crate) struct PeerArgs {
    /// Folder of scenes (`*.json`, `*.yaml`). Default: the peer's scaling
    /// scenes, its occupancy examples and `fixtures/scenes/small-house.json`.
    #[arg(long)]
    pub(crate) scenes: Option<PathBuf>,
    /// Runs per scene and side; the minimum time is kept.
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
}

/// Both sides of the field comparison on one scene.
#[derive(Debug, Clone, Serialize)]
struct FieldRow {
    /// Grid `[width, height]` (ours; the peer's shape is `[ny, nx]`).
    cells: [usize; 2],
    peer_ms: f64,
    /// Ours on one core.
    ours_ms: f64,
    /// Of `ours_ms` (the same run): `HriSetup::new` (models, people, the
    /// world geometry with a map's distance transform), the model tables,
    /// the obstacle potential, the evaluation with the minima.
    ours_parts_ms: [f64; 4],
    /// Ours as the CLI runs it (both cores for large grids).
    ours_cli_ms: f64,
    /// Peer over ours on one core (the judged ratio).
    ratio: f64,
    /// Peer over ours as the CLI runs it.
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
    sites: Option<u64>,
    nodes: u64,
    edges: u64,
    cost: Option<f64>,
    build_ms: f64,
    plan_ms: f64,
}

/// What we measured (minimum times over the runs).
#[derive(Debug, Clone, Serialize)]
struct OurResult {
    sites: usize,
    nodes: usize,
    edges: usize,
    cost: Option<f64>,
    build_ms: f64,
    plan_ms: f64,
}

/// One compared scene.
#[derive(Debug, Clone, Serialize)]
struct Row {
    scene: String,
    path: PathBuf,
    peer: PeerResult,
    ours: OurResult,
    /// Peer build over ours.
    ratio: f64,
    pass: bool,
    /// The field comparison, when both sides computed it.
    field: Option<FieldRow>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    notes: Vec<String>,
}

/// A scene left out, and why.
#[derive(Debug, Clone, Serialize)]
struct Skipped {
    scene: PathBuf,
    reason: String,
}

/// The whole run, as written by `--json`.
#[derive(Debug, Serialize)]
struct Report {
    unix_time: u64,
    repeat: u32,
    target_ratio: f64,
    load_before: Option<[f64; 3]>,
    load_after: Option<[f64; 3]>,
    rows: Vec<Row>,
    skipped: Vec<Skipped>,
    field_target_ratio: f64,
}

pub(crate) fn run(root: &Path, args: &PeerArgs) -> anyhow::Result<bool> {
    if cfg!(debug_assertions) {
        return rerun_release(root);
    }
    let peer = root.join("../shared/peers/python");
    let peer = std::fs::canonicalize(&peer).unwrap_or(peer);
    if !peer.join("baseline.py").is_file() {
        bail!("the Python peer is not there: {} has no baseline.py", peer.display());
    }
    let venv = args.venv.clone().unwrap_or_else(|| root.join("target/peer-venv"));
    let python = ensure_venv(&peer, &venv)?;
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
    if let Some(l) = load_before {
        println!("load average before: {:.2} {:.2} {:.2}", l[0], l[1], l[2]);
    }

    let bar = ProgressBar::new(scenes.len() as u64 * per_scene);
    bar.set_style(
        ProgressStyle::with_template("{bar:30} {pos}/{len} runs  {elapsed_precise}  {msg}")
            .expect("a valid template"),
    );
    let mut rows = Vec::new();
    let mut skipped = Vec::new();
    for path in &scenes {
        let name = path.file_stem().unwrap_or_default().to_string_lossy().into_owned();
        let side = Sides { python: &python, peer: &peer, repeat, bar: &bar };
        let done = bar.position();
        match compare(&side, path, &name, &reg, models.as_ref()) {
            Ok(row) => {
                bar.set_position(done + per_scene);
                rows.push(row);
            }
            Err(reason) => {
                bar.println(format!("note: skipping {name}: {reason}"));
                bar.set_position(done + per_scene);
                skipped.push(Skipped { scene: path.clone(), reason });
            }
        }
    }
    bar.finish_and_clear();
    let load_after = load_average();

    print_tables(&rows, &skipped, repeat, models.is_some());
    if let Some(l) = load_after {
        println!("load average after: {:.2} {:.2} {:.2}", l[0], l[1], l[2]);
    }
    let busy = load_before.into_iter().chain(load_after).any(|l| l[0] > 1.0);
    if busy {
        println!("the machine was busy (1-minute load above 1.0): these numbers are preliminary");
    }
    let passed = rows.iter().filter(|r| r.pass).count();
    println!("{passed} of {} scenes reach the {TARGET_RATIO}x build target", rows.len());

    if let Some(file) = &args.json {
        let report = Report {
            unix_time: std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map(|d| d.as_secs())
                .unwrap_or(0),
            repeat,
            target_ratio: TARGET_RATIO,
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
    Ok(passed == rows.len())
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

/// The 1-, 5- and 15-minute load averages (Linux).
fn load_average() -> Option<[f64; 3]> {
    let text = std::fs::read_to_string("/proc/loadavg").ok()?;
    let mut it = text.split_whitespace().map(|s| s.parse::<f64>().ok());
    Some([it.next()??, it.next()??, it.next()??])
}

/// Whether the peer's imports work with `python`.
fn imports_ok(python: &Path) -> bool {
    Command::new(python)
        .args(["-c", "import numpy, scipy, shapely, networkx"])
        .output()
        .is_ok_and(|o| o.status.success())
}

/// Finds the peer's virtual environment, or creates it; returns its python.
fn ensure_venv(peer: &Path, venv: &Path) -> anyhow::Result<PathBuf> {
    let python = venv.join("bin/python");
    if python.exists() && imports_ok(&python) {
        println!("peer: using the virtual environment {}", venv.display());
        return Ok(python);
    }
    if !python.exists() {
        println!("peer: creating a virtual environment: python3 -m venv {}", venv.display());
        let status = Command::new("python3")
            .args(["-m", "venv"])
            .arg(venv)
            .status()
            .context("cannot run python3: the peer needs Python 3 with the venv module")?;
        if !status.success() {
            bail!(
                "`python3 -m venv {}` failed ({status}); install Python's venv module (Debian: python3-venv)",
                venv.display()
            );
        }
    }
    let req = peer.join("requirements.txt");
    println!("peer: installing its requirements: {} -m pip install -r {}", python.display(), req.display());
    let status = Command::new(&python)
        .args(["-m", "pip", "install", "-r"])
        .arg(&req)
        .status()
        .context("cannot run pip in the virtual environment")?;
    if !status.success() {
        bail!(
            "pip could not install the peer's requirements ({status}; see pip's output above). \
             Install them by hand with `{} -m pip install -r {}`, or pass --venv with an environment \
             that has numpy, scipy, shapely and networkx",
            python.display(),
            req.display()
        );
    }
    if !imports_ok(&python) {
        bail!(
            "{} still cannot import numpy, scipy, shapely and networkx after pip install",
            python.display()
        );
    }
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
/// peer ignores it too); the note says so.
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
            let text = std::fs::read_to_string(path).map_err(|e| e.to_string())?;
            let mut v: serde_json::Value = serde_json::from_str(&text).map_err(|e| e.to_string())?;
            if let Some(o) = v.as_object_mut() {
                o.remove("knowledge");
            }
            let scene =
                parse_scene_str(&v.to_string(), false, path, &opts).map_err(|e| format!("ours: {e}"))?;
            Ok((scene, Some(format!("ours without its knowledge ({})", e.message))))
        }
        Err(e) => Err(format!("ours: {e}")),
    }
}

/// The peer's interpreter and folder, the repeat count and the progress bar.
struct Sides<'a> {
    python: &'a Path,
    peer: &'a Path,
    repeat: u32,
    bar: &'a ProgressBar,
}

/// One run of a peer command (`plan` or `field`) with `--json`; exit 0 and
/// (for `plan`) exit 3, no path, give a report.
fn run_peer(side: &Sides<'_>, command: &str, scene: &Path) -> Result<serde_json::Value, String> {
    let out = Command::new(side.python)
        .arg(side.peer.join("baseline.py"))
        .arg(command)
        .arg(scene)
        .arg("--json")
        .current_dir(side.peer)
        // these slow a current numpy down (see the machine notes); for this run only
        .env_remove("OPENBLAS_CORETYPE")
        .env_remove("OPENBLAS_L2_SIZE")
        .output()
        .map_err(|e| format!("cannot run the peer: {e}"))?;
    let code = out.status.code().unwrap_or(-1);
    if code != 0 && !(code == 3 && command == "plan") {
        let err = String::from_utf8_lossy(&out.stderr);
        let last = err.lines().rev().find(|l| !l.trim().is_empty()).unwrap_or("no message");
        return Err(format!("the peer's {command} exits {code}: {last}"));
    }
    let mut v: serde_json::Value = serde_json::from_slice(&out.stdout)
        .map_err(|e| format!("the peer's {command} JSON does not parse: {e}"))?;
    if let Some(o) = v.as_object_mut() {
        o.insert("exit".into(), code.into());
    }
    Ok(v)
}

fn num(v: &serde_json::Value, pointer: &str) -> Option<f64> {
    v.pointer(pointer).and_then(serde_json::Value::as_f64)
}

fn peer_plan(v: &serde_json::Value) -> Result<PeerResult, String> {
    let count = |p: &str| v.pointer(p).and_then(serde_json::Value::as_u64);
    Ok(PeerResult {
        exit: count("/exit").unwrap_or(0) as i32,
        sites: count("/stats/sites"),
        nodes: count("/graph/nodes").unwrap_or(0),
        edges: count("/graph/edges").unwrap_or(0),
        cost: num(v, "/strategies/0/cost"),
        build_ms: num(v, "/timing_ms/build").ok_or("the peer gave no timing_ms.build")?,
        plan_ms: num(v, "/timing_ms/plan").unwrap_or(f64::NAN),
    })
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

/// Both sides on one scene, `repeat` times each, interleaved.
fn compare(
    side: &Sides<'_>,
    path: &Path,
    name: &str,
    reg: &SubsystemRegistry,
    models: Option<&ModelRegistry>,
) -> Result<Row, String> {
    let (scene, note) = load_ours(path, reg)?;
    let mut notes: Vec<String> = note.into_iter().collect();
    let (repeat, bar) = (side.repeat, side.bar);
    let movement = MovementSettings::default();
    let planning = PlanSettings::default();
    let mut best_peer: Option<PeerResult> = None;
    let mut best_build = f64::INFINITY;
    let mut best_plan = f64::INFINITY;
    let mut ours = None;
    for r in 0..repeat {
        bar.set_message(format!("{name}: peer plan {}/{repeat}", r + 1));
        let p = peer_plan(&run_peer(side, "plan", path)?)?;
        best_peer = Some(match best_peer {
            Some(b) if b.build_ms <= p.build_ms => PeerResult { plan_ms: b.plan_ms.min(p.plan_ms), ..b },
            Some(b) => PeerResult { plan_ms: b.plan_ms.min(p.plan_ms), ..p },
            None => p,
        });
        bar.set_message(format!("{name}: ours build {}/{repeat}", r + 1));
        let built = ours_build(&scene, &movement).map_err(|e| format!("ours: {e}"))?;
        best_build = best_build.min(ms(built.build_time));
        let t0 = Instant::now();
        let strategies =
            plan_strategies(&built.graph, &[built.world.initial()], &scene.robot.footprint, &planning);
        best_plan = best_plan.min(ms(t0.elapsed()));
        let cost = best_strategy(&strategies).and_then(|id| strategies.iter().find(|s| s.id == id)?.cost);
        let g = &built.graph;
        ours = Some(OurResult {
            sites: g.layers.first().map_or(0, |l| l.movement.gvd.sites),
            nodes: g.nodes.len(),
            edges: g.edges.len(),
            cost,
            build_ms: 0.0,
            plan_ms: 0.0,
        });
        bar.inc(1);
    }
    let peer_r = best_peer.expect("at least one run");
    let ours = OurResult { build_ms: best_build, plan_ms: best_plan, ..ours.expect("at least one run") };
    let ratio = peer_r.build_ms / ours.build_ms;
    let field = match models {
        None => None,
        Some(m) => match compare_field(side, path, name, &scene, m) {
            Ok(f) => Some(f),
            Err(e) => {
                notes.push(format!("field not compared: {e}"));
                None
            }
        },
    };
    Ok(Row {
        scene: name.to_string(),
        path: path.to_path_buf(),
        pass: ratio >= TARGET_RATIO,
        ratio,
        peer: peer_r,
        ours,
        field,
        notes,
    })
}

/// One run of our field.
struct OurField {
    total_ms: f64,
    parts_ms: [f64; 4],
    cells: [usize; 2],
    field: Field,
    map_term: String,
}

/// Our field from the parsed scene to the minima, on one core or as the
/// CLI runs it.
fn field_ours(scene: &Scene, models: &ModelRegistry, one_core: bool) -> Result<OurField, String> {
    let t0 = Instant::now();
    let setup = HriSetup::new(scene, models).map_err(|e| format!("ours: {e}"))?;
    let t1 = Instant::now();
    let kernel = setup.kernel();
    let t2 = Instant::now();
    let po = if one_core {
        ObstaclePotential::compute(&setup.obstacles, setup.walls, &setup.grid, &setup.knowledge.obstacle)
    } else {
        setup.obstacle_potential()
    };
    let t3 = Instant::now();
    let field = if one_core {
        evaluate(&po, &kernel, &setup.people, setup.w_s)
    } else {
        evaluate_parallel(&po, &kernel, &setup.people, setup.w_s)
    };
    let free = field.min_where_clear(&po, setup.footprint_radius);
    let t4 = Instant::now();
    std::hint::black_box(free);
    let parts = [ms(t1 - t0), ms(t2 - t1), ms(t3 - t2), ms(t4 - t3)];
    Ok(OurField {
        total_ms: ms(t4 - t0),
        parts_ms: parts,
        cells: [setup.grid.width, setup.grid.height],
        field,
        map_term: format!("{:?}", po.map_term()),
    })
}

/// The field on one scene, `repeat` times each side, interleaved.
fn compare_field(
    side: &Sides<'_>,
    path: &Path,
    name: &str,
    scene: &Scene,
    models: &ModelRegistry,
) -> Result<FieldRow, String> {
    let (repeat, bar) = (side.repeat, side.bar);
    let mut peer_ms = f64::INFINITY;
    let mut ours_ms = f64::INFINITY;
    let mut ours_cli_ms = f64::INFINITY;
    let mut ours_parts_ms = [f64::NAN; 4];
    let mut peer_min = None;
    let mut peer_value = None;
    let mut ours = None;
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
        let f = field_ours(scene, models, true)?;
        if f.total_ms < ours_ms {
            (ours_ms, ours_parts_ms) = (f.total_ms, f.parts_ms);
        }
        ours_cli_ms = ours_cli_ms.min(field_ours(scene, models, false)?.total_ms);
        ours = Some(f);
        bar.inc(1);
    }
    let ours = ours.ok_or("no run")?;
    let f = &ours.field;
    let m = f.min_position();
    let gap = peer_min.map(|p| {
        let (ix, iy) = f.grid.cell_of(&actgraph_geometry::Point::new(p[0], p[1]));
        f64::from(f.values[iy * f.grid.width + ix]) - f64::from(f.min_value())
    });
    let ratio = peer_ms / ours_ms;
    Ok(FieldRow {
        cells: ours.cells,
        peer_ms,
        ours_ms,
        ours_parts_ms,
        ours_cli_ms,
        ratio,
        ratio_cli: peer_ms / ours_cli_ms,
        pass: ratio >= FIELD_TARGET_RATIO,
        minimum_offset: peer_min.map(|p| (p[0] - m.x).hypot(p[1] - m.y)),
        peer_minimum: peer_min,
        ours_minimum: [m.x, m.y],
        peer_minimum_value: peer_value,
        ours_minimum_value: f64::from(f.min_value()),
        ours_at_peer_minimum_gap: gap,
        map_term: ours.map_term.clone(),
    })
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or_else(|| "none".to_string(), |v| format!("{v:.digits$}"))
}

fn print_tables(rows: &[Row], skipped: &[Skipped], repeat: u32, with_field: bool) {
    println!();
    println!(
        "Graph build, minimum of {repeat} runs each (peer: its timing_ms.build; ours: actgraph_planner::build)"
    );
    println!();
    println!(
        "| scene | sites peer / ours | peer nodes / edges | ours nodes / edges | peer build ms | ours build ms | ratio | target | result |"
    );
    println!("|---|---:|---:|---:|---:|---:|---:|---:|---|");
    for r in rows {
        println!(
            "| {} | {} / {} | {} / {} | {} / {} | {:.1} | {:.3} | {:.1}x | >= {TARGET_RATIO}x | {} |",
            r.scene,
            r.peer.sites.map_or("?".to_string(), |s| s.to_string()),
            r.ours.sites,
            r.peer.nodes,
            r.peer.edges,
            r.ours.nodes,
            r.ours.edges,
            r.peer.build_ms,
            r.ours.build_ms,
            r.ratio,
            if r.pass { "pass" } else { "FAIL" }
        );
    }
    println!();
    println!("Path cost (metres) and planning time (minimum of {repeat} runs)");
    println!();
    println!("| scene | peer cost | ours cost | ours vs peer | peer plan ms | ours plan ms |");
    println!("|---|---:|---:|---:|---:|---:|");
    for r in rows {
        let rel = match (r.peer.cost, r.ours.cost) {
            (Some(p), Some(o)) => format!("{:+.1} %", (o / p - 1.0) * 100.0),
            _ => "-".to_string(),
        };
        println!(
            "| {} | {} | {} | {rel} | {:.1} | {:.3} |",
            r.scene,
            opt(r.peer.cost, 3),
            opt(r.ours.cost, 3),
            r.peer.plan_ms,
            r.ours.plan_ms
        );
    }
    if with_field {
        println!();
        println!(
            "Potential field, minimum of {repeat} runs (peer: timing_ms.field, numpy on one core; ours: parsed scene to the minima, on one core and as the CLI runs it)"
        );
        println!();
        println!(
            "| scene | grid | peer field ms | ours 1 core ms | ours: setup / tables / obstacles / potential ms | ratio (1 core) | ours CLI ms | ratio (CLI) | target | result | minima apart (m) | peer / ours minimum value | ours at peer's minimum - ours minimum |"
        );
        println!("|---|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|---:|---:|");
        for r in rows {
            let Some(f) = &r.field else { continue };
            println!(
                "| {} | {}x{} | {:.1} | {:.3} | {:.2} / {:.2} / {:.2} / {:.2} | {:.1}x | {:.3} | {:.1}x | >= {FIELD_TARGET_RATIO}x | {} | {} | {} / {:.6} | {} |",
                r.scene,
                f.cells[0],
                f.cells[1],
                f.peer_ms,
                f.ours_ms,
                f.ours_parts_ms[0],
                f.ours_parts_ms[1],
                f.ours_parts_ms[2],
                f.ours_parts_ms[3],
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
        for n in &r.notes {
            println!("note: {}: {n}", r.scene);
        }
    }
    for s in skipped {
        println!("skipped: {}: {}", s.scene.display(), s.reason);
    }
    if !with_field {
        println!("field: not compared (--no-field)");
    }
}
