//! `actgraph export` and `approach --mcap` (issue 12, `docs/ecosystem.md`):
//! the Nav2 checker accepts every route graph, a reader that knows only
//! the GeoJSON agrees with `plan` on the costs, the MCAP files read back
//! with the `mcap` crate, and a classical planner solves the PDDL with the
//! same action sequence as actgraph's best strategy.
//!
//! The Nav2 loader's rules are checked in the repository
//! ([`crate::nav2_loader`]). The one external tool, pyperplan, is found by
//! `ACTGRAPH_PYPERPLAN` (set by `.ci/run`, which installs it into
//! `target/ci-venv`) or at `target/ci-venv/bin/pyperplan`; a missing
//! pyperplan fails the tests that need it, unless
//! `ACTGRAPH_SKIP_TOOLS=pyperplan` names it (then they say they skipped;
//! `.ci/run` never sets it).

use crate::common::{TempDir, actgraph, json, root, s, stdout_of};
use foxglove::Decode;
use serde_json::Value;
use std::collections::{BTreeMap, BinaryHeap};
use std::path::{Path, PathBuf};
use std::process::Command;

/// Whether `ACTGRAPH_SKIP_TOOLS` (a comma-separated list) names the tool:
/// the one, explicit way to run without it.
fn skipped_by_name(name: &str) -> bool {
    std::env::var("ACTGRAPH_SKIP_TOOLS").is_ok_and(|v| v.split(',').any(|t| t.trim() == name))
}

/// A tool the test needs. Missing, it fails the test, unless
/// `ACTGRAPH_SKIP_TOOLS` names it: then None, with the skip printed.
fn tool(name: &str, found: Option<PathBuf>, how: &str) -> Option<PathBuf> {
    match found {
        Some(p) => Some(p),
        None if skipped_by_name(name) => {
            eprintln!("skipped by ACTGRAPH_SKIP_TOOLS: {name} not found ({how})");
            None
        }
        None => panic!("{name} is missing: {how} (or name it in ACTGRAPH_SKIP_TOOLS to skip its checks)"),
    }
}

fn pyperplan() -> Option<PathBuf> {
    let found = std::env::var_os("ACTGRAPH_PYPERPLAN")
        .map(PathBuf::from)
        .or_else(|| Some(root().join("target/ci-venv/bin/pyperplan")))
        .filter(|p| p.is_file());
    tool("pyperplan", found, "set ACTGRAPH_PYPERPLAN or run .ci/run, which installs it into target/ci-venv")
}

fn check_route(file: &Path) {
    let doc: Value =
        serde_json::from_str(&std::fs::read_to_string(file).expect("a route file")).expect("JSON");
    let problems = crate::nav2_loader::problems(&doc);
    assert!(problems.is_empty(), "Nav2's loader refuses {}:\n{}", file.display(), problems.join("\n"));
}

fn export(scene: &str, format: &str, out: &Path, extra: &[&str]) {
    let mut args = vec!["export", scene, "--format", format, "-o", s(out)];
    args.extend_from_slice(extra);
    args.extend_from_slice(search_flags(scene));
    stdout_of(&args, 0);
}

/// The world-state search flags a fixture is planned with (its
/// expectation's): ten items are planned with weighted A*.
fn search_flags(scene: &str) -> &'static [&'static str] {
    if scene.contains("household-clear-table") { &["--weight", "1.5"] } else { &[] }
}

/// A reader of route graphs that knows only the GeoJSON.
struct Route {
    nodes: BTreeMap<u64, Value>,
    edges: Vec<Value>,
}

impl Route {
    fn read(file: &Path) -> Route {
        let v = json(&std::fs::read_to_string(file).expect("the export is there"));
        let mut nodes = BTreeMap::new();
        let mut edges = Vec::new();
        for f in v["features"].as_array().expect("features") {
            match f["geometry"]["type"].as_str() {
                Some("Point") => {
                    nodes.insert(f["properties"]["id"].as_u64().expect("node id"), f["properties"].clone());
                }
                Some("LineString" | "MultiLineString") => edges.push(f["properties"].clone()),
                _ => {}
            }
        }
        Route { nodes, edges }
    }

