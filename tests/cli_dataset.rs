//! `closedloop dataset record|info|validate`, and interoperability with Python's pyarrow in
//! both directions.

use closedloop_e2e::{closedloop, run_python_check};
use predicates::str::contains;

#[test]
fn recorded_dataset_is_read_by_pyarrow_with_the_documented_schema() {
    let dir = tempfile::tempdir().expect("tempdir");
    let ds = dir.path().join("reacher_demo");
    closedloop()
        .args([
            "dataset",
            "record",
            "--scene",
            "reacher_v1",
            "--episodes",
            "3",
            "--camera",
            "top",
            "--size",
            "32x24",
            "--seed",
            "7",
        ])
        .arg("--out")
        .arg(&ds)
        .assert()
        .success()
        .stdout(contains("3 episodes, 150 frames, 50 fps"))
        .stdout(contains("success 3/3"));
    let script = r#"
import json, sys, io
import pyarrow.parquet as pq
root = sys.argv[1]
info = json.load(open(f"{root}/meta/info.json"))
assert info["codebase_version"] == "v3.0" and info["fps"] == 50 and info["total_episodes"] == 3, info
t = pq.read_table(f"{root}/data/chunk-000/file-000.parquet")
assert t.num_rows == 150
s = t.schema
assert str(s.field("observation.state").type) == "fixed_size_list<item: float>[12]", s
assert str(s.field("action").type) == "fixed_size_list<item: float>[2]", s
assert str(s.field("observation.images.top").type) == "struct<bytes: binary, path: string>", s
for c in ["timestamp", "frame_index", "episode_index", "index", "task_index", "next.reward", "next.success"]:
    assert c in t.column_names, c
assert info["features"]["observation.state"]["names"][:2] == ["cos:qpos:joint0", "cos:qpos:joint1"]
assert info["features"]["action"]["names"] == ["ctrl:joint0", "ctrl:joint1"]
row = t.slice(60, 1).to_pylist()[0]
assert row["episode_index"] == 1 and row["frame_index"] == 10 and row["index"] == 60
assert abs(row["timestamp"] - 0.2) < 1e-6
png = row["observation.images.top"]["bytes"]
assert png[:8] == b"\x89PNG\r\n\x1a\n"
ep = pq.read_table(f"{root}/meta/episodes/chunk-000/file-000.parquet").to_pylist()
assert [e["length"] for e in ep] == [50, 50, 50] and ep[2]["dataset_from_index"] == 100
tasks = pq.read_table(f"{root}/meta/tasks.parquet").to_pylist()
assert tasks[0]["task_index"] == 0 and "reacher_v1" in tasks[0]["task"]
stats = json.load(open(f"{root}/meta/stats.json"))
assert len(stats["observation.state"]["mean"]) == 12 and stats["observation.images.top"]["mean"][0][0][0] > 0
# LeRobot's conventions: quantiles everywhere, image count in frames, bools counted as 0/1.
for key in ["observation.state", "action", "observation.images.top", "next.success"]:
    for q in ["q01", "q10", "q50", "q90", "q99"]:
        assert q in stats[key], (key, q)
img = stats["observation.images.top"]
assert img["count"] == [150], img["count"]
assert all(img["q01"][c][0][0] <= img["q50"][c][0][0] <= img["q99"][c][0][0] for c in range(3))
st = stats["observation.state"]
assert all(st["min"][d] <= st["q10"][d] <= st["q90"][d] <= st["max"][d] for d in range(12))
assert stats["next.success"]["max"] == [1.0] and stats["next.success"]["min"] == [0.0]
et = pq.read_table(f"{root}/meta/episodes/chunk-000/file-000.parquet")
assert str(et.schema.field("stats/observation.images.top/mean").type) == "list<item: list<item: list<item: double>>>", et.schema
assert str(et.schema.field("stats/action/count").type) == "list<item: int64>", et.schema
assert et.column("stats/observation.images.top/count").to_pylist() == [[50], [50], [50]]
assert len(et.column("stats/observation.images.top/q50").to_pylist()[0]) == 3
print("ok")
"#;
    run_python_check("pyarrow check", script, &[&ds]);
    closedloop()
        .args(["dataset", "info", "--json"])
        .arg(&ds)
        .assert()
        .success()
        .stdout(contains("\"frames\": 150"));
}

