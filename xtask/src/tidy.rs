//! Checks of the source tree that should always hold.
//!
//! * `cargo xtask tidy` ([`run`]): every dependency of a workspace member on
//!   another member (`[dependencies]`, `[build-dependencies]`,
//!   `[dev-dependencies]`, target-specific tables too) is allowed by the
//!   layer rules, the table of `docs/architecture.md` between
//!   `<!-- layer-rules:begin -->` and `<!-- layer-rules:end -->`. The core,
//!   [`LayerRules::parse`] and [`check`], is a pure function of the table's
//!   and the manifests' text; [`read_workspace`] does the file reading.
//! * Tests run by `cargo test`: every Rust file of a library, plugin or the
//!   cli starts with `//!` docs, libraries do not print to stdout, and no
//!   placeholder macros remain.

use anyhow::Context as _;
use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// The line before the layer table in `docs/architecture.md`.
const BEGIN: &str = "<!-- layer-rules:begin -->";
/// The line after the layer table in `docs/architecture.md`.
const END: &str = "<!-- layer-rules:end -->";
/// Where the rules live, as every message names it.
const WHERE: &str = "docs/architecture.md, Layer rules";
/// The table's header, in order.
const COLUMNS: [&str; 3] = ["crate", "may depend on", "tests and benches may also use"];
/// The dependency tables of a manifest (and of each `[target.X]`), with the
/// kind of edge each holds. The underscore spellings are cargo's old aliases.
const SECTIONS: [(&str, Kind); 5] = [
    ("dependencies", Kind::Normal),
    ("build-dependencies", Kind::Normal),
    ("build_dependencies", Kind::Normal),
    ("dev-dependencies", Kind::Dev),
    ("dev_dependencies", Kind::Dev),
];

/// Which rule column applies to an edge.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    /// `[dependencies]` and `[build-dependencies]`: the `may depend on` column.
    Normal,
    /// `[dev-dependencies]`: `may depend on` plus `tests and benches may also use`.
    Dev,
}

/// Which workspace members a row is about.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Selector {
    /// One package, by its exact name.
    Package(String),
    /// The members one of these patterns matches (braces already expanded):
    /// a pattern with a `/` is matched against the member's folder, one
    /// without against its package name.
    Patterns(Vec<String>),
}

/// What a dependency cell allows.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Allowed {
    /// `*`: any workspace member.
    Any,
    /// The members of these rows (indices into [`LayerRules::rows`]).
    Rows(Vec<usize>),
}

impl Allowed {
    /// Whether a dependency in row `row` is allowed.
    fn allows(&self, row: usize) -> bool {
        match self {
            Allowed::Any => true,
            Allowed::Rows(rows) => rows.contains(&row),
        }
    }
}

/// One row of the layer table.
#[derive(Debug, Clone)]
struct Row {
    /// The `crate` cell as written, without backticks.
    cell: String,
    /// The members the row is about.
    selector: Selector,
    /// The group name in parentheses after a pattern, if any.
    group: Option<String>,
    /// The `may depend on` column.
    may: Allowed,
    /// The `may depend on` column as written, for messages.
    may_text: String,
    /// The `tests and benches may also use` column.
    dev: Allowed,
    /// The `tests and benches may also use` column as written, for messages.
    dev_text: String,
}

impl Row {
    /// Whether the member with package `name` in folder `dir` is one of this row's.
    fn matches(&self, name: &str, dir: &str) -> bool {
        match &self.selector {
            Selector::Package(p) => p == name,
            Selector::Patterns(patterns) => {
                patterns.iter().any(|p| if p.contains('/') { wildcard(p, dir) } else { wildcard(p, name) })
            }
        }
    }
}

/// The layer table of `docs/architecture.md`, parsed and with every name in
/// its dependency cells resolved to a row.
#[derive(Debug, Clone)]
pub(crate) struct LayerRules {
    /// The rows, in the table's order.
    rows: Vec<Row>,
}

/// The text of a table cell: trimmed, without backticks.
fn cell_text(cell: &str) -> String {
    cell.replace('`', "").trim().to_string()
}

/// Whether a dependency cell says "none".
fn is_none(text: &str) -> bool {
    matches!(text, "" | "—" | "–" | "-")
}

