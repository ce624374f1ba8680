//! Whole-file parquet reads and atomic parquet writes (snappy, as pyarrow writes by default).

use crate::{DataError, atomic};
use arrow::array::RecordBatch;
use arrow::datatypes::Schema;
use parquet::arrow::ArrowWriter;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use parquet::basic::Compression;
use parquet::file::properties::WriterProperties;
use std::path::Path;
use std::sync::Arc;

/// Writes one record batch to `path` atomically, with key/value metadata in the schema.
pub fn write(
    path: &Path,
    batch: &RecordBatch,
    metadata: &[(&str, String)],
) -> Result<(), DataError> {
    let err = |e: parquet::errors::ParquetError| DataError::Parquet {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    let mut schema = Schema::clone(batch.schema().as_ref());
    for (k, v) in metadata {
        schema.metadata.insert((*k).to_string(), v.clone());
    }
    let batch = batch
        .clone()
        .with_schema(Arc::new(schema.clone()))
        .map_err(|e| DataError::Usage(e.to_string()))?;
    let props = WriterProperties::builder()
        .set_compression(Compression::SNAPPY)
        .build();
    let mut buf = Vec::new();
    let mut w = ArrowWriter::try_new(&mut buf, Arc::new(schema), Some(props)).map_err(err)?;
    w.write(&batch).map_err(err)?;
    w.close().map_err(err)?;
    atomic::write_file(path, &buf)
}

/// Reads a whole parquet file into one record batch.
pub fn read(path: &Path) -> Result<RecordBatch, DataError> {
    let file = std::fs::File::open(path).map_err(|e| match e.kind() {
        std::io::ErrorKind::NotFound => DataError::Missing {
            what: "parquet file",
            path: path.to_path_buf(),
        },
        _ => DataError::io(path, e),
    })?;
    let perr = |m: String| DataError::Parquet {
        path: path.to_path_buf(),
        message: m,
    };
    let builder =
        ParquetRecordBatchReaderBuilder::try_new(file).map_err(|e| perr(e.to_string()))?;
    let schema = builder.schema().clone();
    let reader = builder.build().map_err(|e| perr(e.to_string()))?;
    let batches = reader
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| perr(e.to_string()))?;
    arrow::compute::concat_batches(&schema, &batches).map_err(|e| perr(e.to_string()))
}
