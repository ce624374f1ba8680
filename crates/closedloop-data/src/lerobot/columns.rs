//! Conversion between dataset columns and arrow arrays, with LeRobot's arrow types:
//! shape `[1]` → scalar, `[n]` → `fixed_size_list<item>[n]` (plain and large lists are
//! accepted on read), image → `struct<bytes: binary, path: string>`.

use super::info::{Dtype, Feature};
use crate::DataError;
use arrow::array::{
    Array, ArrayRef, AsArray, BinaryArray, BooleanArray, FixedSizeListArray, Float32Array,
    Float64Array, Int64Array, StringArray, StructArray,
};
use arrow::datatypes::{DataType, Field, Float32Type, Float64Type, Int64Type};
use std::path::Path;
use std::sync::Arc;

/// The values of one feature over a run of frames.
#[derive(Debug, Clone, PartialEq)]
pub enum Column {
    /// Float features (float32 widened to f64), `width` values per frame, row-major.
    Float {
        /// Values per frame.
        width: usize,
        /// Frames × width values.
        values: Vec<f64>,
    },
    /// Integer features.
    Int {
        /// Values per frame.
        width: usize,
        /// Frames × width values.
        values: Vec<i64>,
    },
    /// Boolean features.
    Bool {
        /// Values per frame.
        width: usize,
        /// Frames × width values.
        values: Vec<bool>,
    },
    /// PNG bytes, one image per frame.
    Image(Vec<Vec<u8>>),
    /// Frames decoded from a video feature: RGB8, `height × width × 3` bytes each.
    Video {
        /// Frame height in pixels.
        height: usize,
        /// Frame width in pixels.
        width: usize,
        /// One frame per row.
        frames: Vec<Vec<u8>>,
    },
}

impl Column {
    /// Number of frames.
    pub fn len(&self) -> usize {
        match self {
            Column::Float { width, values } => values.len() / (*width).max(1),
            Column::Int { width, values } => values.len() / (*width).max(1),
            Column::Bool { width, values } => values.len() / (*width).max(1),
            Column::Image(v) => v.len(),
            Column::Video { frames, .. } => frames.len(),
        }
    }

    /// Whether there are no frames.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Row `i` of a float column.
    pub fn float_row(&self, i: usize) -> Option<&[f64]> {
        match self {
            Column::Float { width, values } => values.get(i * width..(i + 1) * width),
            _ => None,
        }
    }

    /// Whether the column holds camera frames (PNG images or decoded video).
    pub fn is_camera(&self) -> bool {
        matches!(self, Column::Image(_) | Column::Video { .. })
    }

    /// Frame `i` of a camera column as an RGB image (PNGs decoded, video frames copied).
    pub fn rgb_frame(&self, i: usize) -> Result<image::RgbImage, DataError> {
        match self {
            Column::Image(pngs) => {
                let png = pngs
                    .get(i)
                    .ok_or_else(|| DataError::Usage(format!("no frame {i}")))?;
                image::load_from_memory_with_format(png, image::ImageFormat::Png)
                    .map(|im| im.to_rgb8())
                    .map_err(|e| DataError::Image(format!("frame {i}: {e}")))
            }
            Column::Video {
                height,
                width,
                frames,
            } => {
                let f = frames
                    .get(i)
                    .ok_or_else(|| DataError::Usage(format!("no frame {i}")))?;
                image::RgbImage::from_raw(*width as u32, *height as u32, f.clone())
                    .ok_or_else(|| DataError::Image(format!("frame {i}: wrong size")))
            }
            _ => Err(DataError::Usage("not a camera column".into())),
        }
    }

    /// The integer values of a scalar int column.
    pub fn ints(&self) -> Option<&[i64]> {
        match self {
            Column::Int { values, .. } => Some(values),
            _ => None,
        }
    }

    /// Appends another run of frames of the same kind.
    pub fn extend(&mut self, other: Column) -> Result<(), DataError> {
        match (self, other) {
            (Column::Float { values, .. }, Column::Float { values: v, .. }) => values.extend(v),
            (Column::Int { values, .. }, Column::Int { values: v, .. }) => values.extend(v),
            (Column::Bool { values, .. }, Column::Bool { values: v, .. }) => values.extend(v),
            (Column::Image(a), Column::Image(b)) => a.extend(b),
            (Column::Video { frames, .. }, Column::Video { frames: f, .. }) => frames.extend(f),
            _ => return Err(DataError::Usage("column kinds differ".into())),
        }
        Ok(())
    }
}

