//! Checks of the source tree that should always hold (run by `cargo test`):
//! every Rust file of a library, plugin or the cli starts with `//!` docs,
//! libraries do not print to stdout, and no placeholder macros remain.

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
            let in_cli = p.components().any(|c| c.as_os_str() == "actgraph-cli");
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