/// A LeRobot-v3-layout dataset written by plain pyarrow (as `lerobot` would) is validated.
#[test]
fn python_written_dataset_validates_and_broken_ones_do_not() {
    let dir = tempfile::tempdir().expect("tempdir");
    let ds = dir.path().join("from_python");
    let script = r#"
import json, os, sys
import numpy as np, pyarrow as pa, pyarrow.parquet as pq
root, mode = sys.argv[1], sys.argv[2]
os.makedirs(f"{root}/meta/episodes/chunk-000"); os.makedirs(f"{root}/data/chunk-000")
fps, lengths = 10, [4, 6]
n = sum(lengths)
ep = np.repeat(np.arange(2), lengths); fi = np.concatenate([np.arange(l) for l in lengths])
state = np.random.default_rng(0).normal(size=(n, 3)).astype(np.float32)
if mode == "nan": state[7, 1] = np.nan
st = pa.FixedSizeListArray.from_arrays(pa.array(state.reshape(-1)), 3)
act = pa.array(np.linspace(-1, 1, n).astype(np.float32))
t = pa.table({"observation.state": st, "action": act, "timestamp": pa.array((fi / fps).astype(np.float32)),
              "frame_index": pa.array(fi), "episode_index": pa.array(ep), "index": pa.array(np.arange(n)),
              "task_index": pa.array(np.zeros(n, dtype=np.int64))})
if mode == "schema": t = t.drop_columns(["action"])
pq.write_table(t, f"{root}/data/chunk-000/file-000.parquet")
from_ = np.cumsum([0] + lengths[:-1])
pq.write_table(pa.table({"episode_index": [0, 1], "tasks": [["push"], ["push"]], "length": lengths,
    "data/chunk_index": [0, 0], "data/file_index": [0, 0], "dataset_from_index": from_.tolist(),
    "dataset_to_index": (from_ + lengths).tolist(), "meta/episodes/chunk_index": [0, 0], "meta/episodes/file_index": [0, 0]}),
    f"{root}/meta/episodes/chunk-000/file-000.parquet")
pq.write_table(pa.table({"task_index": [0], "__index_level_0__": ["push"]}), f"{root}/meta/tasks.parquet")
scalar = lambda d: {"dtype": d, "shape": [1], "names": None}
info = {"codebase_version": "v3.0", "robot_type": "python", "total_episodes": 2, "total_frames": n, "total_tasks": 1,
        "chunks_size": 1000, "data_files_size_in_mb": 100, "video_files_size_in_mb": 500, "fps": fps,
        "splits": {"train": "0:2"}, "data_path": "data/chunk-{chunk_index:03d}/file-{file_index:03d}.parquet",
        "video_path": None, "features": {
            "observation.state": {"dtype": "float32", "shape": [3], "names": ["qpos:a", "qpos:b", "qvel:a"]},
            "action": {"dtype": "float32", "shape": [1], "names": ["ctrl:a"]},
            "timestamp": scalar("float32"), "frame_index": scalar("int64"), "episode_index": scalar("int64"),
            "index": scalar("int64"), "task_index": scalar("int64")}}
json.dump(info, open(f"{root}/meta/info.json", "w"))
s = {k: {"mean": [0.0]} for k in ["observation.state", "action"]}
json.dump(s, open(f"{root}/meta/stats.json", "w"))
"#;
    let make = |name: &str, mode: &str| {
        let p = dir.path().join(name);
        run_python_check(
            "building the dataset",
            script,
            &[p.as_os_str(), mode.as_ref()],
        );
        p
    };
    let _ = ds;
    let good = make("good", "ok");
    closedloop()
        .args(["dataset", "validate"])
        .arg(&good)
        .assert()
        .success()
        .stdout(contains("2 episodes, 10 frames at 10 fps"));
    let nan = make("nan", "nan");
    closedloop()
        .args(["dataset", "validate"])
        .arg(&nan)
        .assert()
        .failure()
        .code(1)
        .stderr(contains("observation.state").and(contains("episode 1 frame 3")));
    let schema = make("schema", "schema");
    closedloop()
        .args(["dataset", "validate"])
        .arg(&schema)
        .assert()
        .failure()
        .stderr(contains("'action'"));
}