fn item_type(dtype: Dtype) -> Option<DataType> {
    match dtype {
        Dtype::Float32 => Some(DataType::Float32),
        Dtype::Float64 => Some(DataType::Float64),
        Dtype::Int64 => Some(DataType::Int64),
        Dtype::Bool => Some(DataType::Boolean),
        _ => None,
    }
}

fn image_fields() -> Vec<Field> {
    vec![
        Field::new("bytes", DataType::Binary, true),
        Field::new("path", DataType::Utf8, true),
    ]
}

/// The arrow field a feature is written as.
pub fn arrow_field(name: &str, feature: &Feature) -> Result<Field, DataError> {
    let dt = match feature.dtype {
        Dtype::Image => DataType::Struct(image_fields().into()),
        d => {
            let item = item_type(d).ok_or_else(|| {
                DataError::Usage(format!("feature '{name}': dtype {d:?} cannot be written"))
            })?;
            if feature.shape == [1] {
                item
            } else {
                DataType::FixedSizeList(
                    Arc::new(Field::new("item", item, true)),
                    feature.width() as i32,
                )
            }
        }
    };
    Ok(Field::new(name, dt, false))
}

/// Builds the arrow array of a column for `feature`.
pub fn to_arrow(name: &str, feature: &Feature, column: &Column) -> Result<ArrayRef, DataError> {
    let scalar = feature.shape == [1];
    let values: ArrayRef = match (feature.dtype, column) {
        (Dtype::Float32, Column::Float { values, .. }) => Arc::new(Float32Array::from(
            values.iter().map(|v| *v as f32).collect::<Vec<_>>(),
        )),
        (Dtype::Float64, Column::Float { values, .. }) => {
            Arc::new(Float64Array::from(values.clone()))
        }
        (Dtype::Int64, Column::Int { values, .. }) => Arc::new(Int64Array::from(values.clone())),
        (Dtype::Bool, Column::Bool { values, .. }) => Arc::new(BooleanArray::from(values.clone())),
        (Dtype::Image, Column::Image(pngs)) => {
            let bytes = BinaryArray::from_iter_values(pngs.iter().map(Vec::as_slice));
            let paths = StringArray::from(vec![None::<&str>; pngs.len()]);
            let fields = image_fields();
            return Ok(Arc::new(StructArray::from(vec![
                (Arc::new(fields[0].clone()), Arc::new(bytes) as ArrayRef),
                (Arc::new(fields[1].clone()), Arc::new(paths) as ArrayRef),
            ])));
        }
        (d, _) => {
            return Err(DataError::Usage(format!(
                "feature '{name}': column does not hold {d:?} values"
            )));
        }
    };
    if scalar {
        return Ok(values);
    }
    let item = item_type(feature.dtype).unwrap_or(DataType::Float32);
    let list = FixedSizeListArray::try_new(
        Arc::new(Field::new("item", item, true)),
        feature.width() as i32,
        values,
        None,
    )
    .map_err(|e| DataError::Usage(format!("feature '{name}': {e}")))?;
    Ok(Arc::new(list))
}

fn schema_err(path: &Path, column: &str, message: String) -> DataError {
    DataError::Schema {
        path: path.to_path_buf(),
        column: column.to_string(),
        message,
    }
}

