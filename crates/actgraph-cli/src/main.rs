//! `actgraph`: plans what a service robot does, in which order and where,
//! over an action graph (see the README and `docs/cli.md`). The command
//! line itself is `actgraph::cli`; this binary runs it with the built-in
//! plugins.

fn main() {
    actgraph::cli::main_with(actgraph::Plugins::builtin())
}
