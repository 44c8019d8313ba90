//! `docs/cli.md` (and the command table of `docs/contract.md`) against
//! clap's `--help` of the binary: every command, every flag, every number
//! of positional arguments and every `--method` value must be documented,
//! and nothing that does not exist, so the docs cannot drift.

use crate::common::{root, stdout_of};
use std::collections::BTreeSet;

/// One command as the binary's help or a doc's table row describes it.
#[derive(Debug, PartialEq, Eq)]
struct Synopsis {
    /// Long flags without `--help` (`--json`, `--svg`).
    flags: BTreeSet<String>,
    /// How many positional arguments it takes.
    positionals: usize,
}

/// The subcommands `actgraph --help` lists (without `help`).
fn commands_in_help() -> Vec<String> {
    let text = stdout_of(&["--help"], 0);
    let list = text.split("Commands:").nth(1).expect("a Commands: section");
    let names: Vec<String> = list
        .lines()
        .skip(1)
        .take_while(|l| !l.trim().is_empty())
        .filter_map(|l| l.split_whitespace().next())
        .filter(|n| *n != "help")
        .map(String::from)
        .collect();
    assert!(names.len() >= 6, "too few commands in the help: {names:?}\n{text}");
    names
}

/// The lines of a `Title:` section of a help text, up to the next section.
fn section<'a>(text: &'a str, title: &str) -> Vec<&'a str> {
    let mut lines = text.lines().skip_while(|l| *l != title);
    if lines.next().is_none() {
        return Vec::new();
    }
    lines.take_while(|l| l.is_empty() || l.starts_with(' ')).collect()
}

/// The flags and positional arguments of `actgraph COMMAND --help`, and
/// the possible values it names.
fn command_help(command: &str) -> (Synopsis, Vec<String>) {
    let text = stdout_of(&[command, "--help"], 0);
    let flags = section(&text, "Options:")
        .iter()
        .filter(|l| l.trim_start().starts_with('-'))
        .flat_map(|l| l.split_whitespace().take(3))
        .map(|w| w.trim_end_matches(','))
        .filter(|w| w.starts_with("--") && *w != "--help")
        .map(String::from)
        .collect();
    let positionals = section(&text, "Arguments:").iter().filter(|l| l.trim_start().starts_with('<')).count();
    let values = text
        .lines()
        .map(str::trim)
        .filter_map(|l| l.strip_prefix("- "))
        .filter_map(|l| l.split(':').next())
        .map(String::from)
        .collect();
    (Synopsis { flags, positionals }, values)
}

/// The commands of the table rows `| \`actgraph COMMAND ...\` | ... |` of a doc.
fn documented(doc: &str) -> Vec<(String, Synopsis)> {
    let text = std::fs::read_to_string(root().join(doc)).expect("the doc is there");
    text.lines()
        .filter_map(|l| l.strip_prefix("| `actgraph "))
        .map(|rest| {
            let synopsis = rest.split('`').next().expect("a closing backtick");
            let words: Vec<&str> = synopsis.split_whitespace().collect();
            let name = words[0].to_string();
            let mut flags = BTreeSet::new();
            let mut positionals = 0;
            for (i, w) in words.iter().enumerate().skip(1) {
                let w = w.trim_matches(|c| c == '[' || c == ']');
                if w.starts_with("--") {
                    flags.insert(w.to_string());
                } else if !words[i - 1].trim_start_matches('[').starts_with("--")
                    && w.chars().all(|c| c.is_ascii_uppercase())
                {
                    positionals += 1;
                }
            }
            (name, Synopsis { flags, positionals })
        })
        .collect()
}

/// Checks one doc's command table against the binary's help.
fn check_doc(doc: &str) {
    let rows = documented(doc);
    let commands = commands_in_help();
    let names: Vec<&str> = rows.iter().map(|(n, _)| n.as_str()).collect();
    for c in &commands {
        assert!(names.contains(&c.as_str()), "{doc}: the command `{c}` is not in its table (has {names:?})");
    }
    let text = std::fs::read_to_string(root().join(doc)).unwrap();
    for (name, doc_synopsis) in &rows {
        assert!(commands.contains(name), "{doc}: `actgraph {name}` is documented but does not exist");
        let (help, values) = command_help(name);
        assert_eq!(
            doc_synopsis, &help,
            "{doc}: `actgraph {name}`: the table row (left) against --help (right)"
        );
        for v in values {
            assert!(
                text.contains(&format!("`{v}`")),
                "{doc}: the value `{v}` of `actgraph {name}` is not described"
            );
        }
    }
}

#[test]
fn cli_md_lists_every_command_and_flag_of_the_help() {
    check_doc("docs/cli.md");
}

#[test]
fn the_contract_s_command_table_matches_the_help() {
    check_doc("docs/contract.md");
}

#[test]
fn the_help_parser_sees_the_flags() {
    // guards the checks above against a parser that finds nothing
    let (plan, values) = command_help("plan");
    let want: BTreeSet<String> = [
        "--method",
        "--json",
        "--svg",
        "--layout",
        "--no-shorten",
        "--queries",
        "--graph",
        "--refine",
        "--limit",
        "--search",
        "--max-world-states",
        "--time-budget-ms",
        "--anytime",
        "--weight",
    ]
    .map(String::from)
    .into();
    assert_eq!(plan, Synopsis { flags: want, positionals: 1 });
    assert_eq!(
        values,
        [
            "full",
            "geometric",
            "association",
            "namo",
            "prior-only",
            "grid",
            "row",
            "goal-directed",
            "breadth-first"
        ]
    );
    let (fit, _) = command_help("fit-model");
    assert!(fit.flags.contains("--model") && fit.flags.contains("--params"), "{fit:?}");
    let (plugins, _) = command_help("plugins");
    assert_eq!(plugins, Synopsis { flags: BTreeSet::new(), positionals: 0 });
}