    fn flagged(&self, key: &str) -> Vec<u64> {
        self.nodes.iter().filter(|(_, p)| p["metadata"][key] == true).map(|(&id, _)| id).collect()
    }

    /// Dijkstra along the directed edges from the start node to the
    /// nearest goal node.
    fn cheapest(&self) -> Option<f64> {
        let start = *self.flagged("start").first().expect("a start node");
        let goals = self.flagged("goal");
        let mut out: BTreeMap<u64, Vec<(u64, f64)>> = BTreeMap::new();
        for e in &self.edges {
            let (a, b) = (e["startid"].as_u64().unwrap(), e["endid"].as_u64().unwrap());
            out.entry(a).or_default().push((b, e["cost"].as_f64().unwrap()));
        }
        let mut dist: BTreeMap<u64, f64> = BTreeMap::new();
        let mut heap = BinaryHeap::new();
        heap.push((std::cmp::Reverse(0u64), start));
        dist.insert(start, 0.0);
        // costs as micrometre integers keep the heap's order total
        while let Some((std::cmp::Reverse(d), u)) = heap.pop() {
            let d = d as f64 / 1e6;
            if d > dist[&u] + 1e-9 {
                continue;
            }
            if goals.contains(&u) {
                return Some(d);
            }
            for &(v, c) in out.get(&u).map_or(&[][..], Vec::as_slice) {
                let nd = d + c;
                if dist.get(&v).is_none_or(|&old| nd < old - 1e-12) {
                    dist.insert(v, nd);
                    heap.push((std::cmp::Reverse((nd * 1e6).round() as u64), v));
                }
            }
        }
        None
    }
}

/// Every scene fixture (JSON and YAML), sorted.
fn scene_fixtures() -> Vec<String> {
    let mut out: Vec<String> = std::fs::read_dir(root().join("fixtures/scenes"))
        .expect("fixtures/scenes")
        .map(|e| e.expect("an entry").file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".json") || n.ends_with(".yaml"))
        .map(|n| format!("fixtures/scenes/{n}"))
        .collect();
    out.sort();
    out
}

#[test]
fn nav2_route_graphs_load_and_agree_with_plan() {
    let tmp = TempDir::new("nav2");
    let scenes = scene_fixtures();
    assert!(scenes.len() >= 20 && scenes.iter().any(|s| s.contains("small-house")), "{scenes:?}");
    let mut planned = 0;
    for scene in &scenes {
        let scene = scene.as_str();
        let (full, route) = (tmp.join("full.geojson"), tmp.join("plan.geojson"));
        export(scene, "nav2-route", &full, &[]);
        check_route(&full);
        let g = Route::read(&full);
        assert!(g.nodes.values().all(|n| n["frame"] == "map" && n["metadata"]["layer"].is_u64()), "{scene}");
        let mut plan_args = vec!["plan", scene, "--json"];
        plan_args.extend_from_slice(search_flags(scene));
        let run = actgraph(plan_args);
        let _ = std::fs::remove_file(&route);
        let mut route_args = vec!["export", scene, "--format", "nav2-route", "--plan", "-o", s(&route)];
        route_args.extend_from_slice(search_flags(scene));
        let code = actgraph(route_args).code;
        match run.code {
            Some(0) => assert_eq!(code, Some(0), "{scene}: export --plan"),
            // no goal (HRI scenes): bad input; no feasible strategy: exit 3; no file either way
            Some(c) => {
                assert_eq!(code, Some(c), "{scene}: export --plan exits like plan");
                assert!(!route.exists(), "{scene}: no route file without a plan");
                continue;
            }
            None => panic!("{scene}: plan was killed"),
        }
        planned += 1;
        check_route(&route);
        let plan = json(&run.stdout);
        let b = plan["best"].as_u64().expect("a best strategy") as usize - 1;
        let best = plan["strategies"][b]["cost"].as_f64().expect("a cost");
        // the plan's route: edge costs sum to the best cost, operations are its actions in order
        let r = Route::read(&route);
        let sum: f64 = r.edges.iter().map(|e| e["cost"].as_f64().unwrap()).sum();
        assert!((sum - best).abs() < 1e-4, "{scene}: route costs {sum} vs best {best}");
        let actions: Vec<(String, String)> = plan["strategies"][b]["steps"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|st| st["action"] != "movement")
            .map(|st| {
                (st["action"].as_str().unwrap().to_string(), st["target"].as_str().unwrap().to_string())
            })
            .collect();
        let ops: Vec<(String, String)> = r
            .edges
            .iter()
            .filter_map(|e| e["operations"].as_object())
            .flat_map(|o| o.values())
            .map(|op| {
                assert_eq!(op["trigger"], "ON_ENTER");
                (
                    op["type"].as_str().unwrap().to_string(),
                    op["metadata"]["target"].as_str().unwrap().to_string(),
                )
            })
            .collect();
        assert_eq!(ops, actions, "{scene}: the route's operations are the best strategy's actions");
        // the whole graph: the cheapest route is no cheaper than plan's best and at most 10 % dearer
        let d = g.cheapest().unwrap_or_else(|| panic!("{scene}: no route from the start to a goal node"));
        assert!(d >= best - 1e-4 && d <= 1.10 * best, "{scene}: Dijkstra {d:.4} vs plan's best {best:.4}");
    }
    assert!(planned >= 10, "only {planned} scenes were planned");
}

