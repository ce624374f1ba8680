//! Hostile and damaged datasets: paths that leave the root, header fields that break the
//! reader's assumptions, dtypes other than declared, damaged images after the first frame;
//! and LeRobot's looser spellings (names dicts, float sizes) that must still be read.

use super::tests::write_small;
use super::*;
use arrow::array::{Array, ArrayRef, AsArray, BinaryArray, RecordBatch, StructArray};
use std::path::Path;
use std::sync::Arc;

fn fresh(dir: &Path, name: &str) -> std::path::PathBuf {
    let root = dir.join(name);
    write_small(&root);
    root
}

fn edit_info(root: &Path, f: impl FnOnce(&mut serde_json::Value)) {
    let p = root.join("meta/info.json");
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&p).expect("read")).expect("json");
    f(&mut v);
    std::fs::write(&p, serde_json::to_string_pretty(&v).expect("ser")).expect("write");
}

/// A named damage to a dataset and the words its refusal must contain.
type Case<T> = (&'static str, fn(&mut T), &'static str);

fn refusal(root: &Path) -> String {
    match Dataset::open(root) {
        Ok(_) => panic!("{} must be refused", root.display()),
        Err(e) => e.to_string(),
    }
}

#[test]
fn data_path_outside_the_root_is_refused() {
    let dir = tempfile::tempdir().expect("tempdir");
    // A copy of a valid data file outside, which an escaping template would reach.
    let good = fresh(dir.path(), "good");
    let outside = dir.path().join("outside.parquet");
    std::fs::copy(good.join("data/chunk-000/file-000.parquet"), &outside).expect("copy");
    for template in [
        "../outside.parquet".to_string(),
        outside.display().to_string(),
    ] {
        let root = fresh(dir.path(), "escape");
        std::fs::remove_file(root.join("data/chunk-000/file-000.parquet")).expect("rm");
        edit_info(&root, |v| v["data_path"] = template.clone().into());
        let e = refusal(&root);
        assert!(e.contains("inside its folder"), "{template}: {e}");
        std::fs::remove_dir_all(&root).expect("clean");
    }
    let root = fresh(dir.path(), "symlink");
    let data = root.join("data/chunk-000/file-000.parquet");
    std::fs::remove_file(&data).expect("rm");
    std::os::unix::fs::symlink(&outside, &data).expect("symlink");
    assert!(refusal(&root).contains("outside the dataset folder"));
}

#[test]
fn header_fields_are_checked() {
    let dir = tempfile::tempdir().expect("tempdir");
    let cases: [Case<serde_json::Value>; 5] = [
        (
            "splits",
            |v| v["splits"] = serde_json::json!({"train": "5:-3"}),
            "split 'train'",
        ),
        (
            "splits_range",
            |v| v["splits"] = serde_json::json!({"train": "0:9"}),
            "total_episodes (3)",
        ),
        (
            "chunks",
            |v| v["chunks_size"] = 0.into(),
            "chunks_size is 0",
        ),
        ("fps", |v| v["fps"] = 0.into(), "fps is 0"),
        (
            "names",
            |v| v["features"]["observation.state"]["names"] = serde_json::json!(["only_one"]),
            "1 name(s) for shape [2]",
        ),
    ];
    for (name, edit, expect) in cases {
        let root = fresh(dir.path(), name);
        edit_info(&root, edit);
        let e = refusal(&root);
        assert!(e.contains(expect), "{name}: {e}");
    }
}

#[test]
fn lerobot_names_dicts_and_float_sizes_are_read() {
    let dir = tempfile::tempdir().expect("tempdir");
    let root = fresh(dir.path(), "loose");
    edit_info(&root, |v| {
        v["data_files_size_in_mb"] = 100.5.into();
        v["features"]["observation.state"]["names"] =
            serde_json::json!({"motors": ["qpos:a", "qvel:a"]});
    });
    let ds = Dataset::open(&root).expect("LeRobot's spellings are valid");
    assert_eq!(
        ds.info.features["observation.state"].names.as_deref(),
        Some(&["qpos:a".to_string(), "qvel:a".to_string()][..])
    );
    assert!((ds.info.data_files_size_in_mb - 100.5).abs() < 1e-12);
}

/// Rewrites the data file with `column` replaced by `f(old column)`.
fn rewrite_column(root: &Path, column: &str, f: impl FnOnce(&dyn Array) -> ArrayRef) {
    let path = root.join("data/chunk-000/file-000.parquet");
    let b = tables::read(&path).expect("read");
    let i = b.schema().index_of(column).expect("column");
    let mut cols = b.columns().to_vec();
    cols[i] = f(cols[i].as_ref());
    let mut fields: Vec<arrow::datatypes::Field> = b
        .schema()
        .fields()
        .iter()
        .map(|x| x.as_ref().clone())
        .collect();
    fields[i] = arrow::datatypes::Field::new(column, cols[i].data_type().clone(), false);
    let b =
        RecordBatch::try_new(Arc::new(arrow::datatypes::Schema::new(fields)), cols).expect("batch");
    tables::write(&path, &b, &[]).expect("write");
}

