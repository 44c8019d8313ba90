//! The `actgraph` command line as a library: [`main_with`] parses the
//! arguments, runs the command with the given plugins and exits with the
//! documented code, so a binary that adds its own plugin is a few lines
//! (`docs/writing-a-plugin.md`). The commands, flags, reports and exit
//! codes are in `docs/cli.md`.
//!
//! Exit codes: 0 done, 2 bad input (one message naming the file and the
//! field), 3 valid input but no strategy reaches the goal, 1 anything else
//! (an output file that cannot be written, a plugin registered twice).

mod args;
pub(crate) mod commands;
mod context;
mod exit;
pub mod json;
mod output;
mod report;

use crate::Plugins;
use actgraph_scene::RegistryError;
use args::Cli;
use clap::Parser;

/// Parses the process's arguments, runs the command with `plugins` and
/// exits the process with the command's exit code. A registry error (a
/// plugin name registered twice) is exit 1.
pub fn main_with(plugins: Result<Plugins, RegistryError>) -> ! {
    std::process::exit(run_with(std::env::args_os(), plugins))
}

/// Runs the command line `args` (the first one is the program name) with
/// `plugins` and returns the exit code; `--help`, `--version` and usage
/// errors print what clap prints. Errors go to stderr as one line.
pub fn run_with<I, T>(args: I, plugins: Result<Plugins, RegistryError>) -> i32
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let cli = match Cli::try_parse_from(args) {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return code;
        }
    };
    let plugins = match plugins {
        Ok(p) => p,
        Err(e) => {
            eprintln!("actgraph: plugins: {e}");
            return 1;
        }
    };
    let planner = crate::Planner::new(plugins);
    match commands::run(&cli, &planner) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("actgraph: {e}");
            e.code()
        }
    }
}