#[test]
fn nav2_route_ids_are_stable_across_runs() {
    let tmp = TempDir::new("nav2-stable");
    let scene = "fixtures/scenes/wdag-c-push-chair.json";
    let (a, b) = (tmp.join("a.geojson"), tmp.join("b.geojson"));
    export(scene, "nav2-route", &a, &[]);
    export(scene, "nav2-route", &b, &[]);
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
}

#[test]
fn export_errors_leave_no_file() {
    let tmp = TempDir::new("export-bad");
    let out = tmp.join("out.geojson");
    let run =
        actgraph(["export", "fixtures/bad/unknown-shape.json", "--format", "nav2-route", "-o", s(&out)]);
    assert_eq!(run.code, Some(2), "{run:#?}");
    assert!(run.stderr.contains("fixtures/bad/unknown-shape.json"), "{run:#?}");
    assert!(!out.exists());
    // PDDL of Chapter 2 knowledge is bad input naming the field
    let dir = tmp.join("pddl");
    let run = actgraph(["export", "fixtures/scenes/astron-exp3-3.3.json", "--format", "pddl", "-o", s(&dir)]);
    assert_eq!(run.code, Some(2), "{run:#?}");
    assert!(run.stderr.contains(": knowledge: "), "{run:#?}");
    assert!(!dir.join("domain.pddl").exists());
}

/// Per topic: its schema name and message count.
type Channels = BTreeMap<String, (String, usize)>;
/// Each message: topic, data, log time.
type Messages = Vec<(String, Vec<u8>, u64)>;

fn read_mcap(file: &Path) -> (Channels, Messages) {
    let bytes = std::fs::read(file).expect("the recording is there");
    let mut channels: BTreeMap<String, (String, usize)> = BTreeMap::new();
    let mut messages = Vec::new();
    for m in mcap::MessageStream::new(&bytes).expect("an MCAP file") {
        let m = m.expect("a message");
        let schema = m.channel.schema.as_ref().map_or(String::new(), |s| s.name.clone());
        channels.entry(m.channel.topic.clone()).or_insert((schema, 0)).1 += 1;
        messages.push((m.channel.topic.clone(), m.data.into_owned(), m.log_time));
    }
    let summary = mcap::Summary::read(&bytes).expect("a summary").expect("summary present");
    let stats = summary.stats.expect("statistics");
    assert_eq!(stats.message_count as usize, messages.len());
    (channels, messages)
}

