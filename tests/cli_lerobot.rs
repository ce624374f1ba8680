//! Interoperability with the real LeRobot package (0.4.4).
//!
//! Without LeRobot at test time: `datasets/fixtures/lerobot_video_av1`, a video dataset
//! LeRobot wrote (`bench/lerobot/make_video_fixture.py`), is validated, decoded to the
//! pixels it was made from, trained on with `train pose`, and refused clearly when damaged.
//! With LeRobot's venv (scripts/setup.sh): our image dataset goes through LeRobot's
//! `split_dataset` / `delete_episodes` and `lerobot-train --steps 2` with MEAN_STD and
//! QUANTILES normalisation, and a video dataset LeRobot writes from our pendubot fixture is
//! validated and diagnosed by `gap diagnose`.

use closedloop_data::lerobot::{Column, Dataset};
use closedloop_e2e::{closedloop, lerobot_python, root};
use predicates::str::contains;
use std::path::{Path, PathBuf};

fn fixture() -> PathBuf {
    root().join("datasets/fixtures/lerobot_video_av1")
}

/// The fixture's frame `k` of episode `ep` (bench/lerobot/make_video_fixture.py).
fn square_frame(ep: usize, k: usize) -> Vec<u8> {
    let (cx, cy) = (12 + (k * 2 + ep * 5) % 40, 12 + (k * 3 + ep * 7) % 40);
    let mut out = Vec::with_capacity(64 * 64 * 3);
    for y in 0..64usize {
        for x in 0..64usize {
            if x.abs_diff(cx) <= 5 && y.abs_diff(cy) <= 5 {
                out.extend([255, 255, 255]);
            } else {
                out.extend([(4 * x) as u8, (4 * y) as u8, (40 + 10 * ep) as u8]);
            }
        }
    }
    out
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).expect("mkdir");
    for e in std::fs::read_dir(from).expect("read_dir").flatten() {
        let target = to.join(e.file_name());
        if e.path().is_dir() {
            copy_dir(&e.path(), &target);
        } else {
            std::fs::copy(e.path(), &target).expect("copy");
        }
    }
}

#[test]
fn a_lerobot_video_dataset_is_validated_decoded_and_trained_on() {
    closedloop()
        .args(["dataset", "validate"])
        .arg(fixture())
        .assert()
        .success()
        .stdout(contains("valid"));
    closedloop()
        .args(["dataset", "info"])
        .arg(fixture())
        .assert()
        .success()
        .stdout(contains("observation.images.top"))
        .stdout(contains("Video"));
    let ds = Dataset::open(&fixture()).expect("open");
    let Some(Column::Video {
        height,
        width,
        frames,
    }) = ds.column("observation.images.top")
    else {
        panic!("the camera is not read as video");
    };
    assert_eq!((*height, *width, frames.len()), (64, 64, 60));
    for e in &ds.episodes {
        for k in 0..e.length {
            let want = square_frame(e.index, k);
            let got = &frames[e.from + k];
            let err = got
                .iter()
                .zip(&want)
                .map(|(a, b)| f64::from(a.abs_diff(*b)))
                .sum::<f64>()
                / want.len() as f64;
            assert!(err < 6.0, "episode {} frame {k}: mean error {err}", e.index);
            // And not the neighbouring frame's picture.
            if k + 1 < e.length {
                let next = square_frame(e.index, k + 1);
                let other = got
                    .iter()
                    .zip(&next)
                    .map(|(a, b)| f64::from(a.abs_diff(*b)))
                    .sum::<f64>()
                    / want.len() as f64;
                assert!(
                    other > err,
                    "episode {} frame {k} looks like frame {}",
                    e.index,
                    k + 1
                );
            }
        }
    }
    let tmp = tempfile::tempdir().expect("tmp");
    closedloop()
        .args(["-q", "train", "pose", "--epochs", "2", "--dataset"])
        .arg(fixture())
        .arg("--checkpoints")
        .arg(tmp.path())
        .args(["--run", "pose-video"])
        .assert()
        .success();
    assert!(
        tmp.path()
            .join("pose-video/final/model.safetensors")
            .is_file()
    );
}

/// A copy of the fixture with `edit` applied must fail validation with `needle` on one line.
fn refused(edit: impl FnOnce(&Path), needle: &str) {
    let tmp = tempfile::tempdir().expect("tmp");
    let ds = tmp.path().join("ds");
    copy_dir(&fixture(), &ds);
    edit(&ds);
    let out = closedloop()
        .args(["dataset", "validate"])
        .arg(&ds)
        .output()
        .expect("run");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success(),
        "validated a damaged dataset ({needle})"
    );
    assert!(err.contains(needle), "expected '{needle}' in: {err}");
    assert_eq!(err.trim().lines().count(), 1, "one line: {err}");
}

