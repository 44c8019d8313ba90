//! `cargo xtask mutate`: mutation fuzzing of the release binary. Each mutant
//! is a shipped JSON scene with one to three structured mutations (a number
//! at the ends of `f64` or of the integers, a key dropped or added, an array
//! emptied or grown, a value of the wrong type, an unknown label); it runs
//! through `plan`, `graph`, `field` and `approach`. Exit 0, 2 and 3 are
//! answers; anything else (101 a panic, a signal such as an abort or an
//! out-of-memory kill, a run past the timeout) is a finding, written to
//! `target/mutate/findings/` with the command that broke.
//!
//! This is the issue-13 run that found the `hri.grid_resolution` crashes,
//! kept as a tool: the coverage-guided `cargo fuzz` targets (`fuzz/`) go
//! deeper into each parser, this goes through the whole binary.

use anyhow::Context;
use indicatif::{ProgressBar, ProgressStyle};
use serde_json::Value;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// The commands every mutant runs through.
const COMMANDS: [&str; 4] = ["plan", "graph", "field", "approach"];

/// `cargo xtask mutate` options.
#[derive(Debug, clap::Args)]
pub(crate) struct MutateArgs {
    /// How many mutants (each runs through every command).
    #[arg(long, default_value_t = 500)]
    mutants: usize,
    /// The seed of the mutations (the same seed gives the same mutants).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// A run longer than this many seconds is a finding.
    #[arg(long, default_value_t = 60)]
    timeout_s: u64,
    /// Parallel runs.
    #[arg(long, default_value_t = 2)]
    jobs: usize,
}

/// A small deterministic generator (SplitMix64): the mutations need no
/// statistical quality, only reproducibility from `--seed`.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    fn below(&mut self, n: usize) -> usize {
        // n is small (a few thousand at most), the modulo bias irrelevant
        (self.next() % n.max(1) as u64) as usize
    }

    fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

/// Numbers that broke parsers before: the ends of `f64` and of the
/// integers, zero, negative, tiny.
const EXTREMES: [f64; 14] = [
    0.0,
    -1.0,
    1e-308,
    1e308,
    -1e308,
    9.223_372_036_854_776e18,
    1.8e19,
    1e9,
    -1e9,
    1e-9,
    0.5,
    65535.0,
    2.0,
    360.0,
];

/// Strings that are wrong labels, empty, or of another kind.
const WORDS: [&str; 7] = ["", "ghost", "person", "chair", "table", "NaN", "../../etc/passwd"];

/// The paths to every leaf and inner node of `v` (keys and indices).
fn paths(v: &Value, at: &mut Vec<PathStep>, out: &mut Vec<Vec<PathStep>>) {
    out.push(at.clone());
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                at.push(PathStep::Key(k.clone()));
                paths(x, at, out);
                at.pop();
            }
        }
        Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                at.push(PathStep::Index(i));
                paths(x, at, out);
                at.pop();
            }
        }
        _ => {}
    }
}

/// One step of a path into a JSON value.
#[derive(Debug, Clone)]
enum PathStep {
    Key(String),
    Index(usize),
}

fn at_mut<'a>(v: &'a mut Value, path: &[PathStep]) -> Option<&'a mut Value> {
    let mut cur = v;
    for step in path {
        cur = match (step, cur) {
            (PathStep::Key(k), Value::Object(m)) => m.get_mut(k)?,
            (PathStep::Index(i), Value::Array(a)) => a.get_mut(*i)?,
            _ => return None,
        };
    }
    Some(cur)
}