#[test]
fn mcap_of_a_planned_scene_reads_back() {
    let tmp = TempDir::new("mcap");
    let file = tmp.join("run.mcap");
    let scene = "fixtures/scenes/wdag-c-push-chair.json";
    export(scene, "mcap", &file, &[]);
    let graph = json(&stdout_of(&["graph", scene, "--json"], 0));
    let layers = graph["graph"]["layers"].as_u64().unwrap() as usize;
    let (channels, messages) = read_mcap(&file);
    let expect = |topic: &str, schema: &str, count: usize| {
        assert_eq!(channels.get(topic), Some(&(schema.to_string(), count)), "{topic}: {channels:?}");
    };
    expect("/tf", "foxglove.FrameTransform", 2 + layers);
    expect("/actgraph/objects", "foxglove.SceneUpdate", layers);
    expect("/actgraph/graph", "foxglove.SceneUpdate", 1);
    expect("/actgraph/plan", "foxglove.SceneUpdate", 1);
    expect("/actgraph/plan/path", "foxglove.PosesInFrame", 1);
    assert!(!channels.contains_key("/actgraph/field"), "no HRI block, no field");
    // a decoded message round-trips and says what it should
    let (_, data, t) = messages.iter().find(|(topic, _, _)| topic == "/actgraph/plan").unwrap();
    let plan = foxglove::messages::SceneUpdate::decode(&data[..]).expect("a SceneUpdate");
    assert_eq!(prost::Message::encode_to_vec(&plan), *data, "re-encoding gives the same bytes");
    let texts: Vec<&str> = plan.entities[0].texts.iter().map(|t| t.text.as_str()).collect();
    assert!(
        texts.iter().any(|t| t.ends_with("push chair1"))
            && texts.iter().any(|t| t.ends_with("pick_up bottle1")),
        "{texts:?}"
    );
    let now = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).unwrap().as_nanos() as u64;
    assert!(*t <= now && now - *t < 600_000_000_000, "log time {t} is a real time of this run");
    let (_, data, _) = messages.iter().find(|(topic, _, _)| topic == "/tf").unwrap();
    let tf = foxglove::messages::FrameTransform::decode(&data[..]).expect("a FrameTransform");
    assert_eq!((tf.parent_frame_id.as_str(), tf.child_frame_id.as_str()), ("map", "odom"));
}

