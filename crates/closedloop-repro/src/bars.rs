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
            .build_cartesian_2d((lo - pad)..(hi + pad), 0.0..n as f64)
            .map_err(pe)?;
        let labels = self.labels.clone();
        chart
            .configure_mesh()
            .disable_y_mesh()
            .x_desc(self.x_label.as_str())
            .y_labels(n)
            .y_label_formatter(&|y| {
                let i = n as f64 - y - 0.5;
                let k = i.round();
                if (i - k).abs() < 0.01 && k >= 0.0 && (k as usize) < n {
                    labels[k as usize].clone()
                } else {
                    String::new()
                }
            })
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(pe)?;
        let color = RGBColor(31, 119, 180);
        chart
            .draw_series((0..n).filter(|&i| self.values[i].is_finite()).map(|i| {
                let y = (n - 1 - i) as f64;
                Rectangle::new(
                    [(0.0, y + 0.15), (self.values[i], y + 0.85)],
                    color.filled(),
                )
            }))
            .map_err(pe)?;
        if let Some(r) = self.reference {
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![(r, 0.0), (r, n as f64)],
                    RGBColor(214, 39, 40).stroke_width(2),
                )))
                .map_err(pe)?;
        }
        root.present().map_err(pe)?;
        Ok(())
    }
}
