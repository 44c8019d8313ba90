//! The fuzz targets' regression cases on stable: every file under
//! `fuzz/regressions/<target>/` (the findings of `cargo fuzz`, fixed and
//! kept) and the fixtures the corpora are seeded from go through the same
//! harnesses as the fuzz targets (`fuzz/src/lib.rs`, included here), so CI
//! needs no nightly. A panic fails the test; `Ok` and `Err` both pass.

#[allow(unreachable_pub)]
#[path = "../../fuzz/src/lib.rs"]
mod harness;

use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The files of a folder (none when it does not exist), sorted.
fn files(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|d| d.filter_map(|e| e.ok().map(|e| e.path())).filter(|p| p.is_file()).collect())
        .unwrap_or_default();
    v.sort();
    v
}

/// The regression cases of `target`, plus `extra` seed files. The
/// target's folder must exist and hold cases: a moved or emptied folder
/// would otherwise test nothing and pass.
fn cases(target: &str, extra: &[&str]) -> Vec<PathBuf> {
    let dir = root().join("fuzz/regressions").join(target);
    let mut v = files(&dir);
    assert!(!v.is_empty(), "{target}: no regression cases in {} (missing or empty)", dir.display());
    for dir in extra {
        v.extend(files(&root().join(dir)));
    }
    v
}

/// Runs `harness` on every case, naming the case that panics.
fn run_all(target: &str, extra: &[&str], harness: impl Fn(&[u8])) -> usize {
    let cases = cases(target, extra);
    for case in &cases {
        let data = std::fs::read(case).expect("read a regression case");
        let run = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| harness(&data)));
        assert!(run.is_ok(), "{target}: {} panics", case.display());
    }
    cases.len()
}

#[test]
fn scene_json_regressions() {
    let reg = harness::subsystems();
    let n = run_all("scene_json", &["fixtures/scenes", "fixtures/bad"], |d| harness::scene(d, false, &reg));
    assert!(n > 50, "{n} cases");
}

#[test]
fn scene_yaml_regressions() {
    let reg = harness::subsystems();
    let n = run_all("scene_yaml", &["fixtures/scenes", "fixtures/bad"], |d| harness::scene(d, true, &reg));
    assert!(n > 50, "{n} cases");
}

#[test]
fn ros_map_regressions() {
    let dir = std::env::temp_dir().join(format!("actgraph-fuzz-regressions-{}", std::process::id()));
    run_all("ros_map", &[], |d| harness::ros_map(d, &dir));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn knowledge_regressions() {
    use harness::Knowledge;
    let seeds = ["fixtures/knowledge", "fixtures/bad/knowledge"];
    for (target, which) in [
        ("astron_knowledge", Knowledge::Astron),
        ("wdag_knowledge", Knowledge::Wdag),
        ("matrix_record", Knowledge::Matrix),
    ] {
        let n = run_all(target, &seeds, |d| harness::knowledge(d, which));
        assert!(n >= 5, "{target}: {n} cases");
    }
}

#[test]
fn hri_knowledge_regressions() {
    assert!(run_all("hri_knowledge", &["fixtures/knowledge"], harness::hri_knowledge) >= 5);
}

#[test]
fn fit_csv_regressions() {
    run_all("fit_csv", &[], harness::fit_csv);
}

#[test]
fn end_to_end_regressions() {
    let planner = harness::planner();
    let reached = std::cell::RefCell::new(Vec::new());
    let n = run_all("end_to_end", &["fixtures/scenes", "fixtures/bad"], |d| {
        reached.borrow_mut().push(harness::end_to_end(d, &planner));
    });
    assert!(n > 30, "{n} cases");
    // the shipped JSON scenes go all the way: a harness that refused
    // everything (a wrong path for the knowledge files) would test nothing
    let reached = reached.into_inner();
    let count = |r: harness::Reached| reached.iter().filter(|&&x| x >= r).count();
    assert!(count(harness::Reached::Planned) >= 20, "{reached:?}");
    assert!(count(harness::Reached::Field) >= 8, "{reached:?}");
}