/// Applies one random mutation to `scene`; returns what it did.
fn mutate_once(scene: &mut Value, rng: &mut Rng) -> String {
    let mut all = Vec::new();
    paths(scene, &mut Vec::new(), &mut all);
    let path = rng.pick(&all).clone();
    let name = path
        .iter()
        .map(|s| match s {
            PathStep::Key(k) => format!(".{k}"),
            PathStep::Index(i) => format!("[{i}]"),
        })
        .collect::<String>();
    let Some(node) = at_mut(scene, &path) else { return "nothing".into() };
    match (rng.below(6), &mut *node) {
        (0 | 1, Value::Number(n)) => {
            let old = n.as_f64().unwrap_or(0.0);
            let new = match rng.below(3) {
                0 => *rng.pick(&EXTREMES),
                1 => old * *rng.pick(&[1e3, 1e-3, -1.0, 1e6]),
                _ => old + *rng.pick(&[1e-9, -1e-9, 1.0, -1.0]),
            };
            *node = serde_json::Number::from_f64(new).map_or(Value::Null, Value::Number);
            format!("{name}: {old} -> {new}")
        }
        (_, Value::Object(m)) if !m.is_empty() && rng.below(2) == 0 => {
            let keys: Vec<String> = m.keys().cloned().collect();
            let k = rng.pick(&keys).clone();
            m.remove(&k);
            format!("{name}: key '{k}' dropped")
        }
        (_, Value::Object(m)) => {
            let k =
                (*rng.pick(&["w_S", "held_reliabilty", "extra", "radius", "label", "limits"])).to_string();
            m.insert(k.clone(), Value::from(*rng.pick(&EXTREMES)));
            format!("{name}: key '{k}' added")
        }
        (_, Value::Array(a)) if !a.is_empty() => match rng.below(3) {
            0 => {
                a.clear();
                format!("{name}: emptied")
            }
            1 => {
                let x = a[rng.below(a.len())].clone();
                let copies = *rng.pick(&[1, 10, 300]);
                a.extend(std::iter::repeat_n(x, copies));
                format!("{name}: an element repeated {copies} times")
            }
            _ => {
                a.truncate(1);
                format!("{name}: truncated to one")
            }
        },
        (_, Value::String(s)) if rng.below(2) == 0 => {
            let old = std::mem::take(s);
            *s = (*rng.pick(&WORDS)).to_string();
            format!("{name}: '{old}' -> '{s}'")
        }
        _ => {
            let new = rng
                .pick(&[
                    Value::Null,
                    Value::from(true),
                    Value::from("x"),
                    Value::from(-1),
                    Value::Array(vec![]),
                ])
                .clone();
            let text = format!("{name}: -> {new}");
            *node = new;
            text
        }
    }
}

/// Makes every string that names a file beside `dir` absolute, so that the
/// mutant finds the scene's knowledge and map from its scratch folder.
fn absolutize(v: &mut Value, dir: &Path) {
    match v {
        Value::String(s) => {
            let candidate = dir.join(&*s);
            if !s.is_empty() && !Path::new(s).is_absolute() && candidate.is_file() {
                *s = candidate.to_string_lossy().into_owned();
            }
        }
        Value::Array(a) => a.iter_mut().for_each(|x| absolutize(x, dir)),
        Value::Object(m) => m.values_mut().for_each(|x| absolutize(x, dir)),
        _ => {}
    }
}

/// How one run of the binary ended.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
enum Outcome {
    /// Exit 0, 2 or 3.
    Answer(i32),
    /// Any other exit code (101: a panic).
    Code(i32),
    /// Killed by a signal (an abort, an out-of-memory kill).
    Signal,
    /// Still running at the timeout.
    Timeout,
}

impl Outcome {
    fn is_finding(&self) -> bool {
        !matches!(self, Outcome::Answer(_))
    }
}