use predicates::prelude::PredicateBooleanExt;

/// Each damage of issue 32's probe, through the CLI: `dataset validate` exits 1 with one
/// line naming what is wrong (header fields, a dtype other than declared, damaged images
/// after an episode's first frame, an oversized info.json).
#[test]
fn validate_refuses_each_damaged_header_dtype_and_image_in_one_line() {
    let dir = tempfile::tempdir().expect("tempdir");
    let base = dir.path().join("base");
    closedloop()
        .args([
            "-q",
            "dataset",
            "record",
            "--scene",
            "reacher_v1",
            "--episodes",
            "2",
        ])
        .args(["--camera", "top", "--size", "32x24", "--out"])
        .arg(&base)
        .assert()
        .success();
    let copy = |name: &str| {
        let to = dir.path().join(name);
        let o = std::process::Command::new("cp")
            .arg("-r")
            .arg(&base)
            .arg(&to)
            .output()
            .expect("cp");
        assert!(o.status.success());
        to
    };
    let refused = |ds: &std::path::Path, needle: &str| {
        let out = closedloop()
            .args(["dataset", "validate"])
            .arg(ds)
            .output()
            .expect("run");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{needle}: {err}");
        assert!(err.contains(needle), "expected '{needle}' in: {err}");
        assert_eq!(err.trim().lines().count(), 1, "one line: {err}");
    };
    let edit_info = |ds: &std::path::Path, f: &dyn Fn(&mut serde_json::Value)| {
        let p = ds.join("meta/info.json");
        let mut v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&p).expect("read")).expect("json");
        f(&mut v);
        std::fs::write(&p, serde_json::to_string(&v).expect("json")).expect("write");
    };
    let ds = copy("names");
    edit_info(&ds, &|v| {
        v["features"]["action"]["names"] = serde_json::json!(["ctrl:joint0"])
    });
    refused(&ds, "has 1 name(s) for shape [2]");
    let ds = copy("splits");
    edit_info(&ds, &|v| v["splits"]["train"] = "5:-3".into());
    refused(&ds, "split 'train' is \"5:-3\"");
    let ds = copy("chunks");
    edit_info(&ds, &|v| v["chunks_size"] = 0.into());
    refused(&ds, "chunks_size is 0");
    let ds = copy("huge_info");
    std::fs::write(ds.join("meta/info.json"), vec![b' '; 65 << 20]).expect("write");
    refused(&ds, "capped at 64 MB");
    // Data-file damage, written with pyarrow: a float64 action, a truncated PNG and a
    // PNG whose header claims 60000 x 60000 pixels, each at episode 1 frame 3.
    let script = r#"
import sys, struct, zlib
import pyarrow as pa, pyarrow.parquet as pq
root, mode = sys.argv[1], sys.argv[2]
path = f"{root}/data/chunk-000/file-000.parquet"
t = pq.read_table(path)
if mode == "f64":
    i = t.schema.get_field_index("action")
    col = t.column("action").cast(pa.list_(pa.float64(), 2))
    t = t.set_column(i, pa.field("action", col.type), col)
else:
    ep = t.column("episode_index").to_pylist()
    row = ep.index(1) + 3
    i = t.schema.get_field_index("observation.images.top")
    imgs = t.column(i).to_pylist()
    png = imgs[row]["bytes"]
    if mode == "truncated":
        png = png[: len(png) // 2]
    else:
        ihdr = b"IHDR" + struct.pack(">II", 60000, 60000) + png[24:29]
        png = png[:12] + ihdr + struct.pack(">I", zlib.crc32(ihdr)) + png[33:]
    imgs[row] = {"bytes": png, "path": imgs[row]["path"]}
    t = t.set_column(i, t.schema.field(i), pa.array(imgs, type=t.schema.field(i).type))
pq.write_table(t, path)
"#;
    for (mode, needle) in [
        ("f64", "'action'"),
        ("truncated", "episode 1 frame 3"),
        ("huge", "image is 60000x60000"),
    ] {
        let ds = copy(mode);
        run_python_check(mode, script, &[ds.as_os_str(), mode.as_ref()]);
        refused(&ds, needle);
    }
    closedloop()
        .args(["dataset", "validate"])
        .arg(&base)
        .assert()
        .success();
}
