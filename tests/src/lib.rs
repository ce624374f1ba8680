//! Helpers for the end-to-end CLI tests: the `closedloop` binary, the project's Python, and
//! temporary folders.

use std::path::PathBuf;

/// The workspace root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// A command running the `closedloop` binary built in this workspace's target folder, in the
/// workspace root.
pub fn closedloop() -> assert_cmd::Command {
    let exe = std::env::current_exe().expect("test exe");
    let dir = exe
        .parent()
        .and_then(|d| d.parent())
        .expect("target profile dir");
    let bin = dir.join("closedloop");
    assert!(
        bin.exists(),
        "{} not built: run `cargo build -p closedloop-cli` (scripts/test.sh does)",
        bin.display()
    );
    let mut c = assert_cmd::Command::new(bin);
    c.current_dir(root());
    c
}

/// The project's Python (installed by scripts/setup.sh), with mujoco, pyarrow and numpy.
pub fn python() -> std::process::Command {
    let py = std::env::var_os("CLOSEDLOOP_PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|| root().join(".venv/bin/python"));
    assert!(
        py.exists(),
        "{} missing: run scripts/setup.sh",
        py.display()
    );
    std::process::Command::new(py)
}

/// The Python of LeRobot's venv (installed outside the clone by scripts/setup.sh:
/// `$CLOSEDLOOP_LEROBOT_VENV`, by default `~/.cache/closedloop/lerobot-0.4.4`).
pub fn lerobot_python() -> std::process::Command {
    let venv = std::env::var_os("CLOSEDLOOP_LEROBOT_VENV")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(std::env::var_os("HOME").unwrap_or_default())
                .join(".cache/closedloop/lerobot-0.4.4")
        });
    let py = venv.join("bin/python");
    assert!(
        py.exists(),
        "{} missing: scripts/setup.sh installs LeRobot there (unless CLOSEDLOOP_SKIP_LEROBOT=1)",
        py.display()
    );
    let mut c = std::process::Command::new(py);
    c.current_dir(root())
        .env("HF_HUB_OFFLINE", "1")
        .env("HF_DATASETS_OFFLINE", "1")
        .env("HF_HOME", std::env::temp_dir().join("closedloop-hf-home"));
    c
}

/// Runs `python -c script args…` with the project's Python and asserts that it succeeded
/// (the failure names `what` and shows Python's stderr).
pub fn run_python_check<A: AsRef<std::ffi::OsStr>>(what: &str, script: &str, args: &[A]) {
    let out = python()
        .arg("-c")
        .arg(script)
        .args(args)
        .output()
        .expect("python");
    assert!(
        out.status.success(),
        "{what} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The folder's entries (to check that failures leave no partial output), without the
/// `.closedloop` marker every folder closedloop writes carries.
pub fn entries(dir: &std::path::Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .map(|r| {
            r.flatten()
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .filter(|n| n != closedloop_data::atomic::MARKER_FILE)
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

/// `closedloop --quiet train traj --checkpoints DIR ARGS…`, asserted by the caller.
pub fn train_traj(dir: &std::path::Path, args: &[&str]) -> assert_cmd::assert::Assert {
    closedloop()
        .args(["--quiet", "train", "traj", "--checkpoints"])
        .arg(dir)
        .args(args)
        .assert()
}

/// A `train traj` run folder's `history.jsonl`, one value per iteration.
pub fn traj_history(run: &std::path::Path) -> Vec<serde_json::Value> {
    std::fs::read_to_string(run.join("history.jsonl"))
        .expect("history.jsonl")
        .lines()
        .map(|l| serde_json::from_str(l).expect("json line"))
        .collect()
}

/// Runs `closedloop args…` and SIGKILLs it once the log at `log` has `lines` lines
/// (checked every `poll_ms`); fails if the run ends first or makes no progress within
/// `timeout_s` seconds.
pub fn kill_after_lines<I, S>(
    args: I,
    log: &std::path::Path,
    lines: usize,
    timeout_s: u64,
    poll_ms: u64,
) where
    I: IntoIterator<Item = S>,
    S: AsRef<std::ffi::OsStr>,
{
    let exe = closedloop().get_program().to_owned();
    let mut child = std::process::Command::new(&exe)
        .args(args)
        .current_dir(root())
        .spawn()
        .expect("spawn");
    let started = std::time::Instant::now();
    while std::fs::read_to_string(log).map_or(0, |t| t.lines().count()) < lines {
        assert!(
            started.elapsed().as_secs() < timeout_s,
            "run did not progress"
        );
        assert!(
            child.try_wait().expect("wait").is_none(),
            "run ended before the kill"
        );
        std::thread::sleep(std::time::Duration::from_millis(poll_ms));
    }
    child.kill().expect("SIGKILL");
    child.wait().expect("reap");
}