#[test]
fn mcap_of_an_approach_run_has_its_rates() {
    let tmp = TempDir::new("mcap-approach");
    let file = tmp.join("approach.mcap");
    let scene = "fixtures/scenes/hri-1.1.json";
    let report = json(&stdout_of(&["approach", scene, "--json", "--mcap", s(&file)], 0));
    let rows = report["trajectory"].as_array().unwrap().len();
    let perceptions = report["reliability"]["t"].as_array().unwrap().len();
    let (channels, messages) = read_mcap(&file);
    let expect = |topic: &str, schema: &str, count: usize| {
        assert_eq!(channels.get(topic), Some(&(schema.to_string(), count)), "{topic}: {channels:?}");
    };
    expect("/tf", "foxglove.FrameTransform", 1 + rows);
    expect("/actgraph/robot/pose", "foxglove.PoseInFrame", rows);
    expect("/actgraph/robot/trajectory", "foxglove.PosesInFrame", rows);
    expect("/actgraph/people", "foxglove.SceneUpdate", perceptions);
    expect("/actgraph/field", "foxglove.Grid", perceptions);
    expect("/actgraph/held_reliability", "actgraph.HeldReliability", perceptions);
    // 10 Hz poses, 5 Hz perception, in real time from the start
    let times = |topic: &str| messages.iter().filter(|m| m.0 == topic).map(|m| m.2).collect::<Vec<u64>>();
    let poses = times("/actgraph/robot/pose");
    assert!(poses.windows(2).all(|w| (w[1] - w[0]).abs_diff(100_000_000) < 1_000), "10 Hz");
    let held = times("/actgraph/held_reliability");
    assert!(held.windows(2).all(|w| (w[1] - w[0]).abs_diff(200_000_000) < 1_000), "5 Hz");
    // the last pose is the report's final position; the held values are the report's
    let (_, data, _) = messages.iter().rev().find(|m| m.0 == "/actgraph/robot/pose").unwrap();
    let p = foxglove::messages::PoseInFrame::decode(&data[..]).expect("a PoseInFrame");
    let xy = p.pose.unwrap().position.unwrap();
    let last = report["trajectory"].as_array().unwrap().last().unwrap();
    assert!(
        (xy.x - last[1].as_f64().unwrap()).abs() < 1e-9 && (xy.y - last[2].as_f64().unwrap()).abs() < 1e-9
    );
    let (_, data, _) = messages.iter().rev().find(|m| m.0 == "/actgraph/held_reliability").unwrap();
    let h: Value = serde_json::from_slice(data).expect("JSON");
    for (id, v) in report["final"]["held_reliability"].as_object().unwrap() {
        let series = report["reliability"]["held"][id].as_array().unwrap();
        assert_eq!(h["held"][id], *series.last().unwrap(), "{id}: {v}");
    }
    let (_, data, _) = messages.iter().find(|m| m.0 == "/actgraph/field").unwrap();
    let g = foxglove::messages::Grid::decode(&data[..]).expect("a Grid");
    let grid = json(&stdout_of(&["field", scene, "--json"], 0))["grid"].clone();
    assert_eq!(g.column_count as u64, grid["width"].as_u64().unwrap());
    assert_eq!((g.cell_stride, g.row_stride), (4, 4 * g.column_count));
    assert_eq!(g.data.len() as u64, 4 * grid["width"].as_u64().unwrap() * grid["height"].as_u64().unwrap());
    assert_eq!(g.fields[0].name, "value");
}

/// `(label target ...)` lines of a pyperplan solution, movement left out.
fn plan_actions(soln: &str, names: &BTreeMap<String, String>) -> Vec<(String, String)> {
    soln.lines()
        .map(str::trim)
        .filter(|l| l.starts_with('('))
        .map(|l| {
            l.trim_matches(|c| c == '(' || c == ')')
                .split_whitespace()
                .map(str::to_string)
                .collect::<Vec<_>>()
        })
        .filter(|w| w[0] != "movement")
        .map(|w| (w[0].clone(), names.get(&w[1]).cloned().unwrap_or_else(|| w[1].clone())))
        .collect()
}

/// The `; name = id` lines of problem.pddl.
fn pddl_names(problem: &str) -> BTreeMap<String, String> {
    problem
        .lines()
        .filter_map(|l| l.strip_prefix(";   "))
        .filter_map(|l| l.split_once(" = "))
        .map(|(a, b)| (a.to_string(), b.to_string()))
        .collect()
}

