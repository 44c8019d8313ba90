//! Running the binary, temporary folders and JSON helpers shared by the tests.

use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicUsize, Ordering};

/// The workspace root. Every run starts there, so the fixture paths the
/// tests pass (and expect in messages) are relative to it.
pub(crate) fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// What one run of the binary did.
#[derive(Debug)]
pub(crate) struct Run {
    /// The exit code (None when killed by a signal).
    pub(crate) code: Option<i32>,
    /// Standard output.
    pub(crate) stdout: String,
    /// Standard error.
    pub(crate) stderr: String,
}

/// Runs `actgraph ARGS...` in the workspace root. `RUST_BACKTRACE=1` is set
/// so that a panic would show up as a backtrace on stderr (and fail the
/// checks that stderr is one clean line).
pub(crate) fn actgraph<I, S>(args: I) -> Run
where
    I: IntoIterator<Item = S>,
    S: AsRef<OsStr>,
{
    let out = Command::new(env!("CARGO_BIN_EXE_actgraph"))
        .args(args)
        .current_dir(root())
        .env("RUST_BACKTRACE", "1")
        .output()
        .expect("the actgraph binary runs");
    Run {
        code: out.status.code(),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

/// Runs `actgraph ARGS...`, asserts exit code `code` and returns stdout.
pub(crate) fn stdout_of(args: &[&str], code: i32) -> String {
    let run = actgraph(args);
    assert_eq!(run.code, Some(code), "actgraph {}: {run:#?}", args.join(" "));
    run.stdout
}

/// A fresh folder under the system temp dir, removed again on drop.
#[derive(Debug)]
pub(crate) struct TempDir {
    path: PathBuf,
}

impl TempDir {
    /// Creates `<temp>/actgraph-cli-it-<pid>-<n>-<name>`.
    pub(crate) fn new(name: &str) -> Self {
        static NEXT: AtomicUsize = AtomicUsize::new(0);
        let n = NEXT.fetch_add(1, Ordering::Relaxed);
        let path = std::env::temp_dir().join(format!("actgraph-cli-it-{}-{n}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&path);
        std::fs::create_dir_all(&path).expect("create a temp dir");
        Self { path }
    }

    /// The folder.
    pub(crate) fn path(&self) -> &Path {
        &self.path
    }

    /// `folder/name`.
    pub(crate) fn join(&self, name: &str) -> PathBuf {
        self.path.join(name)
    }

    /// Writes `folder/name` and returns its path.
    pub(crate) fn write(&self, name: &str, contents: impl AsRef<[u8]>) -> PathBuf {
        let p = self.join(name);
        std::fs::write(&p, contents).expect("write a temp file");
        p
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.path);
    }
}

/// A path as a `&str` (the temp dir is valid UTF-8 on the test machines).
pub(crate) fn s(p: &Path) -> &str {
    p.to_str().expect("UTF-8 path")
}

/// The pretty report text without its `"timing_ms": {...}` block (the
/// only part that may differ between runs), still valid JSON: when the
/// block was the last member, the comma before it goes too. Panics when
/// there is no such block.
pub(crate) fn without_timing(text: &str) -> String {
    let mut lines: Vec<&str> = Vec::new();
    let (mut found, mut skipping, mut after_block) = (false, false, false);
    for line in text.lines() {
        let t = line.trim();
        if skipping {
            skipping = !t.starts_with('}');
            after_block = !skipping;
            continue;
        }
        if t.starts_with("\"timing_ms\": {") {
            found = true;
            skipping = !(t.ends_with('}') || t.ends_with("},"));
            after_block = !skipping;
            continue;
        }
        if std::mem::take(&mut after_block)
            && t.starts_with('}')
            && let Some(last) = lines.last_mut()
        {
            *last = last.strip_suffix(',').unwrap_or(last);
        }
        lines.push(line);
    }
    assert!(found && !skipping, "no complete timing_ms block in:\n{text}");
    let out = lines.join("\n") + "\n";
    assert!(!out.contains("timing_ms"), "a second timing_ms in:\n{text}");
    out
}

/// Parses a JSON report (panicking with the text when it is not JSON).
pub(crate) fn json(text: &str) -> serde_json::Value {
    serde_json::from_str(text).unwrap_or_else(|e| panic!("not JSON ({e}):\n{text}"))
}

/// Parses a JSON report and removes its `timing_ms` (which must be there).
pub(crate) fn json_without_timing(text: &str) -> serde_json::Value {
    let mut v = json(text);
    let t = v.as_object_mut().expect("a report is an object").remove("timing_ms");
    assert!(t.is_some_and(|t| t.is_object()), "no timing_ms object in:\n{text}");
    v
}
