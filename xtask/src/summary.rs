//! The one table `cargo xtask verify` ends with: every chapter's checks as
//! rows `fixture | check | ours | dissertation | pass/fail`. Each check
//! module (the Chapter 2/3 expectations of `verify.rs`, the approaches of
//! `hri_verify.rs`, further experiments) pushes [`SummaryRow`]s; the run
//! fails when one row fails.

/// One check of one fixture.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct SummaryRow {
    /// The fixture (expectation file stem), with the dissertation's table if any.
    pub(crate) fixture: String,
    /// What is checked (`full strategy 4 cost`, `final held r`).
    pub(crate) check: String,
    /// Our value, as printed.
    pub(crate) ours: String,
    /// The dissertation's value, or `-` when it has none.
    pub(crate) dissertation: String,
    /// Whether the check passes.
    pub(crate) pass: bool,
}

impl SummaryRow {
    /// A row; `dissertation` None prints `-`.
    pub(crate) fn new(
        fixture: impl Into<String>,
        check: impl Into<String>,
        ours: impl Into<String>,
        dissertation: Option<String>,
        pass: bool,
    ) -> Self {
        Self {
            fixture: fixture.into(),
            check: check.into(),
            ours: ours.into(),
            dissertation: dissertation.unwrap_or_else(|| "-".to_string()),
            pass,
        }
    }
}

/// The table as text, with a closing count line.
pub(crate) fn render(rows: &[SummaryRow]) -> String {
    let w = |f: fn(&SummaryRow) -> &str, title: &str| {
        rows.iter().map(|r| f(r).len()).max().unwrap_or(0).max(title.len())
    };
    let (wf, wc, wo, wd) = (
        w(|r| r.fixture.as_str(), "fixture"),
        w(|r| r.check.as_str(), "check"),
        w(|r| r.ours.as_str(), "ours"),
        w(|r| r.dissertation.as_str(), "dissertation"),
    );
    let mut o = String::new();
    let line = |o: &mut String, f: &str, c: &str, us: &str, d: &str, p: &str| {
        o.push_str(&format!("{f:<wf$} | {c:<wc$} | {us:>wo$} | {d:>wd$} | {p}\n"));
    };
    line(&mut o, "fixture", "check", "ours", "dissertation", "pass/fail");
    o.push_str(&format!(
        "{}-|-{}-|-{}-|-{}-|-{}\n",
        "-".repeat(wf),
        "-".repeat(wc),
        "-".repeat(wo),
        "-".repeat(wd),
        "-".repeat(9)
    ));
    for r in rows {
        line(&mut o, &r.fixture, &r.check, &r.ours, &r.dissertation, if r.pass { "pass" } else { "FAIL" });
    }
    let failed = rows.iter().filter(|r| !r.pass).count();
    o.push_str(&format!("summary: {} checks, {} passed, {failed} failed\n", rows.len(), rows.len() - failed));
    o
}

/// Whether every row passes.
pub(crate) fn all_pass(rows: &[SummaryRow]) -> bool {
    rows.iter().all(|r| r.pass)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_marks_failures_and_counts_them() {
        let rows = vec![
            SummaryRow::new(
                "astron-exp3-3.3 (Table 2.10)",
                "full strategy 5 cost",
                "3.92",
                Some("3.91".into()),
                true,
            ),
            SummaryRow::new("hri-1.2", "final held r", "0.30", Some("0.45".into()), false),
            SummaryRow::new("movement-default", "geometric strategy 1 cost", "5.10", None, true),
        ];
        let t = render(&rows);
        let lines: Vec<&str> = t.lines().collect();
        assert!(lines[0].starts_with("fixture") && lines[0].ends_with("pass/fail"), "{t}");
        assert!(lines[2].ends_with("| pass") && lines[3].ends_with("| FAIL"), "{t}");
        assert!(lines[4].ends_with(" - | pass"), "{t}");
        assert_eq!(lines.last().copied(), Some("summary: 3 checks, 2 passed, 1 failed"));
        // every row has the same column layout
        let bars: Vec<usize> = [0, 2, 3, 4].iter().map(|&i| lines[i].find(" | ").unwrap()).collect();
        assert!(bars.iter().all(|b| *b == bars[0]), "{t}");
        assert!(!all_pass(&rows));
        assert!(all_pass(&rows[..1]));
    }
}
