//! Atomic file output: write a temporary file next to the target, then
//! rename it over the target, so readers never see a partial file.

use std::fs::{File, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

static COUNTER: AtomicU64 = AtomicU64::new(0);

/// Creates a fresh temporary file in `dir` named after `name`.
fn create_temp(dir: &Path, name: &str) -> io::Result<(PathBuf, File)> {
    let pid = std::process::id();
    loop {
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let tmp = dir.join(format!(".{name}.tmp-{pid}-{n}"));
        match OpenOptions::new().write(true).create_new(true).open(&tmp) {
            Ok(f) => return Ok((tmp, f)),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists && n < u64::MAX => continue,
            Err(e) => return Err(e),
        }
    }
}

/// Writes `bytes` to `path` atomically: to a temporary file in the same
/// folder (flushed to disk), then renamed over `path`. On any error the
/// temporary file is removed and `path` is left as it was (absent or with
/// its old content); no partial output file is ever left behind.
///
/// Fails (creating nothing) when the folder does not exist or `path` has no
/// file name.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let name = path.file_name().and_then(|n| n.to_str()).ok_or_else(|| {
        io::Error::new(io::ErrorKind::InvalidInput, format!("'{}' does not name a file", path.display()))
    })?;
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let (tmp, mut file) = create_temp(dir, name)?;
    let written = file.write_all(bytes).and_then(|()| file.sync_all());
    drop(file);
    let result = written.and_then(|()| std::fs::rename(&tmp, path));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("actgraph-render-atomic-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    fn entries(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn writes_and_replaces_without_leftovers() {
        let d = scratch("ok");
        let p = d.join("fig.svg");
        write_atomically(&p, b"<svg>one</svg>").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"<svg>one</svg>");
        write_atomically(&p, b"<svg>two</svg>").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"<svg>two</svg>");
        assert_eq!(entries(&d), vec!["fig.svg".to_string()]);
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn missing_folder_is_an_error_and_creates_nothing() {
        let d = scratch("missing");
        let p = d.join("no-such-folder").join("fig.svg");
        let err = write_atomically(&p, b"x").unwrap_err();
        assert_eq!(err.kind(), io::ErrorKind::NotFound);
        assert!(!p.exists());
        assert!(!d.join("no-such-folder").exists());
        assert!(entries(&d).is_empty());
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn failed_rename_removes_the_temp_file() {
        let d = scratch("rename");
        // The target is a non-empty folder: the rename fails.
        let p = d.join("taken");
        std::fs::create_dir_all(p.join("inside")).unwrap();
        assert!(write_atomically(&p, b"x").is_err());
        assert_eq!(entries(&d), vec!["taken".to_string()]);
        assert!(p.is_dir());
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn path_without_file_name_is_rejected() {
        assert_eq!(write_atomically(Path::new("/"), b"x").unwrap_err().kind(), io::ErrorKind::InvalidInput);
    }
}