fn run_binary(bin: &Path, command: &str, scene: &Path, timeout: Duration) -> anyhow::Result<Outcome> {
    let mut child = Command::new(bin)
        .args([command, &scene.to_string_lossy(), "--json"])
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .with_context(|| format!("cannot start {}", bin.display()))?;
    let t0 = Instant::now();
    loop {
        if let Some(status) = child.try_wait()? {
            return Ok(match status.code() {
                Some(c @ (0 | 2 | 3)) => Outcome::Answer(c),
                Some(c) => Outcome::Code(c),
                None => Outcome::Signal,
            });
        }
        if t0.elapsed() > timeout {
            let _ = child.kill();
            let _ = child.wait();
            return Ok(Outcome::Timeout);
        }
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// The mutants of one run: the seed scene and the mutated text.
fn make_mutants(seeds: &[(PathBuf, Value)], args: &MutateArgs) -> Vec<(String, String, String)> {
    let mut rng = Rng(args.seed);
    (0..args.mutants)
        .map(|_| {
            let (path, value) = rng.pick(seeds);
            let mut v = value.clone();
            let n = 1 + rng.below(3);
            let what: Vec<String> = (0..n).map(|_| mutate_once(&mut v, &mut rng)).collect();
            let name = path.file_name().unwrap_or_default().to_string_lossy().into_owned();
            (name, what.join("; "), serde_json::to_string_pretty(&v).unwrap_or_default())
        })
        .collect()
}

/// Runs the mutation fuzz; `Ok(false)` when there is a finding.
pub(crate) fn run(root: &Path, args: &MutateArgs) -> anyhow::Result<bool> {
    let bin = crate::peer::our_binary(root)?;
    let scenes_dir = root.join("fixtures/scenes");
    let mut seeds = Vec::new();
    for entry in std::fs::read_dir(&scenes_dir).context("reading fixtures/scenes")? {
        let path = entry?.path();
        if path.extension().is_some_and(|e| e == "json") {
            let mut v: Value = serde_json::from_str(&std::fs::read_to_string(&path)?)
                .with_context(|| format!("parsing {}", path.display()))?;
            absolutize(&mut v, &scenes_dir);
            seeds.push((path, v));
        }
    }
    seeds.sort_by(|a, b| a.0.cmp(&b.0));
    anyhow::ensure!(!seeds.is_empty(), "no JSON scenes in {}", scenes_dir.display());
    let mutants = make_mutants(&seeds, args);
    let scratch = root.join("target/mutate");
    let findings_dir = scratch.join("findings");
    std::fs::create_dir_all(&findings_dir)?;
    println!(
        "mutate: {} mutants of {} scenes (seed {}) through {}, timeout {} s, {} jobs",
        mutants.len(),
        seeds.len(),
        args.seed,
        COMMANDS.join(", "),
        args.timeout_s,
        args.jobs
    );
    let bar = ProgressBar::new((mutants.len() * COMMANDS.len()) as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:30} {pos}/{len} runs  {elapsed_precise}  {msg}")
            .expect("a valid template"),
    );
    let next = AtomicUsize::new(0);
    let tally: Mutex<BTreeMap<(&str, Outcome), usize>> = Mutex::new(BTreeMap::new());
    let findings: Mutex<Vec<String>> = Mutex::new(Vec::new());
    let timeout = Duration::from_secs(args.timeout_s);
    std::thread::scope(|s| -> anyhow::Result<()> {
        let workers: Vec<_> = (0..args.jobs.max(1))
            .map(|_| {
                s.spawn(|| -> anyhow::Result<()> {
                    loop {
                        let i = next.fetch_add(1, Ordering::Relaxed);
                        let Some((seed, what, text)) = mutants.get(i) else { return Ok(()) };
                        let file = scratch.join(format!("mutant-{i:06}.json"));
                        std::fs::write(&file, text)?;
                        for command in COMMANDS {
                            let outcome = run_binary(&bin, command, &file, timeout)?;
                            if outcome.is_finding() {
                                let keep = findings_dir.join(format!("mutant-{i:06}.json"));
                                std::fs::copy(&file, &keep)?;
                                let line = format!(
                                    "{command} {}: {outcome:?} (from {seed}: {what})",
                                    keep.display()
                                );
                                bar.println(format!("finding: {line}"));
                                findings.lock().expect("no poisoned lock").push(line);
                            }
                            *tally
                                .lock()
                                .expect("no poisoned lock")
                                .entry((command, outcome))
                                .or_default() += 1;
                            bar.inc(1);
                        }
                        std::fs::remove_file(&file)?;
                    }
                })
            })
            .collect();
        for w in workers {
            w.join().map_err(|_| anyhow::anyhow!("a mutate worker panicked"))??;
        }
        Ok(())
    })?;
    bar.finish_and_clear();
    let tally = tally.into_inner().expect("no poisoned lock");
    println!("| command | outcome | runs |\n|---|---|---:|");
    for ((command, outcome), n) in &tally {
        println!("| {command} | {outcome:?} | {n} |");
    }
    let findings = findings.into_inner().expect("no poisoned lock");
    println!("{} findings", findings.len());
    for f in &findings {
        println!("  {f}");
    }
    Ok(findings.is_empty())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_same_seed_gives_the_same_mutants_and_they_differ_from_the_seed() {
        let scene = serde_json::json!({"a": [1.0, 2.0], "b": {"c": "person", "d": 0.5}});
        let seeds = vec![(PathBuf::from("s.json"), scene.clone())];
        let args = MutateArgs { mutants: 40, seed: 7, timeout_s: 1, jobs: 1 };
        let one = make_mutants(&seeds, &args);
        assert_eq!(one, make_mutants(&seeds, &args));
        let original = serde_json::to_string_pretty(&scene).expect("json");
        let changed = one.iter().filter(|(_, _, text)| *text != original).count();
        assert!(changed >= 30, "{changed} of 40 mutants differ from the seed");
    }

    #[test]
    fn file_names_beside_the_scene_become_absolute() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../fixtures/scenes");
        let mut v = serde_json::json!({"knowledge": "../knowledge/astron.json", "label": "person"});
        absolutize(&mut v, &dir);
        assert!(Path::new(v["knowledge"].as_str().expect("a string")).is_absolute());
        assert_eq!(v["label"], "person");
    }
}
