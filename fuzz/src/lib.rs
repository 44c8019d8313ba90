//! The harnesses of the fuzz targets: each feeds one input to one of
//! actgraph's parsers and accepts any `Ok` or `Err`; a panic (or an abort)
//! is a finding. The same harnesses run over `regressions/` on stable in
//! the crates' tests (`crates/actgraph-scene/tests/it/fuzz_regressions.rs`
//! and its siblings), so they are kept small and dependency-free.

use std::path::{Path, PathBuf};

use actgraph_plugin_expression_reliability as _;
use actgraph_plugin_image_reliability as _;
use actgraph_plugin_manipulator as _;
use actgraph_plugin_mobile_base as _;
use actgraph_plugin_speaker as _;
use actgraph_plugin_voice_reliability as _;

/// The subsystem registry with the three built-in subsystem plugins.
pub fn subsystems() -> actgraph_scene::SubsystemRegistry {
    let _ = (
        actgraph_plugin_mobile_base::CAPABILITIES,
        actgraph_plugin_speaker::CAPABILITIES,
        actgraph_plugin_manipulator::CAPABILITIES,
        actgraph_plugin_image_reliability::NAME,
        actgraph_plugin_voice_reliability::NAME,
        actgraph_plugin_expression_reliability::NAME,
    );
    actgraph_scene::SubsystemRegistry::from_inventory().expect("no duplicate plugins")
}

/// Scene text (JSON or YAML) through `parse_scene_str` with the position
/// checks on, as the CLI loads it.
pub fn scene(data: &[u8], yaml: bool, registry: &actgraph_scene::SubsystemRegistry) {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let path = Path::new(if yaml { "fuzz/scene.yaml" } else { "fuzz/scene.json" });
    let opts = actgraph_scene::LoadOptions { subsystems: registry, check_positions: true };
    let _ = actgraph_scene::parse_scene_str(text, yaml, path, &opts);
}

/// A ROS map: the bytes up to the first `\0\0` are the YAML, the rest the
/// image bytes; both are written to `dir` (as `map.yaml` and `map.pgm`, the
/// name the seeds' YAML gives) and loaded.
pub fn ros_map(data: &[u8], dir: &Path) {
    let split = data.windows(2).position(|w| w == [0, 0]).unwrap_or(data.len());
    let (yaml, image) = (&data[..split], data.get(split + 2..).unwrap_or(&[]));
    let _ = std::fs::create_dir_all(dir);
    let (y, i): (PathBuf, PathBuf) = (dir.join("map.yaml"), dir.join("map.pgm"));
    if std::fs::write(&y, yaml).is_err() || std::fs::write(&i, image).is_err() {
        return;
    }
    let _ = actgraph_scene::ros_map::load_ros_map(&y);
}

/// JSON text as an inline knowledge object (Chapter 2 or WDAG, by shape,
/// as the planner reads it) and as a Fig. 4.12 matrix record.
pub fn knowledge(data: &[u8], which: Knowledge) {
    let Ok(v) = serde_json::from_slice::<serde_json::Value>(data) else { return };
    let path = Path::new("fuzz/scene.json");
    match which {
        Knowledge::Astron => {
            let _ = actgraph_knowledge::load_knowledge(&actgraph_scene::KnowledgeSource::Inline(v), path);
        }
        Knowledge::Wdag => {
            let _ = actgraph_knowledge::wdag::parse_wdag_knowledge(&v, path, "knowledge");
        }
        Knowledge::Matrix => {
            let _ = actgraph_knowledge::wdag::import_matrix_record(&v, path);
        }
    }
}

/// Which knowledge reader [`knowledge`] feeds.
#[derive(Debug, Clone, Copy)]
pub enum Knowledge {
    /// Chapter 2 (`load_knowledge` of an inline object).
    Astron,
    /// The WDAG format (`parse_wdag_knowledge`).
    Wdag,
    /// One Fig. 4.12 matrix record (`import_matrix_record`).
    Matrix,
}

/// HRI knowledge text (`HriKnowledge::parse`).
pub fn hri_knowledge(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let _ = actgraph_hri::HriKnowledge::parse(text, Path::new("fuzz/hri.json"));
}

/// The planner with every built-in plugin, for [`end_to_end`].
pub fn planner() -> actgraph::Planner {
    actgraph::Planner::builtin().expect("no duplicate plugins")
}

/// Scene JSON end to end, as `actgraph plan` and `actgraph field` run it:
/// parsed and validated under the default limits (its knowledge and map
/// files resolved beside the fixture scenes, so mutated fixtures still find
/// them), then the action graph built and planned (`Method::Full`), then,
/// when the scene has people, the HRI potential field evaluated and its
/// minimum taken. Bad input is `Err` at any stage; only a panic, an abort or
/// a run past the time or memory limit is a finding. Returns how far the
/// input got.
pub fn end_to_end(data: &[u8], planner: &actgraph::Planner) -> Reached {
    let Ok(text) = std::str::from_utf8(data) else { return Reached::Nothing };
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../fixtures/scenes/fuzz-end-to-end.json");
    let opts =
        actgraph_scene::LoadOptions { subsystems: &planner.plugins().subsystems, check_positions: true };
    let Ok(scene) = actgraph_scene::parse_scene_str(text, false, &path, &opts) else {
        return Reached::Nothing;
    };
    let Ok(session) = planner.session(scene) else { return Reached::Nothing };
    if session.plan(actgraph::Method::Full).is_err() {
        return Reached::Loaded;
    }
    let Ok(setup) = session.hri() else { return Reached::Planned };
    if setup.people.is_empty() {
        return Reached::Planned;
    }
    let obstacles = setup.obstacle_potential();
    let field = actgraph_hri::field::evaluate(&obstacles, &setup.kernel(), &setup.people, setup.w_s);
    let _ = (field.min_position(), field.min_where_clear(&obstacles, setup.footprint_radius));
    Reached::Field
}

/// How far [`end_to_end`] took an input.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Reached {
    /// Refused when parsed or when its knowledge was read.
    Nothing,
    /// Loaded; the build or the plan refused it.
    Loaded,
    /// Planned (a plan, or a report that there is none); no field.
    Planned,
    /// Planned, and its potential field evaluated.
    Field,
}

/// fit-model CSV text (`fit::parse_csv`).
pub fn fit_csv(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let _ = actgraph_hri::fit::parse_csv(text);
}