/// Reads an arrow array back into a column, checking it against `feature`.
pub fn from_arrow(
    path: &Path,
    name: &str,
    feature: &Feature,
    array: &dyn Array,
) -> Result<Column, DataError> {
    if array.null_count() > 0 {
        return Err(schema_err(
            path,
            name,
            format!("{} null values", array.null_count()),
        ));
    }
    if feature.dtype == Dtype::Image {
        let s = array.as_struct_opt().ok_or_else(|| {
            schema_err(
                path,
                name,
                format!(
                    "expected struct<bytes, path> for an image, found {}",
                    array.data_type()
                ),
            )
        })?;
        let bytes = s
            .column_by_name("bytes")
            .ok_or_else(|| schema_err(path, name, "image struct has no 'bytes' field".into()))?;
        let out: Vec<Vec<u8>> = match bytes.data_type() {
            DataType::Binary => bytes
                .as_binary::<i32>()
                .iter()
                .map(|b| b.unwrap_or_default().to_vec())
                .collect(),
            DataType::LargeBinary => bytes
                .as_binary::<i64>()
                .iter()
                .map(|b| b.unwrap_or_default().to_vec())
                .collect(),
            other => {
                return Err(schema_err(
                    path,
                    name,
                    format!("image bytes are {other}, expected binary"),
                ));
            }
        };
        return Ok(Column::Image(out));
    }
    let width = feature.width();
    let (values, row_len): (ArrayRef, Option<usize>) = match array.data_type() {
        DataType::FixedSizeList(_, n) => (
            array.as_fixed_size_list().values().clone(),
            Some(*n as usize),
        ),
        DataType::List(_) => (
            list_values(path, name, array.as_list::<i32>(), width)?,
            Some(width),
        ),
        DataType::LargeList(_) => (
            list_values(path, name, array.as_list::<i64>(), width)?,
            Some(width),
        ),
        _ => (arrow::array::make_array(array.to_data()), None),
    };
    match row_len {
        Some(n) if n != width => {
            return Err(schema_err(
                path,
                name,
                format!(
                    "rows have {n} values, info.json declares shape {:?}",
                    feature.shape
                ),
            ));
        }
        None if width != 1 => {
            return Err(schema_err(
                path,
                name,
                format!(
                    "scalar column, info.json declares shape {:?}",
                    feature.shape
                ),
            ));
        }
        _ => {}
    }
    let mismatch = |found: &DataType| {
        schema_err(
            path,
            name,
            format!("values are {found}, info.json declares {:?}", feature.dtype),
        )
    };
    Ok(match feature.dtype {
        Dtype::Float32 | Dtype::Float64 => Column::Float {
            width,
            // Exactly the declared width: a float64 column declared float32 would be read
            // by LeRobot (through Hugging Face `datasets`) as another type than it says.
            values: match (feature.dtype, values.data_type()) {
                (Dtype::Float32, DataType::Float32) => values
                    .as_primitive::<Float32Type>()
                    .values()
                    .iter()
                    .map(|v| *v as f64)
                    .collect(),
                (Dtype::Float64, DataType::Float64) => {
                    values.as_primitive::<Float64Type>().values().to_vec()
                }
                (_, other) => return Err(mismatch(other)),
            },
        },
        Dtype::Int64 => Column::Int {
            width,
            values: match values.data_type() {
                DataType::Int64 => values.as_primitive::<Int64Type>().values().to_vec(),
                other => return Err(mismatch(other)),
            },
        },
        Dtype::Bool => Column::Bool {
            width,
            values: match values.data_type() {
                DataType::Boolean => values
                    .as_boolean()
                    .iter()
                    .map(|b| b.unwrap_or(false))
                    .collect(),
                other => return Err(mismatch(other)),
            },
        },
        other => {
            return Err(schema_err(
                path,
                name,
                format!("dtype {other:?} is not supported"),
            ));
        }
    })
}

/// The flat values of a variable-length list column whose rows must all hold `width` values.
fn list_values<O: arrow::array::OffsetSizeTrait>(
    path: &Path,
    name: &str,
    l: &arrow::array::GenericListArray<O>,
    width: usize,
) -> Result<ArrayRef, DataError> {
    let off = l.offsets();
    check_row_lengths(
        path,
        name,
        off.windows(2).map(|w| (w[1] - w[0]).as_usize()),
        width,
    )?;
    let start = off[0].as_usize();
    Ok(l.values().slice(start, off[l.len()].as_usize() - start))
}

fn check_row_lengths(
    path: &Path,
    name: &str,
    lens: impl Iterator<Item = usize>,
    width: usize,
) -> Result<(), DataError> {
    for (i, n) in lens.enumerate() {
        if n != width {
            return Err(schema_err(
                path,
                name,
                format!("row {i} has {n} values, expected {width}"),
            ));
        }
    }
    Ok(())
}
