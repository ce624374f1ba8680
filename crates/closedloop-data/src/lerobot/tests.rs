//! Round trip and corruption tests of the LeRobot reader/writer.

use super::*;
use crate::DataError;
use std::collections::BTreeMap;
use std::path::Path;

pub(super) fn write_small(root: &Path) {
    let mut feats = BTreeMap::new();
    feats.insert(
        "observation.state".to_string(),
        Feature::vector(vec!["qpos:a".into(), "qvel:a".into()]),
    );
    feats.insert("action".to_string(), Feature::vector(vec!["ctrl:a".into()]));
    feats.insert("observation.images.top".to_string(), Feature::image(4, 6));
    let mut w = DatasetWriter::create(root, 20, Some("test".into()), feats, false).expect("create");
    let img = vec![200u8; 4 * 6 * 3];
    for ep in 0..3 {
        for t in 0..(4 + ep) {
            let s = [t as f64, ep as f64];
            w.add_frame(
                &[
                    ("observation.state", FeatureValue::Floats(&s)),
                    ("action", FeatureValue::Floats(&[0.5])),
                    (
                        "observation.images.top",
                        FeatureValue::Rgb {
                            width: 6,
                            height: 4,
                            data: &img,
                        },
                    ),
                ],
                if ep == 2 { "other" } else { "reach" },
            )
            .expect("frame");
        }
        w.end_episode().expect("end");
    }
    w.finish().expect("finish");
}

#[test]
fn round_trip() {
    let dir = tempfile::tempdir().expect("tempdir");
    let root = dir.path().join("ds");
    write_small(&root);
    let ds = Dataset::open(&root).expect("open");
    assert_eq!(ds.episodes.len(), 3);
    assert_eq!(ds.num_frames(), 4 + 5 + 6);
    assert_eq!(ds.tasks, vec!["reach", "other"]);
    assert_eq!(ds.episodes[1].from..ds.episodes[1].to, 4..9);
    let s = ds.column("observation.state").expect("state");
    assert_eq!(s.float_row(5), Some(&[1.0, 1.0][..]));
    assert_eq!(
        ds.column("action").expect("action").len(),
        15,
        "shape-[1] action round-trips"
    );
    let Column::Image(imgs) = ds.column("observation.images.top").expect("img") else {
        panic!("not image")
    };
    let decoded = image::load_from_memory(&imgs[0]).expect("png").to_rgb8();
    assert_eq!(decoded.get_pixel(0, 0).0, [200, 200, 200]);
    assert_eq!(
        ds.info.features["observation.state"]
            .names
            .as_ref()
            .expect("names")[1],
        "qvel:a"
    );
}

#[test]
fn extra_float_list_columns_of_the_episode_table_are_read() {
    use arrow::array::{ArrayRef, ListArray, RecordBatch};
    use arrow::datatypes::{Field, Float64Type, Schema};
    use std::sync::Arc;
    let dir = tempfile::tempdir().expect("tempdir");
    let root = dir.path().join("ds");
    write_small(&root);
    assert!(
        Dataset::open(&root).expect("open").episodes[0]
            .float_lists
            .is_empty(),
        "LeRobot's own stats/... columns are not extras"
    );
    // Add an `initial_qpos` column, as a dataset made elsewhere may carry.
    let path = root.join("meta/episodes/chunk-000/file-000.parquet");
    let b = tables::read(&path).expect("read");
    let rows = (0..b.num_rows()).map(|i| Some(vec![Some(i as f64), Some(-1.0)]));
    let col: ArrayRef = Arc::new(ListArray::from_iter_primitive::<Float64Type, _, _>(rows));
    let mut fields: Vec<Field> = b
        .schema()
        .fields()
        .iter()
        .map(|f| f.as_ref().clone())
        .collect();
    fields.push(Field::new("initial_qpos", col.data_type().clone(), true));
    let mut cols = b.columns().to_vec();
    cols.push(col);
    let b = RecordBatch::try_new(Arc::new(Schema::new(fields)), cols).expect("batch");
    tables::write(&path, &b, &[]).expect("write");
    let ds = Dataset::open(&root).expect("open");
    assert_eq!(ds.episodes[2].float_lists["initial_qpos"], vec![2.0, -1.0]);
    assert_eq!(ds.episodes[0].float_lists.len(), 1);
}

#[test]
fn writer_rejects_nan_and_leaves_nothing() {
    let dir = tempfile::tempdir().expect("tempdir");
    let root = dir.path().join("ds");
    let feats = BTreeMap::from([("action".to_string(), Feature::vector(vec!["ctrl:a".into()]))]);
    let mut w = DatasetWriter::create(&root, 10, None, feats, false).expect("create");
    let e = w
        .add_frame(&[("action", FeatureValue::Floats(&[f64::NAN]))], "t")
        .expect_err("must be rejected");
    assert!(e.to_string().contains("NaN"), "{e}");
    drop(w);
    assert!(!root.exists());
    assert_eq!(std::fs::read_dir(dir.path()).expect("ls").count(), 0);
}

#[test]
fn corruptions_are_reported() {
    let dir = tempfile::tempdir().expect("tempdir");
    let fresh = |name: &str| {
        let root = dir.path().join(name);
        write_small(&root);
        root
    };
    // truncated data file
    let root = fresh("truncated");
    let data = root.join("data/chunk-000/file-000.parquet");
    let bytes = std::fs::read(&data).expect("read");
    std::fs::write(&data, &bytes[..bytes.len() / 2]).expect("truncate");
    let e = Dataset::open(&root).expect_err("must be rejected");
    assert!(
        matches!(e, DataError::Parquet { .. }) && e.to_string().contains("truncated"),
        "{e}"
    );
    // missing info.json
    let root = fresh("noinfo");
    std::fs::remove_file(root.join("meta/info.json")).expect("rm");
    assert!(matches!(
        Dataset::open(&root).expect_err("must be rejected"),
        DataError::Missing { .. }
    ));
    // wrong declared shape
    let root = fresh("shape");
    let p = root.join("meta/info.json");
    let text = std::fs::read_to_string(&p).expect("read").replacen(
        "\"shape\": [\n        2\n      ]",
        "\"shape\": [\n        3\n      ]",
        1,
    );
    std::fs::write(&p, text).expect("write");
    let e = Dataset::open(&root)
        .expect_err("must be rejected")
        .to_string();
    assert!(
        e.contains("observation.state") && e.contains("shape"),
        "{e}"
    );
    // missing episodes metadata
    let root = fresh("noep");
    std::fs::remove_dir_all(root.join("meta/episodes")).expect("rm");
    assert!(
        Dataset::open(&root)
            .expect_err("must be rejected")
            .to_string()
            .contains("meta/episodes")
    );
    // wrong total_frames
    let root = fresh("count");
    let p = root.join("meta/info.json");
    let text = std::fs::read_to_string(&p)
        .expect("read")
        .replace("\"total_frames\": 15", "\"total_frames\": 16");
    std::fs::write(&p, text).expect("write");
    assert!(
        Dataset::open(&root)
            .expect_err("must be rejected")
            .to_string()
            .contains("total_frames")
    );
}