impl LayerRules {
    /// Parses the table between the layer-rules markers of `markdown` (the
    /// text of `docs/architecture.md`). Every problem is one line naming the
    /// document's line; all of them are returned.
    pub(crate) fn parse(markdown: &str) -> Result<LayerRules, Vec<String>> {
        let err = |line: usize, message: String| format!("{WHERE}: line {line}: {message}");
        let lines: Vec<&str> = markdown.lines().collect();
        let begin: Vec<usize> = (0..lines.len()).filter(|&i| lines[i].trim() == BEGIN).collect();
        let end: Vec<usize> = (0..lines.len()).filter(|&i| lines[i].trim() == END).collect();
        let (begin, end) = match (begin.as_slice(), end.as_slice()) {
            ([b], [e]) if b < e => (*b, *e),
            _ => {
                return Err(vec![format!(
                    "{WHERE}: expected one `{BEGIN}` line and, after it, one `{END}` line"
                )]);
            }
        };
        let mut problems = Vec::new();
        // (line number, cells) of every table line between the markers
        let mut table: Vec<(usize, Vec<String>)> = Vec::new();
        for (i, line) in lines.iter().enumerate().take(end).skip(begin + 1) {
            let line = line.trim();
            if line.is_empty() {
                continue;
            }
            match line.strip_prefix('|') {
                Some(rest) => {
                    let cells = rest.strip_suffix('|').unwrap_or(rest).split('|').map(cell_text).collect();
                    table.push((i + 1, cells));
                }
                None => {
                    problems.push(err(i + 1, "only the table goes between the layer-rules markers".into()))
                }
            }
        }
        let Some((header_line, header)) = table.first() else {
            return Err(vec![format!("{WHERE}: no table between the layer-rules markers")]);
        };
        if header.iter().map(String::as_str).ne(COLUMNS) {
            problems.push(err(*header_line, format!("the columns must be: {}", COLUMNS.join(" | "))));
            return Err(problems);
        }
        match table.get(1) {
            Some((_, cells))
                if cells.iter().all(|c| !c.is_empty() && c.chars().all(|ch| "-: ".contains(ch))) => {}
            _ => problems.push(err(*header_line, "the header must be followed by a |---| line".into())),
        }
        // First pass: the `crate` cells.
        let mut rows = Vec::new();
        let mut row_lines = Vec::new();
        let mut cells_of = Vec::new();
        for (line, cells) in table.iter().skip(2) {
            if cells.len() != COLUMNS.len() {
                problems
                    .push(err(*line, format!("a row has {} cells, this one {}", COLUMNS.len(), cells.len())));
                continue;
            }
            match parse_crate_cell(&cells[0]) {
                Ok((selector, group)) => {
                    rows.push(Row {
                        cell: cells[0].clone(),
                        selector,
                        group,
                        may: Allowed::Rows(Vec::new()),
                        may_text: cells[1].clone(),
                        dev: Allowed::Rows(Vec::new()),
                        dev_text: cells[2].clone(),
                    });
                    row_lines.push(*line);
                    cells_of.push([cells[1].clone(), cells[2].clone()]);
                }
                Err(message) => problems.push(err(*line, message)),
            }
        }
        // The names a dependency cell may use for each row.
        let mut names: BTreeMap<String, usize> = BTreeMap::new();
        for (index, row) in rows.iter().enumerate() {
            let mut own = Vec::new();
            if let Selector::Package(p) = &row.selector {
                own.push(p.clone());
                if let Some(short) = p.strip_prefix("actgraph-") {
                    own.push(short.to_string());
                }
            }
            own.extend(row.group.clone());
            for name in own {
                if let Some(&other) = names.get(&name) {
                    if other != index {
                        problems.push(err(
                            row_lines[index],
                            format!("`{name}` also names the row of line {}", row_lines[other]),
                        ));
                    }
                } else {
                    names.insert(name, index);
                }
            }
        }
        // Second pass: resolve the dependency cells.
        for (index, [may, dev]) in cells_of.iter().enumerate() {
            for (column, text) in [(1, may), (2, dev)] {
                let allowed = if text == "*" {
                    Allowed::Any
                } else if is_none(text) {
                    Allowed::Rows(Vec::new())
                } else {
                    let mut resolved = Vec::new();
                    for name in text.split(',').map(str::trim) {
                        match names.get(name) {
                            Some(&r) => resolved.push(r),
                            None => problems.push(err(
                                row_lines[index],
                                format!(
                                    "`{name}` in `{}` names no row (a package, the package without `actgraph-`, or a group in parentheses)",
                                    COLUMNS[column]
                                ),
                            )),
                        }
                    }
                    Allowed::Rows(resolved)
                };
                if column == 1 {
                    rows[index].may = allowed;
                } else {
                    rows[index].dev = allowed;
                }
            }
        }
        if rows.is_empty() && problems.is_empty() {
            problems.push(format!("{WHERE}: the table has no rows"));
        }
        if problems.is_empty() { Ok(LayerRules { rows }) } else { Err(problems) }
    }
}

/// Parses a `crate` cell: `actgraph-scene` (one package) or
/// `plugins/*-actions (action plugins)` (a pattern and its group name).
fn parse_crate_cell(cell: &str) -> Result<(Selector, Option<String>), String> {
    let (pattern, group) = match cell.strip_suffix(')').and_then(|c| c.rsplit_once('(')) {
        Some((pattern, group)) => (pattern.trim(), Some(group.trim().to_string())),
        None => (cell, None),
    };
    if pattern.is_empty() || group.as_deref() == Some("") {
        return Err(format!("`{cell}`: the crate cell is a package name or `pattern (group name)`"));
    }
    if pattern.contains(['*', '?', '{', '}', '/']) {
        Ok((Selector::Patterns(expand_braces(pattern)?), group))
    } else {
        Ok((Selector::Package(pattern.to_string()), group))
    }
}

/// Expands `{a,b}` alternatives: `p-{x,y}` is `p-x` and `p-y`.
fn expand_braces(pattern: &str) -> Result<Vec<String>, String> {
    let Some(open) = pattern.find('{') else {
        if pattern.contains('}') {
            return Err(format!("`{pattern}`: a `}}` without its `{{`"));
        }
        return Ok(vec![pattern.to_string()]);
    };
    let close = pattern[open..]
        .find('}')
        .map(|c| open + c)
        .ok_or_else(|| format!("`{pattern}`: a `{{` without its `}}`"))?;
    let (head, alternatives, tail) = (&pattern[..open], &pattern[open + 1..close], &pattern[close + 1..]);
    let mut out = Vec::new();
    for rest in expand_braces(tail)? {
        for alternative in alternatives.split(',') {
            out.push(format!("{head}{}{rest}", alternative.trim()));
        }
    }
    Ok(out)
}

/// Whether `text` matches the glob `pattern`: `*` is any run of characters
/// but `/`, `?` one character but `/`.
fn wildcard(pattern: &str, text: &str) -> bool {
    let (p, t): (Vec<char>, Vec<char>) = (pattern.chars().collect(), text.chars().collect());
    // matched[j]: the pattern's prefix seen so far matches text[..j]
    let mut matched = vec![false; t.len() + 1];
    matched[0] = true;
    for &pc in &p {
        let mut next = vec![false; t.len() + 1];
        for j in 0..=t.len() {
            next[j] = match pc {
                '*' => matched[j] || (j > 0 && next[j - 1] && t[j - 1] != '/'),
                '?' => j > 0 && matched[j - 1] && t[j - 1] != '/',
                c => j > 0 && matched[j - 1] && t[j - 1] == c,
            };
        }
        matched = next;
    }
    matched[t.len()]
}

