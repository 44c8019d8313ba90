//! `actgraph`: plans what a service robot does, in which order and where,
//! over an action graph (see the README and `docs/cli.md`).
//!
//! Exit codes: 0 done, 2 bad input (one message naming the file and the
//! field), 3 valid input but no strategy reaches the goal, 1 anything else
//! (an output file that cannot be written).

mod cli;
mod commands;
mod context;
mod exit;
mod output;
mod plugins;
mod report;

use clap::Parser;

fn main() {
    plugins::link_builtin_plugins();
    let args = cli::Cli::parse();
    let code = match commands::run(&args) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("actgraph: {e}");
            e.code()
        }
    };
    std::process::exit(code);
}