/// Exports `scene` as PDDL into a folder of `tmp` and solves it with
/// pyperplan: the problem's text and the plan's actions (movement left
/// out, objects by scene id).
fn solve_pddl(planner: &Path, tmp: &TempDir, scene: &str) -> (String, Vec<(String, String)>) {
    let dir = tmp.join(Path::new(scene).file_stem().unwrap().to_str().unwrap());
    export(scene, "pddl", &dir, &[]);
    let (domain, problem) = (dir.join("domain.pddl"), dir.join("problem.pddl"));
    let out = Command::new(planner).arg(&domain).arg(&problem).output().expect("pyperplan runs");
    let soln = dir.join("problem.pddl.soln");
    assert!(
        out.status.success() && soln.is_file(),
        "{scene}: pyperplan found no plan:\n{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    let problem_text = std::fs::read_to_string(&problem).unwrap();
    let names = pddl_names(&problem_text);
    let symbolic = plan_actions(&std::fs::read_to_string(&soln).unwrap(), &names);
    (problem_text, symbolic)
}

#[test]
fn pddl_is_solved_by_a_classical_planner_like_the_wdag() {
    let Some(planner) = pyperplan() else { return };
    let tmp = TempDir::new("pddl");
    let scenes = [
        "fixtures/scenes/wdag-a-bottle-to-table.json",
        "fixtures/scenes/wdag-b-holding.json",
        "fixtures/scenes/wdag-c-push-chair.json",
        "fixtures/scenes/wdag-d-speech.json",
        "fixtures/scenes/wdag-e-dont-disturb.json",
    ];
    for scene in scenes {
        let (problem_text, symbolic) = solve_pddl(&planner, &tmp, scene);
        if scene.contains("dont-disturb") {
            // the busy person is protected: no action may bind them
            assert!(
                problem_text.contains("(present person2)") && !problem_text.contains("(unprotected person2)")
            );
        }
        let plan = json(&stdout_of(&["plan", scene, "--json"], 0));
        let b = plan["best"].as_u64().unwrap() as usize - 1;
        let ours: Vec<(String, String)> = plan["strategies"][b]["steps"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|st| st["action"] != "movement")
            .map(|st| {
                (st["action"].as_str().unwrap().to_string(), st["target"].as_str().unwrap().to_string())
            })
            .collect();
        // pyperplan's breadth-first search gives a shortest symbolic plan:
        // a shorter one than actgraph's would be a WDAG bug (a state the
        // WDAG does not reach); on these fixtures no two plans tie, so the
        // sequences must be equal.
        assert!(
            symbolic.len() >= ours.len(),
            "{scene}: the classical planner found a shorter plan {symbolic:?} than actgraph's {ours:?}: a WDAG bug"
        );
        assert_eq!(symbolic, ours, "{scene}: pyperplan vs actgraph");
    }
}

#[test]
fn household_fixtures_take_as_many_actions_as_a_classical_planner_needs() {
    // issue 15: the symbolic action count of each household plan is the
    // classical planner's optimum (pyperplan's breadth-first search: the
    // fewest actions; movement between regions left out of the count)
    let Some(planner) = pyperplan() else { return };
    let tmp = TempDir::new("pddl-household");
    for scene in [
        "fixtures/scenes/household-set-table.json",
        "fixtures/scenes/household-clear-table.json",
        "fixtures/scenes/household-blocked-door.json",
        "fixtures/scenes/household-hands-full.json",
    ] {
        let (_, symbolic) = solve_pddl(&planner, &tmp, scene);
        let mut args = vec!["plan", scene, "--json"];
        args.extend_from_slice(search_flags(scene));
        let plan = json(&stdout_of(&args, 0));
        let b = plan["best"].as_u64().unwrap() as usize - 1;
        let ours = plan["strategies"][b]["steps"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|st| st["action"] != "movement")
            .count();
        assert_eq!(symbolic.len(), ours, "{scene}: pyperplan {symbolic:?}, actgraph {ours} actions");
    }
}

#[test]
fn named_states_reach_the_classical_planner() {
    // the house's doors and containers as state predicates: pyperplan
    // opens the closed pantry before it takes the bread out and closes it
    // at the end, as the goal asks; the initial and goal states are there
    let Some(planner) = pyperplan() else { return };
    let tmp = TempDir::new("pddl-states");
    let scene = "fixtures/scenes/house-bread-from-pantry.json";
    let (problem_text, symbolic) = solve_pddl(&planner, &tmp, scene);
    assert!(problem_text.contains("(state-closed pantry)"), "the pantry starts closed");
    assert!(problem_text.contains("(:goal (and (at bread0 table) (state-closed pantry)))"), "{problem_text}");
    let labels: Vec<&str> = symbolic.iter().map(|(a, _)| a.as_str()).collect();
    let at = |l: &str| labels.iter().position(|x| *x == l).unwrap_or_else(|| panic!("{l} in {labels:?}"));
    assert!(at("open_pantry") < at("take_out_of_pantry"), "{labels:?}");
    assert_eq!(labels.last(), Some(&"close_pantry"), "{labels:?}");
    assert_eq!(labels.len(), 4, "open, take out, place, close: {labels:?}");
}
