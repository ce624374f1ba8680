//! Horizontal bar charts as PNG (e.g. the gap diagnosis' candidate ranking): one labelled
//! bar per item, top to bottom in the given order, with an optional vertical reference line.

use crate::ReproError;
use crate::plot::ensure_font;
use plotters::prelude::*;
use std::path::Path;

/// A horizontal bar chart.
#[derive(Debug, Clone)]
pub struct BarChart {
    /// Caption.
    pub title: String,
    /// Value-axis label.
    pub x_label: String,
    /// Bar labels, top first.
    pub labels: Vec<String>,
    /// Bar lengths (non-finite bars are drawn empty).
    pub values: Vec<f64>,
    /// A vertical reference line (e.g. a target), if any.
    pub reference: Option<f64>,
}

fn pe<E: std::fmt::Debug>(e: E) -> ReproError {
    ReproError::Plot(format!("{e:?}"))
}

impl BarChart {
    /// Renders to a PNG 900 pixels wide, 28 pixels per bar.
    pub fn render(&self, path: &Path) -> Result<(), ReproError> {
        ensure_font()?;
        let n = self.labels.len().min(self.values.len());
        if n == 0 {
            return Err(ReproError::Plot(format!("{}: nothing to plot", self.title)));
        }
        let finite: Vec<f64> = self
            .values
            .iter()
            .copied()
            .filter(|v| v.is_finite())
            .collect();
        let lo = finite.iter().copied().fold(0.0f64, f64::min);
        let hi = finite
            .iter()
            .copied()
            .chain(self.reference)
            .fold(0.0f64, f64::max);
        let pad = ((hi - lo) * 0.05).max(1e-9);
        let height = (120 + 28 * n) as u32;
        let root = BitMapBackend::new(path, (900, height)).into_drawing_area();
        root.fill(&WHITE).map_err(pe)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(&self.title, ("sans-serif", 22))
            .margin(14)
            .x_label_area_size(44)
            .y_label_area_size(280)
            .build_cartesian_2d((lo - pad)..(hi + pad), (0..n).into_segmented())
            .map_err(pe)?;
        let labels = self.labels.clone();
        chart
            .configure_mesh()
            .disable_y_mesh()
            .x_desc(self.x_label.as_str())
            .y_labels(n)
            .y_label_formatter(&|y| match y {
                // Bar i (top first) sits in segment n − 1 − i.
                SegmentValue::CenterOf(k) if *k < n => labels[n - 1 - *k].clone(),
                _ => String::new(),
            })
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(pe)?;
        let color = RGBColor(31, 119, 180);
        chart
            .draw_series((0..n).filter(|&i| self.values[i].is_finite()).map(|i| {
                let k = n - 1 - i;
                let mut bar = Rectangle::new(
                    [
                        (0.0, SegmentValue::Exact(k)),
                        (self.values[i], SegmentValue::Exact(k + 1)),
                    ],
                    color.filled(),
                );
                bar.set_margin(3, 3, 0, 0);
                bar
            }))
            .map_err(pe)?;
        if let Some(r) = self.reference {
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![(r, SegmentValue::Exact(0)), (r, SegmentValue::Exact(n))],
                    RGBColor(214, 39, 40).stroke_width(2),
                )))
                .map_err(pe)?;
        }
        root.present().map_err(pe)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bars_render_to_png_and_empty_charts_are_errors() {
        let dir = tempfile::tempdir().expect("tmp");
        let chart = BarChart {
            title: "t".into(),
            x_label: "x".into(),
            labels: vec!["a".into(), "b".into(), "c".into()],
            values: vec![0.9, f64::NAN, -0.2],
            reference: Some(1.0),
        };
        let path = dir.path().join("bars.png");
        chart.render(&path).expect("render");
        // PNG: the IHDR chunk holds width and height as big-endian u32 at bytes 16..24.
        let png = std::fs::read(&path).expect("read");
        assert_eq!(&png[1..4], b"PNG");
        let be = |i: usize| u32::from_be_bytes([png[i], png[i + 1], png[i + 2], png[i + 3]]);
        assert_eq!((be(16), be(20)), (900, 120 + 28 * 3));
        let empty = BarChart {
            labels: vec![],
            values: vec![],
            ..chart
        };
        assert!(empty.render(&dir.path().join("e.png")).is_err());
    }
}
