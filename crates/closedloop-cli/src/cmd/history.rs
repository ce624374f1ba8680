//! Per-iteration logs of a run folder (`metrics.jsonl`, `history.jsonl`) on resume: the
//! lines of iterations that the saved state does not cover (logged, then killed before the
//! state was saved) are dropped, so that a redone iteration is not logged twice.

use anyhow::{Context, Result, bail};
use closedloop_data::atomic::write_file;
use std::path::Path;

/// Keeps the first `n` lines of the log at `path` (the iterations the saved state covers)
/// and returns them parsed; a log with fewer lines means the run folder was edited.
pub fn truncate(path: &Path, n: usize) -> Result<Vec<serde_json::Value>> {
    let text = std::fs::read_to_string(path).unwrap_or_default();
    let lines: Vec<&str> = text.lines().filter(|l| !l.trim().is_empty()).collect();
    if lines.len() < n {
        bail!(
            "{} has {} iterations, the saved state {n}: the run folder was edited",
            path.display(),
            lines.len()
        );
    }
    let kept = &lines[..n];
    let mut out = kept.join("\n");
    if !out.is_empty() {
        out.push('\n');
    }
    write_file(path, out.as_bytes())?;
    kept.iter()
        .map(|l| serde_json::from_str(l).with_context(|| path.display().to_string()))
        .collect()
}
