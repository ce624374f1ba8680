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
    /// (legend name, points).
    pub groups: Vec<(String, Vec<[f64; 2]>)>,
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
            .x_desc("PC 1")
            .y_desc("PC 2")
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(|e| pe(&e))?;
        let colors = PALETTE;
        for (i, (name, pts)) in self.groups.iter().enumerate() {
            let c = colors[i % colors.len()];
            chart
                .draw_series(
                    pts.iter()
                        .map(|p| Circle::new((p[0], p[1]), 2, c.mix(0.6).filled())),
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