/// One `Cargo.toml`, as read from disk or written by a test.
#[derive(Debug, Clone)]
pub(crate) struct Manifest {
    /// Its path from the workspace root, with `/`: `crates/actgraph-scene/Cargo.toml`.
    pub(crate) path: String,
    /// Its text.
    pub(crate) text: String,
}

impl Manifest {
    /// The member's folder from the workspace root (`""` for the root).
    fn dir(&self) -> &str {
        self.path.strip_suffix("Cargo.toml").unwrap_or(&self.path).trim_end_matches('/')
    }
}

/// What [`check`] found.
#[derive(Debug, Clone, Default)]
pub(crate) struct Outcome {
    /// Workspace members checked.
    pub(crate) crates: usize,
    /// Dependencies of a member on a member (every table entry counts).
    pub(crate) edges: usize,
    /// One line per problem; empty when the tree keeps the rules.
    pub(crate) problems: Vec<String>,
}

/// A member whose manifest parsed.
struct Member<'a> {
    /// Its manifest.
    manifest: &'a Manifest,
    /// Its package name.
    name: String,
    /// The parsed manifest.
    table: toml::Table,
    /// The one row it matches, if exactly one does.
    row: Option<usize>,
}

/// Checks every dependency of every member on another member against the
/// rules. `root` is the root `Cargo.toml` (for `[workspace.dependencies]`),
/// `members` every member's manifest (the root's too, when it has a
/// `[package]`).
pub(crate) fn check(rules: &LayerRules, root: &Manifest, members: &[Manifest]) -> Outcome {
    let mut out = Outcome { crates: members.len(), ..Outcome::default() };
    let workspace_deps = match root.text.parse::<toml::Table>() {
        Ok(t) => t
            .get("workspace")
            .and_then(|w| w.get("dependencies"))
            .and_then(toml::Value::as_table)
            .cloned()
            .unwrap_or_default(),
        Err(e) => {
            out.problems.push(format!("{}: not TOML: {}", root.path, e.message()));
            toml::Table::new()
        }
    };
    let mut parsed: Vec<Member<'_>> = Vec::new();
    for manifest in members {
        let table = match manifest.text.parse::<toml::Table>() {
            Ok(t) => t,
            Err(e) => {
                out.problems.push(format!("{}: not TOML: {}", manifest.path, e.message()));
                continue;
            }
        };
        let Some(name) = table.get("package").and_then(|p| p.get("name")).and_then(toml::Value::as_str)
        else {
            out.problems.push(format!("{}: no [package] name", manifest.path));
            continue;
        };
        parsed.push(Member { manifest, name: name.to_string(), table, row: None });
    }
    // Each member matches exactly one row.
    let mut matched = vec![0usize; rules.rows.len()];
    for member in &mut parsed {
        let rows: Vec<usize> = (0..rules.rows.len())
            .filter(|&r| rules.rows[r].matches(&member.name, member.manifest.dir()))
            .collect();
        for &r in &rows {
            matched[r] += 1;
        }
        match rows.as_slice() {
            [] => out.problems.push(format!(
                "{}: package {} is in no row of the layer rules; add a row to docs/architecture.md (Layer rules)",
                member.manifest.path, member.name
            )),
            [r] => member.row = Some(*r),
            _ => out.problems.push(format!(
                "{}: package {} is in {} rows ({}); it must be in one ({WHERE})",
                member.manifest.path,
                member.name,
                rows.len(),
                rows.iter().map(|&r| format!("`{}`", rules.rows[r].cell)).collect::<Vec<_>>().join(", ")
            )),
        }
    }
    // Every row is about something that exists.
    for (row, &n) in rules.rows.iter().zip(&matched) {
        if n == 0 {
            let what = match row.selector {
                Selector::Package(_) => "names no workspace package",
                Selector::Patterns(_) => "matches no workspace member",
            };
            out.problems.push(format!("{WHERE}: row `{}` {what}", row.cell));
        }
    }
    let by_name: BTreeMap<&str, usize> =
        parsed.iter().enumerate().map(|(i, m)| (m.name.as_str(), i)).collect();
    for (index, member) in parsed.iter().enumerate() {
        for (section, kind, deps) in dependency_tables(&member.table) {
            for (key, spec) in deps {
                let package = package_name(key, spec, &workspace_deps);
                let Some(&dep) = by_name.get(package.as_str()) else { continue };
                out.edges += 1;
                let (Some(own), Some(their)) = (member.row, parsed[dep].row) else { continue };
                let rule = &rules.rows[own];
                if dep == index || rule.may.allows(their) || (kind == Kind::Dev && rule.dev.allows(their)) {
                    continue;
                }
                let shown = if package == *key { key.clone() } else { format!("{key} (package {package})") };
                let subject = match &rule.selector {
                    Selector::Package(_) => member.name.clone(),
                    Selector::Patterns(_) => {
                        format!("{} ({})", member.name, rule.group.as_deref().unwrap_or(&rule.cell))
                    }
                };
                let mut says = format!("{subject} may depend on {}", describe(&rule.may, &rule.may_text));
                if kind == Kind::Dev {
                    says += &format!(
                        "; its tests and benches may also use {}",
                        describe(&rule.dev, &rule.dev_text)
                    );
                }
                out.problems.push(format!("{}: [{section}] {shown}: {says} ({WHERE})", member.manifest.path));
            }
        }
    }
    out
}

/// A dependency cell for a message.
fn describe(allowed: &Allowed, text: &str) -> String {
    match allowed {
        Allowed::Any => "any workspace crate".to_string(),
        Allowed::Rows(rows) if rows.is_empty() => "no workspace crate".to_string(),
        Allowed::Rows(_) => text.to_string(),
    }
}