fn edit_info(ds: &Path, f: impl FnOnce(&mut serde_json::Value)) {
    let p = ds.join("meta/info.json");
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&p).expect("read")).expect("json");
    f(&mut v);
    std::fs::write(&p, serde_json::to_string_pretty(&v).expect("json")).expect("write");
}

const VIDEO: &str = "videos/observation.images.top/chunk-000/file-000.mp4";

#[test]
fn damaged_video_datasets_are_refused_with_one_line() {
    refused(
        |ds| std::fs::remove_file(ds.join(VIDEO)).expect("rm"),
        "missing video file",
    );
    refused(
        |ds| {
            let p = ds.join(VIDEO);
            let b = std::fs::read(&p).expect("read");
            std::fs::write(&p, &b[..b.len() / 2]).expect("truncate");
        },
        "video",
    );
    refused(
        |ds| std::fs::write(ds.join(VIDEO), b"not an mp4").expect("write"),
        "cannot open",
    );
    refused(
        |ds| {
            edit_info(ds, |v| {
                v["video_path"] = "../outside/{video_key}/file-{file_index:03d}.mp4".into();
            })
        },
        "outside",
    );
    refused(
        |ds| {
            edit_info(ds, |v| {
                v["features"]["observation.images.top"]["shape"] = serde_json::json!([32, 32, 3]);
            })
        },
        "info.json declares [32, 32, 3]",
    );
    refused(
        |ds| edit_info(ds, |v| v["fps"] = 7.into()),
        "does not match fps",
    );
}

#[test]
fn our_image_dataset_survives_lerobot_editing_and_training() {
    let tmp = tempfile::tempdir().expect("tmp");
    let ds = tmp.path().join("ours");
    closedloop()
        .args([
            "-q",
            "dataset",
            "record",
            "--scene",
            "reacher_v1",
            "--episodes",
            "4",
            "--camera",
            "top",
            "--size",
            "64x64",
            "--seed",
            "3",
            "--out",
        ])
        .arg(&ds)
        .assert()
        .success();
    let script = root().join("tests/lerobot/roundtrip.py");
    let run = |args: &[&std::ffi::OsStr]| {
        let o = lerobot_python()
            .arg(&script)
            .args(args)
            .output()
            .expect("python");
        assert!(
            o.status.success(),
            "{:?}: {}",
            args,
            String::from_utf8_lossy(&o.stderr)
        );
        String::from_utf8_lossy(&o.stdout).to_string()
    };
    let work = tmp.path().join("work");
    let out = run(&["edit".as_ref(), ds.as_os_str(), work.as_os_str()]);
    assert!(out.contains("split train 3 val 1, deleted -> 3"), "{out}");
    // What LeRobot wrote is still a dataset we read.
    let train_split = out
        .lines()
        .find_map(|l| l.strip_prefix("split_train="))
        .expect("split path")
        .to_string();
    closedloop()
        .args(["dataset", "validate", &train_split])
        .assert()
        .success();
    for mode in ["MEAN_STD", "QUANTILES"] {
        let dest = tmp.path().join(format!("train-{mode}"));
        let out = run(&[
            "train".as_ref(),
            train_split.as_ref(),
            dest.as_os_str(),
            mode.as_ref(),
        ]);
        assert!(out.contains(&format!("lerobot-train {mode}: ok")), "{out}");
    }
}

#[test]
fn a_video_dataset_lerobot_writes_from_our_data_is_diagnosed() {
    let tmp = tempfile::tempdir().expect("tmp");
    let video = tmp.path().join("pendubot_video");
    let o = lerobot_python()
        .arg(root().join("tests/lerobot/roundtrip.py"))
        .arg("video")
        .arg(root().join("datasets/fixtures/gap_pendubot_withheld"))
        .arg(&video)
        .output()
        .expect("python");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    closedloop()
        .args(["dataset", "validate"])
        .arg(&video)
        .assert()
        .success();
    let report = tmp.path().join("report");
    closedloop()
        .args([
            "-q",
            "gap",
            "diagnose",
            "--scene",
            "gap_pendubot_v1",
            "--real",
        ])
        .arg(&video)
        .arg("--out")
        .arg(&report)
        .assert()
        .success();
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(report.join("report.json")).expect("report"))
            .expect("json");
    let text = r["verdict"].to_string();
    assert!(text.contains("body_mass"), "verdict: {text}");
}
