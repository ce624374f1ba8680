//! Scatter plots of 2-D points in named groups (the TCN embedding projections of thesis
//! Figs. A.8 / A.9, coloured by view or by embodiment).

use crate::ReproError;
use crate::plot::{PALETTE, bounds, ensure_font};
use plotters::prelude::*;
use std::path::Path;

/// Points in groups, one colour each.
#[derive(Debug, Clone)]
pub struct Scatter {
    /// Caption.
    pub title: String,
    /// (legend name, points); a group named `targets` is drawn as large black dots.
    pub groups: Vec<(String, Vec<[f64; 2]>)>,
    /// Axis names (x, y).
    pub axes: [String; 2],
}

/// Colour of group `i` of `n`: the palette, or a hue ramp when there are more groups
/// than palette colours (so ordered groups, like intention values, stay apart).
fn colour(i: usize, n: usize) -> RGBColor {
    if n <= PALETTE.len() {
        return PALETTE[i];
    }
    let (r, g, b) = HSLColor(0.8 * i as f64 / (n - 1) as f64, 0.75, 0.45).rgb();
    RGBColor(r, g, b)
}

impl Scatter {
    /// Renders to a PNG of 700×600 pixels.
    pub fn render(&self, path: &Path) -> Result<(), ReproError> {
        ensure_font()?;
        let pe = |e: &dyn std::fmt::Debug| ReproError::Plot(format!("{e:?}"));
        let all: Vec<[f64; 2]> = self
            .groups
            .iter()
            .flat_map(|g| g.1.iter().copied())
            .collect();
        if all.is_empty() {
            return Err(ReproError::Plot(format!("{}: nothing to plot", self.title)));
        }
        let (x0, x1) = bounds(&all.iter().map(|p| p[0]).collect::<Vec<_>>(), false);
        let (y0, y1) = bounds(&all.iter().map(|p| p[1]).collect::<Vec<_>>(), false);
        let root = BitMapBackend::new(path, (700, 600)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| pe(&e))?;
        let mut chart = ChartBuilder::on(&root)
            .caption(&self.title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(50)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| pe(&e))?;
        chart
            .configure_mesh()
            .x_desc(self.axes[0].as_str())
            .y_desc(self.axes[1].as_str())
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(|e| pe(&e))?;
        let marked = |name: &str| name == "targets";
        let n = self.groups.iter().filter(|g| !marked(&g.0)).count();
        let mut i = 0;
        for (name, pts) in &self.groups {
            let (c, size) = if marked(name) {
                (BLACK, 5)
            } else {
                i += 1;
                (colour(i - 1, n), 2)
            };
            chart
                .draw_series(
                    pts.iter()
                        .map(|p| Circle::new((p[0], p[1]), size, c.mix(0.6).filled())),
                )
                .map_err(|e| pe(&e))?
                .label(name.as_str())
                .legend(move |(x, y)| Circle::new((x, y), 4, c.filled()));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .draw()
            .map_err(|e| pe(&e))?;
        root.present().map_err(|e| pe(&e))?;
        Ok(())
    }
}
