//! `cargo xtask`: the workspace's long jobs.
//!
//! * `cargo xtask verify [--filter TEXT]`: runs every fixture expectation
//!   under `fixtures/expect/`, shows progress, prints a table, ends with one
//!   summary table over all chapters (`fixture | check | ours |
//!   dissertation | pass/fail`) and exits non-zero when a row fails.
//! * `cargo xtask peer [--scenes DIR]`: runs the Python peer and actgraph
//!   side by side on the same scenes (both as cold processes), checks
//!   feasibility and cost against the peer and the exact reference, and
//!   prints the tables. `cargo xtask peer --grid-astar`: scipy inflation +
//!   the C++ grid A* pyastar2d against our build + plan on the real ROS
//!   maps' queries, one shot and reused.
//! * `cargo xtask refine [--filter TEXT]`: the Clarabel action-position
//!   refinement on the execution positions of the fixtures' best plans
//!   (the batch view of `actgraph plan --refine`).
//! * `cargo xtask pyrobosim [--worlds W ...]`: pyrobosim's planners (A\*,
//!   PRM, RRT\*) and actgraph on the same nav-pose pairs of pyrobosim's
//!   example worlds, in the venv `.ci/run` uses (created when missing,
//!   the package rebuilt), with progress; prints the table.
//! * `cargo xtask tidy`: checks every `Cargo.toml`'s dependencies on our
//!   crates against the layer rules of `docs/architecture.md`; exits 1 on
//!   an edge against them.

mod exp2;
#[cfg(test)]
mod fuzz_regressions;
mod hri_verify;
mod mutate;
mod peer;
mod pyrobosim;
mod refine;
mod summary;
mod tidy;
mod verify;

use clap::{Parser, Subcommand};
use std::path::PathBuf;

#[derive(Debug, Parser)]
#[command(name = "xtask", about = "actgraph's long jobs")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run every fixture expectation and compare with the dissertation's tables.
    Verify {
        /// Only expectations whose file name contains this text.
        #[arg(long)]
        filter: Option<String>,
    },
    /// Compare build / field timings with the Python peer, side by side.
    Peer(peer::PeerArgs),
    /// Refine the execution positions of the fixtures' best plans (Clarabel).
    Refine {
        /// Only scenes whose file name contains this text.
        #[arg(long)]
        filter: Option<String>,
    },
    /// pyrobosim's planners and actgraph side by side on pyrobosim's example worlds (venv as in .ci/run).
    Pyrobosim(pyrobosim::PyrobosimArgs),
    /// Mutation fuzzing of the release binary: mutated fixture scenes through plan, graph, field, approach.
    Mutate(mutate::MutateArgs),
    /// Check every Cargo.toml's dependencies on our crates against docs/architecture.md's layer rules.
    Tidy,
}

/// The workspace root (the folder above `xtask/`).
fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).parent().expect("xtask lives in the workspace").to_path_buf()
}

fn main() -> std::process::ExitCode {
    // the built-in plugins, linked through the facade (the registries the
    // verify and peer steps build from inventory find them)
    if let Err(e) = actgraph::Plugins::builtin() {
        eprintln!("xtask: plugins: {e}");
        return std::process::ExitCode::FAILURE;
    }
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Verify { filter } => verify::run(&workspace_root(), filter.as_deref()),
        Command::Peer(args) => peer::run(&workspace_root(), &args),
        Command::Refine { filter } => refine::run(&workspace_root(), filter.as_deref()),
        Command::Mutate(args) => mutate::run(&workspace_root(), &args),
        Command::Pyrobosim(args) => pyrobosim::run(&workspace_root(), &args),
        Command::Tidy => tidy::run(&workspace_root()),
    };
    match result {
        Ok(true) => std::process::ExitCode::SUCCESS,
        Ok(false) => std::process::ExitCode::FAILURE,
        Err(e) => {
            eprintln!("xtask: {e:#}");
            std::process::ExitCode::from(2)
        }
    }
}
