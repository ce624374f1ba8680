//! A run folder's `state/` for `--resume`, shared by the trainers' resumes: opening it
//! with one clear error when the run or its state is missing, tensors of several nets in
//! one checkpoint under `<part>/` prefixes, optimiser records as hex inside the JSON, and
//! the check that a resume keeps the run's settings.

use anyhow::{Context, Result, bail};
use closedloop_data::{Checkpoint, RunDir};
use closedloop_nets::NamedTensors;
use std::path::{Path, PathBuf};

/// The run's `state/` folder.
pub fn state_dir(run: &RunDir) -> PathBuf {
    run.path().join("state")
}

/// Loads `state/`; a missing run or state is an error saying so (`saved_when`: when the
/// trainer writes it, for the message).
pub fn open_state(run: &RunDir, saved_when: &str) -> Result<(PathBuf, Checkpoint)> {
    let dir = state_dir(run);
    if !run.path().is_dir() {
        bail!(
            "--resume: there is no run folder {} to resume",
            run.path().display()
        );
    }
    if !dir.is_dir() {
        bail!(
            "--resume: {} has no state/ (a run saves it {saved_when}, or it was written by an \
             older closedloop)",
            run.path().display()
        );
    }
    let ck = Checkpoint::load(&dir)?;
    Ok((dir, ck))
}

/// Writes `state/` atomically: every part's tensors under `<part>/`, and `config`.
pub fn save_parts(
    run: &RunDir,
    parts: &[(&str, Option<&NamedTensors>)],
    config: &serde_json::Value,
) -> Result<()> {
    let mut tensors = NamedTensors::new();
    for (part, t) in parts {
        for (name, v) in t.iter().copied().flatten() {
            tensors.insert(format!("{part}/{name}"), v.clone());
        }
    }
    Checkpoint::save(&state_dir(run), &tensors, config, &serde_json::json!({}))?;
    Ok(())
}

/// `state/`'s config and each of `parts`' tensors (empty for a part that was not saved).
pub fn load_parts(
    run: &RunDir,
    parts: &[&str],
    saved_when: &str,
) -> Result<(PathBuf, serde_json::Value, Vec<NamedTensors>)> {
    let (dir, ck) = open_state(run, saved_when)?;
    let mut out = vec![NamedTensors::new(); parts.len()];
    for (name, v) in ck.tensors {
        let (k, rest) = name
            .split_once('/')
            .and_then(|(part, rest)| Some((parts.iter().position(|p| *p == part)?, rest)))
            .with_context(|| format!("{}: unexpected tensor '{name}'", dir.display()))?;
        out[k].insert(rest.to_string(), v);
    }
    Ok((dir, ck.config, out))
}

/// Bytes as lower-case hex (the optimiser's record inside a JSON state file).
pub fn to_hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// The bytes of [`to_hex`]'s text; damaged text is an error naming `dir`.
pub fn from_hex(text: &str, dir: &Path) -> Result<Vec<u8>> {
    let hex = text.as_bytes();
    if !hex.len().is_multiple_of(2) {
        bail!("{}: damaged optimiser state", dir.display());
    }
    hex.chunks(2)
        .map(|p| {
            std::str::from_utf8(p)
                .ok()
                .and_then(|s| u8::from_str_radix(s, 16).ok())
        })
        .collect::<Option<Vec<u8>>>()
        .with_context(|| format!("{}: damaged optimiser state", dir.display()))
}

/// Refuses a resume whose settings (a JSON object; top-level keys compared) differ from
/// the run's, naming each difference.
pub fn check_same_json(saved: &serde_json::Value, now: &serde_json::Value) -> Result<()> {
    let (Some(a), Some(b)) = (saved.as_object(), now.as_object()) else {
        return Ok(());
    };
    let diffs: Vec<String> = a
        .iter()
        .filter(|(k, v)| b.get(*k) != Some(v))
        .map(|(k, v)| {
            format!(
                "{k}: the run has {v}, this command {}",
                b.get(k).cloned().unwrap_or_default()
            )
        })
        .collect();
    if !diffs.is_empty() {
        bail!(
            "--resume keeps the run's settings and data; this command changes them ({}): \
             drop those flags, or start a new run",
            diffs.join("; ")
        );
    }
    Ok(())
}