/// Every dependency table of a manifest: its name as a message shows it
/// (`dependencies`, `target.'cfg(unix)'.dev-dependencies`), its kind and its entries.
fn dependency_tables(manifest: &toml::Table) -> Vec<(String, Kind, &toml::Table)> {
    let mut out = Vec::new();
    for (section, kind) in SECTIONS {
        if let Some(t) = manifest.get(section).and_then(toml::Value::as_table) {
            out.push((section.to_string(), kind, t));
        }
    }
    if let Some(targets) = manifest.get("target").and_then(toml::Value::as_table) {
        for (target, tables) in targets {
            let quoted = if target.chars().all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_') {
                target.clone()
            } else {
                format!("'{target}'")
            };
            for (section, kind) in SECTIONS {
                if let Some(t) = tables.get(section).and_then(toml::Value::as_table) {
                    out.push((format!("target.{quoted}.{section}"), kind, t));
                }
            }
        }
    }
    out
}

/// The package a dependency entry names: its `package` key, the one of its
/// `[workspace.dependencies]` entry when it says `workspace = true`, or its key.
fn package_name(key: &str, spec: &toml::Value, workspace_deps: &toml::Table) -> String {
    let renamed = |v: &toml::Value| v.get("package").and_then(toml::Value::as_str).map(str::to_string);
    let inherits = spec.get("workspace").and_then(toml::Value::as_bool) == Some(true);
    let inherited = || workspace_deps.get(key).and_then(renamed).filter(|_| inherits);
    renamed(spec).or_else(inherited).unwrap_or_else(|| key.to_string())
}

/// Reads the root `Cargo.toml` and the manifest of every workspace member:
/// the `[workspace] members` globs (`*` and `?` within one folder name)
/// expanded, `exclude` removed, sorted by path. The root is a member too
/// when it has a `[package]`.
pub(crate) fn read_workspace(root: &Path) -> anyhow::Result<(Manifest, Vec<Manifest>)> {
    let read = |path: &str| -> anyhow::Result<Manifest> {
        let text = std::fs::read_to_string(root.join(path)).with_context(|| format!("reading {path}"))?;
        Ok(Manifest { path: path.to_string(), text })
    };
    let root_manifest = read("Cargo.toml")?;
    let table: toml::Table = root_manifest
        .text
        .parse()
        .map_err(|e: toml::de::Error| anyhow::anyhow!("Cargo.toml: {}", e.message()))?;
    let list = |key: &str| -> Vec<String> {
        table
            .get("workspace")
            .and_then(|w| w.get(key))
            .and_then(toml::Value::as_array)
            .map(|a| {
                a.iter()
                    .filter_map(toml::Value::as_str)
                    .map(|s| s.trim_end_matches('/').to_string())
                    .collect()
            })
            .unwrap_or_default()
    };
    let excluded = list("exclude");
    let mut dirs = BTreeSet::new();
    for pattern in list("members") {
        let mut found = vec![String::new()];
        for segment in pattern.split('/').filter(|s| !s.is_empty() && *s != ".") {
            let mut next = Vec::new();
            for dir in &found {
                let join =
                    |name: &str| if dir.is_empty() { name.to_string() } else { format!("{dir}/{name}") };
                if segment.contains(['*', '?']) {
                    let Ok(entries) = std::fs::read_dir(root.join(dir)) else { continue };
                    for entry in entries.filter_map(Result::ok) {
                        let name = entry.file_name().to_string_lossy().into_owned();
                        if entry.path().is_dir() && wildcard(segment, &name) {
                            next.push(join(&name));
                        }
                    }
                } else {
                    next.push(join(segment));
                }
            }
            found = next;
        }
        dirs.extend(found.into_iter().filter(|d| !d.is_empty() && root.join(d).join("Cargo.toml").is_file()));
    }
    let mut members = Vec::new();
    if table.contains_key("package") {
        members.push(root_manifest.clone());
    }
    for dir in dirs {
        if excluded.iter().any(|x| dir == *x || dir.starts_with(&format!("{x}/"))) {
            continue;
        }
        members.push(read(&format!("{dir}/Cargo.toml"))?);
    }
    Ok((root_manifest, members))
}

/// `cargo xtask tidy`: checks the workspace against the layer rules, prints
/// one line per problem and a summary; `Ok(false)` when there is a problem.
pub(crate) fn run(root: &Path) -> anyhow::Result<bool> {
    let doc =
        std::fs::read_to_string(root.join("docs/architecture.md")).context("reading docs/architecture.md")?;
    let (root_manifest, members) = read_workspace(root)?;
    let outcome = match LayerRules::parse(&doc) {
        Ok(rules) => check(&rules, &root_manifest, &members),
        Err(problems) => Outcome { crates: members.len(), edges: 0, problems },
    };
    for problem in &outcome.problems {
        println!("{problem}");
    }
    if outcome.problems.is_empty() {
        println!("tidy: {} crates, {} edges, all within the layer rules", outcome.crates, outcome.edges);
        Ok(true)
    } else {
        println!(
            "tidy: {} problem(s) in {} crates, {} edges ({WHERE})",
            outcome.problems.len(),
            outcome.crates,
            outcome.edges
        );
        Ok(false)
    }
}

#[cfg(test)]
mod tests {
    use std::path::{Path, PathBuf};

    fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
        let Ok(entries) = std::fs::read_dir(dir) else { return };
        let mut entries: Vec<_> = entries.filter_map(Result::ok).map(|e| e.path()).collect();
        entries.sort();
        for p in entries {
            if p.is_dir() {
                if p.file_name().is_some_and(|n| n == "target") {
                    continue;
                }
                rust_files(&p, out);
            } else if p.extension().is_some_and(|e| e == "rs") {
                out.push(p);
            }
        }
    }

    fn sources() -> Vec<PathBuf> {
        let root = crate::workspace_root();
        let mut files = Vec::new();
        for top in ["crates", "plugins"] {
            rust_files(&root.join(top), &mut files);
        }
        files.into_iter().filter(|p| p.components().any(|c| c.as_os_str() == "src")).collect()
    }

    #[test]
    fn every_source_file_has_module_docs() {
        let missing: Vec<String> = sources()
            .into_iter()
            .filter(|p| {
                let text = std::fs::read_to_string(p).unwrap_or_default();
                !text.trim_start().starts_with("//!")
            })
            .map(|p| p.display().to_string())
            .collect();
        assert!(missing.is_empty(), "files without //! docs: {missing:#?}");
    }

    #[test]
    fn libraries_do_not_print_and_have_no_placeholders() {
        let mut bad = Vec::new();
        for p in sources() {
            let text = std::fs::read_to_string(&p).unwrap_or_default();
            // the command line prints its reports: the binary and `actgraph::cli`
            let in_cli = p.components().any(|c| c.as_os_str() == "actgraph-cli")
                || p.to_string_lossy().replace('\\', "/").contains("crates/actgraph/src/cli/");
            for (i, line) in text.lines().enumerate() {
                let code = line.split("//").next().unwrap_or("");
                if !in_cli && (code.contains("println!(") || code.contains("print!(")) {
                    bad.push(format!("{}:{}: prints to stdout", p.display(), i + 1));
                }
                if code.contains("todo!(") || code.contains("unimplemented!(") || code.contains("dbg!(") {
                    bad.push(format!("{}:{}: placeholder macro", p.display(), i + 1));
                }
            }
        }
        assert!(bad.is_empty(), "{bad:#?}");
    }
}

#[cfg(test)]
mod layer_tests {
    use super::{LayerRules, Manifest, check, expand_braces, read_workspace, wildcard};

    /// A small table with every kind of cell the real one uses.
    const RULES: &str = "\
# Doc

text before

<!-- layer-rules:begin -->
| crate | may depend on | tests and benches may also use |
|---|---|---|
| `actgraph-geometry` | — | — |
| `actgraph-scene` | geometry | subsystem plugins |
| `actgraph-builder` | geometry, scene | subsystem plugins, action plugins, planner |
| `actgraph-planner` | geometry, scene, builder | — |
| `plugins/*-actions` (action plugins) | geometry, scene | — |
| `plugins/actgraph-plugin-{base,speaker}` (subsystem plugins) | scene | — |
| `actgraph-cli` | planner | — |
| `examples/*` (examples) | cli | — |
| `xtask` | * | — |
<!-- layer-rules:end -->

text after
";

    fn rules() -> LayerRules {
        LayerRules::parse(RULES).expect("the test table parses")
    }

    fn root() -> Manifest {
        let text = r#"
[workspace]
members = ["crates/*", "plugins/*", "examples/*", "xtask"]

[workspace.dependencies]
actgraph-geometry = { path = "crates/actgraph-geometry" }
geo = { path = "crates/actgraph-geometry", package = "actgraph-geometry" }
sc = { path = "crates/actgraph-scene", package = "actgraph-scene" }
actgraph-scene = { path = "crates/actgraph-scene" }
actgraph-builder = { path = "crates/actgraph-builder" }
actgraph-planner = { path = "crates/actgraph-planner" }
actgraph-cli = { path = "crates/actgraph-cli" }
actgraph-plugin-base = { path = "plugins/actgraph-plugin-base" }
actgraph-plugin-push-actions = { path = "plugins/actgraph-plugin-push-actions" }
serde = "1"
"#;
        Manifest { path: "Cargo.toml".into(), text: text.into() }
    }

    fn manifest(dir: &str, name: &str, body: &str) -> Manifest {
        Manifest {
            path: format!("{dir}/Cargo.toml"),
            text: format!("[package]\nname = \"{name}\"\n\n{body}"),
        }
    }

    /// A tree that keeps [`RULES`]: 9 crates, 18 edges.
    fn good_tree() -> Vec<Manifest> {
        vec![
            manifest(
                "crates/actgraph-geometry",
                "actgraph-geometry",
                "[dependencies]\nserde.workspace = true\n",
            ),
            manifest(
                "crates/actgraph-scene",
                "actgraph-scene",
                "[dependencies]\nactgraph-geometry.workspace = true\n\
                 [dev-dependencies]\nactgraph-plugin-base.workspace = true\n",
            ),
            manifest(
                "crates/actgraph-builder",
                "actgraph-builder",
                "[dependencies]\ngeo.workspace = true\nactgraph-scene = { path = \"../actgraph-scene\" }\n\
                 [dev-dependencies]\nactgraph-planner.workspace = true\n\
                 actgraph-plugin-push-actions.workspace = true\n\
                 actgraph-builder = { path = \".\", features = [\"extra\"] }\n",
            ),
            manifest(
                "crates/actgraph-planner",
                "actgraph-planner",
                "[dependencies]\nactgraph-builder.workspace = true\n\
                 [target.'cfg(unix)'.dependencies]\nactgraph-scene.workspace = true\n\
                 [build-dependencies]\nactgraph-geometry.workspace = true\n",
            ),
            manifest(
                "plugins/actgraph-plugin-push-actions",
                "actgraph-plugin-push-actions",
                "[dependencies]\nactgraph-geometry.workspace = true\nactgraph-scene.workspace = true\n",
            ),
            manifest(
                "plugins/actgraph-plugin-base",
                "actgraph-plugin-base",
                "[dependencies]\nsc.workspace = true\n",
            ),
            manifest(
                "crates/actgraph-cli",
                "actgraph-cli",
                "[dependencies]\nactgraph-planner.workspace = true\n",
            ),
            manifest(
                "examples/open-door",
                "open-door-example",
                "[dependencies]\nactgraph-cli = { path = \"../../crates/actgraph-cli\" }\n",
            ),
            manifest(
                "xtask",
                "xtask",
                "[dependencies]\nactgraph-cli.workspace = true\nactgraph-builder.workspace = true\n\
                 actgraph-geometry.workspace = true\n",
            ),
        ]
    }

    /// The tree with the manifest of `dir` replaced (or added) by one with `body`.
    fn with(dir: &str, name: &str, body: &str) -> Vec<Manifest> {
        let mut tree: Vec<Manifest> =
            good_tree().into_iter().filter(|m| !m.path.starts_with(&format!("{dir}/"))).collect();
        tree.push(manifest(dir, name, body));
        tree
    }