#[test]
fn a_float64_column_declared_float32_is_refused() {
    let dir = tempfile::tempdir().expect("tempdir");
    let root = fresh(dir.path(), "f64");
    rewrite_column(&root, "action", |a| {
        arrow::compute::cast(a, &arrow::datatypes::DataType::Float64).expect("cast")
    });
    let e = refusal(&root);
    assert!(e.contains("'action'") && e.contains("Float32"), "{e}");
}

/// CRC-32 (IEEE) as PNG chunks carry it, bit by bit.
fn crc32(bytes: &[u8]) -> u32 {
    let mut c = 0xffff_ffffu32;
    for b in bytes {
        c ^= u32::from(*b);
        for _ in 0..8 {
            c = if c & 1 == 1 {
                0xedb8_8320 ^ (c >> 1)
            } else {
                c >> 1
            };
        }
    }
    !c
}

fn damage_frame(root: &Path, row: usize, damage: fn(&mut Vec<u8>)) {
    rewrite_column(root, "observation.images.top", |a| {
        let s = a.as_struct();
        let bytes = s.column_by_name("bytes").expect("bytes").as_binary::<i32>();
        let mut pngs: Vec<Vec<u8>> = bytes.iter().map(|b| b.expect("png").to_vec()).collect();
        damage(&mut pngs[row]);
        let fields = s.fields().clone();
        Arc::new(StructArray::new(
            fields,
            vec![
                Arc::new(BinaryArray::from_iter_values(
                    pngs.iter().map(Vec::as_slice),
                )),
                s.column_by_name("path").expect("path").clone(),
            ],
            None,
        ))
    });
}

#[test]
fn every_image_is_decoded_not_only_the_first_of_each_episode() {
    let dir = tempfile::tempdir().expect("tempdir");
    // Row 6 is the third frame of episode 1 (episode 0 has 4 frames).
    let cases: [Case<Vec<u8>>; 4] = [
        (
            // The image data chunk's CRC (not IEND's, which decoders may never reach).
            "crc",
            |p| {
                let at = p.windows(4).position(|w| w == b"IDAT").expect("IDAT");
                let len = u32::from_be_bytes([p[at - 4], p[at - 3], p[at - 2], p[at - 1]]);
                p[at + 4 + len as usize] ^= 0xff;
            },
            "episode 1 frame 2",
        ),
        (
            "truncated",
            |p| p.truncate(p.len() / 2),
            "episode 1 frame 2",
        ),
        (
            // IHDR width/height (bytes 16..24) claim 60000 x 60000, with a valid CRC so that
            // only the size check stands between the claim and a 10 GB allocation.
            "huge",
            |p| {
                p[16..20].copy_from_slice(&60000u32.to_be_bytes());
                p[20..24].copy_from_slice(&60000u32.to_be_bytes());
                let crc = crc32(&p[12..29]);
                p[29..33].copy_from_slice(&crc.to_be_bytes());
            },
            "image is 60000x60000",
        ),
        (
            "size",
            |p| {
                let mut out = Vec::new();
                image::RgbImage::new(5, 4)
                    .write_to(&mut std::io::Cursor::new(&mut out), image::ImageFormat::Png)
                    .expect("png");
                *p = out;
            },
            "image is 4x5",
        ),
    ];
    for (name, damage, expect) in cases {
        let root = fresh(dir.path(), name);
        damage_frame(&root, 6, damage);
        let e = refusal(&root);
        assert!(e.contains(expect), "{name}: {e}");
    }
}

/// Rewrites the episode table with `column` replaced by `f(old column)`.
fn rewrite_episodes(root: &Path, column: &str, f: impl FnOnce(&dyn Array) -> ArrayRef) {
    let path = root.join("meta/episodes/chunk-000/file-000.parquet");
    let b = tables::read(&path).expect("read");
    let i = b.schema().index_of(column).expect("column");
    let mut cols = b.columns().to_vec();
    cols[i] = f(cols[i].as_ref());
    let b = RecordBatch::try_new(b.schema(), cols).expect("batch");
    tables::write(&path, &b, &[]).expect("write");
}

#[test]
fn a_renumbered_episode_and_an_empty_data_file_are_named_as_such() {
    let dir = tempfile::tempdir().expect("tempdir");
    let root = fresh(dir.path(), "renumbered");
    rewrite_episodes(&root, "episode_index", |a| {
        let v: Vec<i64> = a
            .as_primitive::<arrow::datatypes::Int64Type>()
            .values()
            .iter()
            .map(|&e| if e == 1 { 7 } else { e })
            .collect();
        Arc::new(arrow::array::Int64Array::from(v))
    });
    let e = refusal(&root);
    assert!(
        e.contains("episode_index") && e.contains("numbered 0, 1, 2"),
        "{e}"
    );
    let root = fresh(dir.path(), "empty");
    let path = root.join("data/chunk-000/file-000.parquet");
    let b = tables::read(&path).expect("read");
    tables::write(&path, &b.slice(0, 0), &[]).expect("write");
    let e = refusal(&root);
    assert!(e.contains("data files hold 0 frames"), "{e}");
    edit_info(&root, |v| v["total_frames"] = 0.into());
    let e = refusal(&root);
    assert!(e.contains("holds no frames"), "{e}");
}
