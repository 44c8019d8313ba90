//! Integration tests of the `actgraph` binary against its contract
//! (`docs/contract.md`): bad input gives exit 2 with one
//! line naming the file and the field, infeasible scenes exit 3 with a
//! report, reports have the contract's fields, output is deterministic and
//! the `graph --json` output of some scenes matches its golden file, and
//! `docs/cli.md` matches the binary's `--help`.

mod actions;
mod bad_input;
mod cli_docs;
mod common;
mod determinism;
mod export;
mod figures;
mod golden;
mod nav2_loader;
mod outcome;
mod prepared;
mod refine;
mod wdag;
