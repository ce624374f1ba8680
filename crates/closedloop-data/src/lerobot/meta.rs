//! The metadata tables of a dataset being written: `meta/episodes/...parquet` (with
//! per-episode stats columns), `meta/tasks.parquet` (with pandas index metadata), and the
//! Hugging Face `datasets` feature metadata embedded in the data file's schema.

use super::info::{DatasetInfo, Dtype};
use super::stats::QUANTILES;
use super::tables;
use super::writer::EpisodeRecord;
use crate::DataError;
use arrow::array::builder::{Float64Builder, ListBuilder};
use arrow::array::{ArrayRef, Int64Array, ListArray, RecordBatch, StringArray};
use arrow::datatypes::{DataType, Field, Float64Type, Int64Type, Schema};
use std::path::Path;
use std::sync::Arc;

pub(super) fn write_episodes<'a>(
    root: &Path,
    info: &DatasetInfo,
    episodes: &[EpisodeRecord],
    tasks: &[String],
    stat_keys: impl Iterator<Item = &'a String>,
) -> Result<(), DataError> {
    let n = episodes.len();
    let int = |f: &dyn Fn(usize, &EpisodeRecord) -> i64| -> ArrayRef {
        Arc::new(Int64Array::from(
            episodes
                .iter()
                .enumerate()
                .map(|(i, e)| f(i, e))
                .collect::<Vec<_>>(),
        ))
    };
    let task_lists: ArrayRef = {
        let values = StringArray::from(
            episodes
                .iter()
                .map(|e| tasks[e.task].as_str())
                .collect::<Vec<_>>(),
        );
        let offsets = arrow::buffer::OffsetBuffer::from_lengths(std::iter::repeat_n(1, n));
        Arc::new(ListArray::new(
            Arc::new(Field::new("item", DataType::Utf8, true)),
            offsets,
            Arc::new(values),
            None,
        ))
    };
    let mut cols: Vec<(String, ArrayRef)> = vec![
        ("episode_index".into(), int(&|i, _| i as i64)),
        ("tasks".into(), task_lists),
        ("length".into(), int(&|_, e| e.length as i64)),
        ("data/chunk_index".into(), int(&|_, _| 0)),
        ("data/file_index".into(), int(&|_, _| 0)),
        ("dataset_from_index".into(), int(&|_, e| e.from as i64)),
        (
            "dataset_to_index".into(),
            int(&|_, e| (e.from + e.length) as i64),
        ),
        ("meta/episodes/chunk_index".into(), int(&|_, _| 0)),
        ("meta/episodes/file_index".into(), int(&|_, _| 0)),
    ];
    for name in stat_keys {
        let image = info.features[name].dtype == Dtype::Image;
        let all: Vec<_> = episodes.iter().map(|e| e.stats[name].finish()).collect();
        let mut named: Vec<(&str, Vec<&Vec<f64>>)> = vec![
            ("min", all.iter().map(|s| &s.min).collect()),
            ("max", all.iter().map(|s| &s.max).collect()),
            ("mean", all.iter().map(|s| &s.mean).collect()),
            ("std", all.iter().map(|s| &s.std).collect()),
        ];
        for (k, (key, _)) in QUANTILES.iter().enumerate() {
            named.push((key, all.iter().map(|s| &s.quantiles[k]).collect()));
        }
        for (stat, rows) in named {
            cols.push((format!("stats/{name}/{stat}"), stat_column(&rows, image)));
        }
        // LeRobot's per-episode count: list<int64> of one value, frames for images too.
        let counts = all.iter().map(|s| Some(vec![Some(s.count as i64)]));
        cols.push((
            format!("stats/{name}/count"),
            Arc::new(ListArray::from_iter_primitive::<Int64Type, _, _>(counts)),
        ));
    }
    let schema = Schema::new(
        cols.iter()
            .map(|(k, a)| Field::new(k, a.data_type().clone(), true))
            .collect::<Vec<_>>(),
    );
    let batch = RecordBatch::try_new(Arc::new(schema), cols.into_iter().map(|(_, a)| a).collect())
        .map_err(|e| DataError::Usage(e.to_string()))?;
    tables::write(
        &root.join("meta/episodes/chunk-000/file-000.parquet"),
        &batch,
        &[],
    )
}

pub(super) fn write_tasks(root: &Path, tasks: &[String]) -> Result<(), DataError> {
    let schema = Schema::new(vec![
        Field::new("task_index", DataType::Int64, false),
        Field::new("task", DataType::Utf8, false),
    ]);
    let batch = RecordBatch::try_new(
        Arc::new(schema),
        vec![
            Arc::new(Int64Array::from(
                (0..tasks.len() as i64).collect::<Vec<_>>(),
            )),
            Arc::new(StringArray::from(tasks.to_vec())),
        ],
    )
    .map_err(|e| DataError::Usage(e.to_string()))?;
    // pandas metadata makes `pd.read_parquet` restore `task` as the index, as LeRobot expects.
    let pandas = serde_json::json!({
        "index_columns": ["task"], "column_indexes": [],
        "columns": [
            {"name": "task_index", "field_name": "task_index", "pandas_type": "int64", "numpy_type": "int64", "metadata": null},
            {"name": "task", "field_name": "task", "pandas_type": "unicode", "numpy_type": "object", "metadata": null}
        ],
        "creator": {"library": "closedloop", "version": env!("CARGO_PKG_VERSION")}, "pandas_version": "2.2.0"
    });
    tables::write(
        &root.join("meta/tasks.parquet"),
        &batch,
        &[("pandas", pandas.to_string())],
    )
}

/// Hugging Face `datasets` feature metadata, so `datasets` decodes images as `Image`.
pub(super) fn hf_metadata(info: &DatasetInfo) -> String {
    let feats: serde_json::Map<String, serde_json::Value> = info
        .features
        .iter()
        .map(|(k, f)| {
            let dtype = match f.dtype {
                Dtype::Float32 => "float32",
                Dtype::Float64 => "float64",
                Dtype::Int64 => "int64",
                Dtype::Bool => "bool",
                _ => "string",
            };
            let v = if f.dtype == Dtype::Image {
                serde_json::json!({"_type": "Image"})
            } else if f.shape == [1] {
                serde_json::json!({"dtype": dtype, "_type": "Value"})
            } else {
                serde_json::json!({"feature": {"dtype": dtype, "_type": "Value"}, "length": f.width(), "_type": "List"})
            };
            (k.clone(), v)
        })
        .collect();
    serde_json::json!({"info": {"features": feats}}).to_string()
}

/// One statistic over episodes: `list<double>` per episode, or for images LeRobot's
/// `[3, 1, 1]` nest, `list<list<list<double>>>`.
fn stat_column(rows: &[&Vec<f64>], image: bool) -> ArrayRef {
    if !image {
        let it = rows
            .iter()
            .map(|r| Some(r.iter().map(|v| Some(*v)).collect::<Vec<_>>()));
        return Arc::new(ListArray::from_iter_primitive::<Float64Type, _, _>(it));
    }
    let mut b = ListBuilder::new(ListBuilder::new(ListBuilder::new(Float64Builder::new())));
    for r in rows {
        for v in r.iter() {
            let channel = b.values();
            channel.values().values().append_value(*v);
            channel.values().append(true);
            channel.append(true);
        }
        b.append(true);
    }
    Arc::new(b.finish())
}