    fn problems(tree: &[Manifest]) -> Vec<String> {
        check(&rules(), &root(), tree).problems
    }

    #[test]
    fn a_good_tree_keeps_the_rules() {
        let outcome = check(&rules(), &root(), &good_tree());
        assert_eq!(outcome.problems, Vec::<String>::new());
        assert_eq!((outcome.crates, outcome.edges), (9, 18));
    }

    #[test]
    fn an_edge_against_the_rules_is_reported_with_its_rule() {
        let tree = with(
            "crates/actgraph-builder",
            "actgraph-builder",
            "[dependencies]\nactgraph-geometry.workspace = true\nactgraph-planner.workspace = true\n",
        );
        assert_eq!(
            problems(&tree),
            [
                "crates/actgraph-builder/Cargo.toml: [dependencies] actgraph-planner: actgraph-builder may depend on \
              geometry, scene (docs/architecture.md, Layer rules)"
            ]
        );
    }

    #[test]
    fn every_kind_of_dependency_table_and_entry_is_read() {
        let tree = with(
            "crates/actgraph-geometry",
            "actgraph-geometry",
            "[build-dependencies]\nactgraph-scene.workspace = true\n\
             [target.'cfg(unix)'.dependencies]\nactgraph-scene = { workspace = true, optional = true }\n\
             [target.wasm32-unknown-unknown.dev-dependencies]\nactgraph-scene.workspace = true\n\
             [dependencies]\ns = { path = \"../actgraph-scene\", package = \"actgraph-scene\" }\n\
             sc.workspace = true\n\
             [dev_dependencies]\nactgraph-builder = \"0.1\"\n",
        );
        let got = problems(&tree);
        let tail = "actgraph-geometry may depend on no workspace crate";
        let dev_tail = format!("{tail}; its tests and benches may also use no workspace crate");
        let want = [
            format!("[dependencies] s (package actgraph-scene): {tail}"),
            format!("[dependencies] sc (package actgraph-scene): {tail}"),
            format!("[build-dependencies] actgraph-scene: {tail}"),
            format!("[dev_dependencies] actgraph-builder: {dev_tail}"),
            format!("[target.'cfg(unix)'.dependencies] actgraph-scene: {tail}"),
            format!("[target.wasm32-unknown-unknown.dev-dependencies] actgraph-scene: {dev_tail}"),
        ]
        .map(|w| format!("crates/actgraph-geometry/Cargo.toml: {w} (docs/architecture.md, Layer rules)"));
        assert_eq!(got, want);
    }

    #[test]
    fn dev_dependencies_may_also_use_the_tests_column() {
        // builder's tests may use the planner and the plugins (good tree);
        // the same edges in [dependencies] may not
        let tree = with(
            "crates/actgraph-builder",
            "actgraph-builder",
            "[dependencies]\nactgraph-planner.workspace = true\nactgraph-plugin-base.workspace = true\n",
        );
        assert_eq!(problems(&tree).len(), 2, "{:#?}", problems(&tree));
        // scene's tests may use the subsystem plugins, not the action plugins or the cli
        let tree = with(
            "crates/actgraph-scene",
            "actgraph-scene",
            "[dev-dependencies]\nactgraph-plugin-base.workspace = true\n\
             actgraph-plugin-push-actions.workspace = true\nactgraph-cli.workspace = true\n\
             actgraph-scene = { path = \".\" }\n",
        );
        let rule = "actgraph-scene may depend on geometry; its tests and benches may also use subsystem plugins \
                    (docs/architecture.md, Layer rules)";
        assert_eq!(
            problems(&tree),
            [
                format!("crates/actgraph-scene/Cargo.toml: [dev-dependencies] actgraph-cli: {rule}"),
                format!(
                    "crates/actgraph-scene/Cargo.toml: [dev-dependencies] actgraph-plugin-push-actions: {rule}"
                ),
            ]
        );
    }

    #[test]
    fn members_of_one_group_must_not_know_each_other() {
        let tree = with(
            "plugins/actgraph-plugin-pull-actions",
            "actgraph-plugin-pull-actions",
            "[dependencies]\nactgraph-scene.workspace = true\n\
             actgraph-plugin-push-actions = { path = \"../actgraph-plugin-push-actions\" }\n",
        );
        assert_eq!(
            problems(&tree),
            [
                "plugins/actgraph-plugin-pull-actions/Cargo.toml: [dependencies] actgraph-plugin-push-actions: \
              actgraph-plugin-pull-actions (action plugins) may depend on geometry, scene \
              (docs/architecture.md, Layer rules)"
            ]
        );
    }

    #[test]
    fn a_package_in_no_row_is_an_error() {
        let tree = with(
            "plugins/actgraph-plugin-gripper",
            "actgraph-plugin-gripper",
            "[dependencies]\nsc.workspace = true\n",
        );
        assert_eq!(
            problems(&tree),
            [
                "plugins/actgraph-plugin-gripper/Cargo.toml: package actgraph-plugin-gripper is in no row of the layer \
              rules; add a row to docs/architecture.md (Layer rules)"
            ]
        );
    }

    #[test]
    fn a_package_in_two_rows_is_an_error() {
        let text =
            RULES.replace("| `xtask` |", "| `actgraph-plugin-*` (every plugin) | scene | — |\n| `xtask` |");
        let rules = LayerRules::parse(&text).unwrap();
        let got = check(&rules, &root(), &good_tree()).problems;
        assert_eq!(got.len(), 2, "{got:#?}");
        assert!(got[0].contains(
            "package actgraph-plugin-push-actions is in 2 rows (`plugins/*-actions (action plugins)`, \
             `actgraph-plugin-* (every plugin)`); it must be in one"
        ));
    }

