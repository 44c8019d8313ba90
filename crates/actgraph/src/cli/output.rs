//! Writing to standard output without panicking when the reader is gone
//! (`actgraph plan ... | head`).

use std::io::Write;

/// Writes `text` to stdout; a closed pipe is not an error worth a panic.
pub(crate) fn emit(text: &str) {
    let mut out = std::io::stdout().lock();
    let _ = out.write_all(text.as_bytes()).and_then(|()| out.flush());
}

/// Writes a report as pretty JSON and a newline.
pub(crate) fn emit_json<T: serde::Serialize>(report: &T) {
    emit(&crate::cli::json::pretty(report));
}
