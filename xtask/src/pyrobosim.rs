//! `cargo xtask pyrobosim`: pyrobosim's own planners (A\* on its grid, PRM,
//! RRT / RRT\* as each world file configures it) and actgraph side by side
//! on pyrobosim's three example worlds (`fixtures/pyrobosim/`), issue 11's
//! item 5: for each world and planner the path length over the exact
//! shortest path, the time per query, failures and the paths pyrobosim's
//! own collision check rejects. The work is
//! `bindings/python/bench/pyrobosim_bench.py`; this sets up what it needs
//! the way `.ci/run` does and shows progress:
//!
//! 1. the virtual environment `target/ci-pyvenv` (the one `.ci/run` uses),
//!    created with [`PACKAGES`] when it has no `pytest`;
//! 2. the package, built in the dev profile and installed into it
//!    (`--no-install` keeps the installed one);
//! 3. the bench script, its progress on stderr and its Markdown table on
//!    stdout (`docs/performance.md` records one).

use anyhow::{Context, bail};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

/// What the bench needs besides the package, as `.ci/run` installs it
/// (keep the two in step).
pub(crate) const PACKAGES: &[&str] =
    &["pytest>=7", "shapely>=2.0.1", "extremitypathfinder>=2.7", "pyrobosim==5.0.1"];

/// The bench script, relative to the workspace root.
pub(crate) const SCRIPT: &str = "bindings/python/bench/pyrobosim_bench.py";

/// Arguments of `cargo xtask pyrobosim`.
#[derive(Debug, clap::Args)]
pub(crate) struct PyrobosimArgs {
    /// World files of fixtures/pyrobosim/ (default: the script's three example worlds).
    #[arg(long, num_args = 1..)]
    worlds: Vec<String>,
    /// The virtual environment, relative to the workspace root (created when it has no pytest).
    #[arg(long, default_value = "target/ci-pyvenv")]
    venv: PathBuf,
    /// Keep the actgraph package installed in the venv instead of rebuilding it.
    #[arg(long)]
    no_install: bool,
}

/// Runs `cmd` with its output shown, naming `what` on failure.
fn run_shown(mut cmd: Command, what: &str) -> anyhow::Result<()> {
    let status = cmd.status().with_context(|| format!("{what}: cannot start {:?}", cmd.get_program()))?;
    if !status.success() {
        bail!("{what}: {status}");
    }
    Ok(())
}

/// `pip install` into the venv, quietly.
fn pip(venv: &Path) -> Command {
    let mut cmd = Command::new(venv.join("bin/pip"));
    cmd.args(["install", "--quiet", "--disable-pip-version-check"]);
    cmd
}

/// The bench's command line: the venv's python, the script, the worlds.
fn bench_command(root: &Path, venv: &Path, worlds: &[String]) -> Command {
    let mut cmd = Command::new(venv.join("bin/python"));
    cmd.arg(root.join(SCRIPT)).current_dir(root);
    if !worlds.is_empty() {
        cmd.arg("--worlds").args(worlds);
    }
    cmd
}

/// Sets up the venv and the package, then runs the bench; `Ok(false)`
/// never happens (a failing bench is an error).
pub(crate) fn run(root: &Path, args: &PyrobosimArgs) -> anyhow::Result<bool> {
    let venv = root.join(&args.venv);
    let t0 = Instant::now();
    if !venv.join("bin/pytest").is_file() {
        eprintln!("== venv {}: creating it with {}", args.venv.display(), PACKAGES.join(" "));
        let mut cmd = Command::new("python3");
        cmd.args(["-m", "venv"]).arg(&venv);
        run_shown(cmd, "python3 -m venv")?;
        let mut cmd = pip(&venv);
        cmd.args(PACKAGES);
        run_shown(cmd, "pip install")?;
    } else {
        eprintln!("== venv {}: present", args.venv.display());
    }
    if args.no_install {
        eprintln!("== package: keeping the installed one (--no-install)");
    } else {
        eprintln!(
            "== package: building bindings/python in the dev profile and installing it (minutes on a cold target/)"
        );
        let mut cmd = pip(&venv);
        cmd.args(["--force-reinstall", "--no-deps"]).arg(root.join("bindings/python"));
        cmd.env("MATURIN_PEP517_ARGS", "--profile dev").current_dir(root);
        run_shown(cmd, "pip install ./bindings/python")?;
    }
    eprintln!(
        "== bench ({:.0} s so far): {SCRIPT}, progress per world and planner",
        t0.elapsed().as_secs_f64()
    );
    run_shown(bench_command(root, &venv, &args.worlds), SCRIPT)?;
    eprintln!("== done in {:.0} s", t0.elapsed().as_secs_f64());
    Ok(true)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bench_command_runs_the_script_on_the_given_worlds() {
        let root = Path::new("/ws");
        let cmd = bench_command(root, &root.join("target/ci-pyvenv"), &["test_world.yaml".into()]);
        assert_eq!(cmd.get_program(), "/ws/target/ci-pyvenv/bin/python");
        let args: Vec<_> = cmd.get_args().map(|a| a.to_string_lossy().into_owned()).collect();
        assert_eq!(args, ["/ws/bindings/python/bench/pyrobosim_bench.py", "--worlds", "test_world.yaml"]);
        // no worlds: the script's default (all three)
        assert_eq!(bench_command(root, &root.join("v"), &[]).get_args().count(), 1);
    }

    /// The script and its worlds are where this module says, and the
    /// packages are the ones `.ci/run` installs.
    #[test]
    fn script_worlds_and_packages_match_the_repository() {
        let root = crate::workspace_root();
        let script = std::fs::read_to_string(root.join(SCRIPT)).expect("the bench script");
        for world in ["test_world.yaml", "pddlstream_simple_world.yaml", "roscon_2024_workshop_world.yaml"] {
            assert!(script.contains(world), "{SCRIPT} does not run {world}");
            assert!(root.join("fixtures/pyrobosim").join(world).is_file(), "fixtures/pyrobosim/{world}");
        }
        let ci = std::fs::read_to_string(root.join(".ci/run")).expect(".ci/run");
        for p in PACKAGES {
            assert!(ci.contains(&format!("\"{p}\"")), ".ci/run does not install {p}");
        }
    }
}