    #[test]
    fn a_row_for_a_package_that_does_not_exist_is_an_error() {
        let tree: Vec<Manifest> = good_tree()
            .into_iter()
            .filter(|m| !m.path.starts_with("crates/actgraph-planner/") && !m.path.starts_with("examples/"))
            .map(|m| {
                // without the planner, the cli depends on nothing
                let text = m.text.replace("actgraph-planner.workspace = true\n", "");
                Manifest { text, ..m }
            })
            .collect();
        assert_eq!(
            problems(&tree),
            [
                "docs/architecture.md, Layer rules: row `actgraph-planner` names no workspace package",
                "docs/architecture.md, Layer rules: row `examples/* (examples)` matches no workspace member",
            ]
        );
    }

    #[test]
    fn broken_manifests_are_reported() {
        let mut tree = good_tree();
        tree.push(Manifest { path: "plugins/broken/Cargo.toml".into(), text: "[package\nname = 1".into() });
        tree.push(Manifest { path: "plugins/nameless/Cargo.toml".into(), text: "[dependencies]\n".into() });
        let got = problems(&tree);
        assert_eq!(got.len(), 2, "{got:#?}");
        assert!(got[0].starts_with("plugins/broken/Cargo.toml: not TOML: "), "{got:#?}");
        assert_eq!(got[1], "plugins/nameless/Cargo.toml: no [package] name");
    }

    #[test]
    fn table_mistakes_are_reported_with_their_line() {
        let error = |text: &str| LayerRules::parse(text).expect_err(text).join("\n");
        assert!(error("no table here").contains("expected one `<!-- layer-rules:begin -->` line"));
        let unknown = RULES.replace("| geometry, scene, builder |", "| geometry, scene, bulder |");
        assert_eq!(
            error(&unknown),
            "docs/architecture.md, Layer rules: line 11: `bulder` in `may depend on` names no row \
             (a package, the package without `actgraph-`, or a group in parentheses)"
        );
        let columns = RULES.replace("| crate | may depend on |", "| crate | depends on |");
        assert!(error(&columns).contains("line 6: the columns must be: crate | may depend on | tests"));
        let short = RULES.replace("| `xtask` | * | — |", "| `xtask` | * |");
        assert!(error(&short).contains("line 16: a row has 3 cells, this one 2"));
        let twice = RULES.replace("(examples)", "(action plugins)");
        assert!(error(&twice).contains("line 15: `action plugins` also names the row of line 12"));
        let prose = RULES.replace("| `xtask` |", "xtask may use anything\n| `xtask` |");
        assert!(error(&prose).contains("line 16: only the table goes between the layer-rules markers"));
        let braces = RULES.replace("{base,speaker}", "{base,speaker");
        assert!(error(&braces).contains("a `{` without its `}`"));
    }

    #[test]
    fn globs_and_braces() {
        assert!(wildcard("plugins/*-actions", "plugins/actgraph-plugin-speech-actions"));
        assert!(!wildcard("plugins/*-actions", "plugins/actgraph-plugin-speaker"));
        assert!(!wildcard("examples/*", "examples/a/b"), "* stays within one folder name");
        assert!(wildcard("examples/*", "examples/plugin-open-door"));
        assert!(wildcard("a?c", "abc") && !wildcard("a?c", "ac"));
        assert!(wildcard("*", "") && wildcard("xtask", "xtask") && !wildcard("xtask", "xtasks"));
        assert_eq!(expand_braces("p-{a, b}-{x,y}").unwrap(), ["p-a-x", "p-b-x", "p-a-y", "p-b-y"]);
        assert_eq!(expand_braces("plain").unwrap(), ["plain"]);
        assert!(expand_braces("a}").is_err());
    }

    /// The real `docs/architecture.md`.
    fn real_rules() -> LayerRules {
        let doc = std::fs::read_to_string(crate::workspace_root().join("docs/architecture.md")).unwrap();
        LayerRules::parse(&doc).unwrap_or_else(|problems| panic!("{problems:#?}"))
    }

    const LIBS: [&str; 8] =
        ["geometry", "scene", "knowledge", "builder", "planner", "hri", "render", "export"];
    const SUBSYSTEMS: [&str; 3] = ["mobile-base", "speaker", "manipulator"];
    const ACTIONS: [&str; 3] = ["speech-actions", "manipulation-actions", "wdag-actions"];
    const RELIABILITY: [&str; 3] = ["image-reliability", "voice-reliability", "expression-reliability"];

    /// A manifest whose dependencies are written as paths from `dir` to the named members.
    fn target_manifest(dir: &str, name: &str, deps: &[String], dev: &[String]) -> Manifest {
        let path_of = |dep: &str| {
            if dep.starts_with("actgraph-plugin-") {
                format!("plugins/{dep}")
            } else {
                format!("crates/{dep}")
            }
        };
        let up = "../".repeat(dir.split('/').count());
        let lines = |deps: &[String]| {
            deps.iter().map(|d| format!("{d} = {{ path = \"{up}{}\" }}\n", path_of(d))).collect::<String>()
        };
        manifest(dir, name, &format!("[dependencies]\n{}[dev-dependencies]\n{}", lines(deps), lines(dev)))
    }

    /// The crate graph issue 9 leads to (the facade `actgraph`, the cli on
    /// top of it, an example plugin), with the dev-dependencies the tests
    /// use today.
    fn target_tree() -> Vec<Manifest> {
        let ours = |names: &[&str]| names.iter().map(|n| format!("actgraph-{n}")).collect::<Vec<_>>();
        let plugins =
            |names: &[&str]| names.iter().map(|n| format!("actgraph-plugin-{n}")).collect::<Vec<_>>();
        let lib = |name: &str, deps: &[&str], dev: Vec<String>| {
            target_manifest(
                &format!("crates/actgraph-{name}"),
                &format!("actgraph-{name}"),
                &ours(deps),
                &dev,
            )
        };
        let mut tree = vec![
            lib("geometry", &[], vec![]),
            lib("scene", &["geometry"], plugins(&SUBSYSTEMS)),
            lib("knowledge", &["geometry", "scene"], [plugins(&SUBSYSTEMS), plugins(&ACTIONS)].concat()),
            lib(
                "builder",
                &["geometry", "scene", "knowledge"],
                [plugins(&SUBSYSTEMS), plugins(&ACTIONS), ours(&["planner"])].concat(),
            ),
            lib(
                "planner",
                &["geometry", "scene", "knowledge", "builder"],
                [plugins(&SUBSYSTEMS), plugins(&ACTIONS)].concat(),
            ),
            lib("hri", &["geometry", "scene"], [plugins(&SUBSYSTEMS), plugins(&RELIABILITY)].concat()),
            lib(
                "render",
                &["geometry", "scene", "knowledge", "builder", "planner", "hri"],
                [plugins(&SUBSYSTEMS), plugins(&ACTIONS), plugins(&RELIABILITY)].concat(),
            ),
            lib("export", &["geometry", "scene", "knowledge", "builder", "planner", "hri"], vec![]),
            target_manifest(
                "crates/actgraph",
                "actgraph",
                &[ours(&LIBS), plugins(&SUBSYSTEMS), plugins(&ACTIONS), plugins(&RELIABILITY)].concat(),
                &["actgraph".to_string()],
            ),
            target_manifest("crates/actgraph-cli", "actgraph-cli", &["actgraph".to_string()], &[]),
            target_manifest("examples/plugin-open-door", "open-door", &["actgraph".to_string()], &[]),
            target_manifest("bindings/python", "actgraph-python", &["actgraph".to_string()], &[]),
            target_manifest(
                "xtask",
                "xtask",
                &["actgraph".to_string(), "actgraph-cli".to_string(), "actgraph-scene".to_string()],
                &[],
            ),
        ];
        for (group, deps, dev) in [
            (&SUBSYSTEMS, &["geometry", "scene"][..], vec![]),
            (&ACTIONS, &["geometry", "scene", "knowledge"][..], plugins(&SUBSYSTEMS)),
            (&RELIABILITY, &["geometry", "scene", "hri"][..], plugins(&SUBSYSTEMS)),
        ] {
            for p in plugins(group) {
                tree.push(target_manifest(&format!("plugins/{p}"), &p, &ours(deps), &dev));
            }
        }
        tree
    }

    fn empty_root() -> Manifest {
        Manifest { path: "Cargo.toml".into(), text: "[workspace]\n".into() }
    }

    #[test]
    fn the_real_table_allows_the_target_graph() {
        let outcome = check(&real_rules(), &empty_root(), &target_tree());
        assert_eq!(outcome.problems, Vec::<String>::new());
        assert_eq!(outcome.crates, 22);
    }

    #[test]
    fn the_real_table_forbids_what_the_target_graph_leaves_out() {
        let edit = |dir: &str, deps: &[&str], dev: &[&str]| {
            let mut tree = target_tree();
            let m = tree.iter_mut().find(|m| m.path == format!("{dir}/Cargo.toml")).unwrap();
            let name =
                m.text.lines().nth(1).unwrap().trim_start_matches("name = ").trim_matches('"').to_string();
            let owned = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
            *m = target_manifest(dir, &name, &owned(deps), &owned(dev));
            check(&real_rules(), &empty_root(), &tree).problems
        };
        let one = |problems: Vec<String>, text: &str| {
            assert_eq!(problems.len(), 1, "{problems:#?}");
            assert!(problems[0].contains(text), "{problems:#?}");
        };
        one(
            edit("crates/actgraph-builder", &["actgraph-planner"], &[]),
            "crates/actgraph-builder/Cargo.toml: [dependencies] actgraph-planner: actgraph-builder may depend on \
             geometry, scene, knowledge, hri (docs/architecture.md, Layer rules)",
        );
        one(
            edit("crates/actgraph-hri", &["actgraph-knowledge"], &[]),
            "actgraph-hri may depend on geometry, scene",
        );
        one(edit("crates/actgraph-scene", &[], &["actgraph-plugin-wdag-actions"]), "[dev-dependencies]");
        one(edit("crates/actgraph-render", &[], &["actgraph-cli"]), "[dev-dependencies] actgraph-cli");
        one(edit("crates/actgraph", &[], &["actgraph-cli"]), "[dev-dependencies] actgraph-cli");
        one(edit("crates/actgraph-render", &["actgraph"], &[]), "[dependencies] actgraph:");
        one(
            edit("crates/actgraph-cli", &["actgraph", "actgraph-scene"], &[]),
            "actgraph-cli may depend on actgraph",
        );
        one(edit("examples/plugin-open-door", &["actgraph-scene"], &[]), "(examples) may depend on actgraph");
        one(
            edit("plugins/actgraph-plugin-speaker", &["actgraph-scene", "actgraph-plugin-mobile-base"], &[]),
            "actgraph-plugin-speaker (subsystem plugins) may depend on geometry, scene",
        );
        one(
            edit("plugins/actgraph-plugin-wdag-actions", &["actgraph-hri"], &[]),
            "(action plugins) may depend on geometry, scene, knowledge",
        );
        one(
            edit("plugins/actgraph-plugin-voice-reliability", &["actgraph-knowledge"], &[]),
            "(reliability plugins) may depend on geometry, scene, hri",
        );
    }

    #[test]
    fn the_real_workspace_is_read_whole() {
        let root = crate::workspace_root();
        let (_, members) = read_workspace(&root).unwrap();
        let paths: Vec<&str> = members.iter().map(|m| m.path.as_str()).collect();
        let on_disk = |top: &str| std::fs::read_dir(root.join(top)).map(|d| d.count()).unwrap_or(0);
        assert_eq!(
            paths.len(),
            on_disk("crates") + on_disk("plugins") + on_disk("examples") + on_disk("bindings") + 1,
            "{paths:#?}"
        );
        assert!(
            paths.contains(&"xtask/Cargo.toml") && paths.contains(&"crates/actgraph-geometry/Cargo.toml")
        );
        let mut unique = paths.clone();
        unique.sort_unstable();
        unique.dedup();
        assert_eq!(unique.len(), paths.len(), "each member once");
    }
}
