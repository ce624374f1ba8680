//! Visitation heat maps as PNG: per panel, a 2-D histogram of points on shared metric
//! axes — e.g. the fingertip positions a policy visits under each intention (thesis Fig.
//! 6.4 right) — white where never visited to dark red at the panel's most visited bin, on
//! a square-root scale (so rarely visited bins still show), with marked points (targets)
//! as black crosses. It does not smooth the histogram.

use crate::ReproError;
use crate::plot::ensure_font;
use plotters::prelude::*;
use std::path::Path;

/// Histograms of points, one panel per group.
#[derive(Debug, Clone)]
pub struct VisitMaps {
    /// Caption over all panels.
    pub title: String,
    /// Axis names (x, y).
    pub axes: [String; 2],
    /// The area shown, `[[x0, x1], [y0, y1]]`; points outside are not counted.
    pub range: [[f64; 2]; 2],
    /// Bins per axis.
    pub bins: usize,
    /// (panel caption, points).
    pub panels: Vec<(String, Vec<[f64; 2]>)>,
    /// Points marked in every panel.
    pub marks: Vec<[f64; 2]>,
}

/// White (0) to dark red (1).
fn warm(v: f64) -> RGBColor {
    let t = v.clamp(0.0, 1.0);
    let lerp = |a: f64, b: f64| (a + (b - a) * t).round() as u8;
    RGBColor(lerp(255.0, 150.0), lerp(255.0, 0.0), lerp(255.0, 0.0))
}

impl VisitMaps {
    /// The counts of `points` per bin, row `r` being the r-th y bin from the bottom.
    pub fn histogram(&self, points: &[[f64; 2]]) -> Vec<Vec<f64>> {
        let mut h = vec![vec![0.0; self.bins]; self.bins];
        let [[x0, x1], [y0, y1]] = self.range;
        let bin = |v: f64, lo: f64, hi: f64| {
            let t = (v - lo) / (hi - lo);
            (0.0..1.0)
                .contains(&t)
                .then(|| ((t * self.bins as f64) as usize).min(self.bins - 1))
        };
        for p in points {
            if let (Some(c), Some(r)) = (bin(p[0], x0, x1), bin(p[1], y0, y1)) {
                h[r][c] += 1.0;
            }
        }
        h
    }

    /// Renders to a PNG, 420 × 400 pixels per panel, side by side.
    pub fn render(&self, path: &Path) -> Result<(), ReproError> {
        ensure_font()?;
        let pe = |e: &dyn std::fmt::Debug| ReproError::Plot(format!("{e:?}"));
        let [[x0, x1], [y0, y1]] = self.range;
        if self.panels.is_empty() || self.bins == 0 || x1 <= x0 || y1 <= y0 {
            return Err(ReproError::Plot(format!(
                "{}: no panels, no bins or an empty range",
                self.title
            )));
        }
        let n = self.panels.len() as u32;
        let root = BitMapBackend::new(path, (420 * n, 430)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| pe(&e))?;
        let root = root
            .titled(&self.title, ("sans-serif", 20))
            .map_err(|e| pe(&e))?;
        let (dx, dy) = ((x1 - x0) / self.bins as f64, (y1 - y0) / self.bins as f64);
        for (area, (caption, points)) in root
            .split_evenly((1, self.panels.len()))
            .iter()
            .zip(&self.panels)
        {
            let h = self.histogram(points);
            let top = h.iter().flatten().copied().fold(0.0, f64::max).max(1.0);
            let mut chart = ChartBuilder::on(area)
                .caption(caption, ("sans-serif", 15))
                .margin(10)
                .x_label_area_size(34)
                .y_label_area_size(48)
                .build_cartesian_2d(x0..x1, y0..y1)
                .map_err(|e| pe(&e))?;
            chart
                .configure_mesh()
                .disable_mesh()
                .x_desc(self.axes[0].as_str())
                .y_desc(self.axes[1].as_str())
                .label_style(("sans-serif", 12))
                .draw()
                .map_err(|e| pe(&e))?;
            chart
                .draw_series(h.iter().enumerate().flat_map(|(r, row)| {
                    row.iter().enumerate().map(move |(c, v)| {
                        let (x, y) = (x0 + c as f64 * dx, y0 + r as f64 * dy);
                        Rectangle::new([(x, y), (x + dx, y + dy)], warm((v / top).sqrt()).filled())
                    })
                }))
                .map_err(|e| pe(&e))?;
            chart
                .draw_series(
                    self.marks
                        .iter()
                        .map(|m| Cross::new((m[0], m[1]), 7, BLACK.stroke_width(2))),
                )
                .map_err(|e| pe(&e))?;
        }
        root.present().map_err(|e| pe(&e))?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn points_fall_in_their_bins_and_outside_points_are_dropped() {
        let maps = VisitMaps {
            title: "t".into(),
            axes: ["x".into(), "y".into()],
            range: [[0.0, 1.0], [-1.0, 1.0]],
            bins: 4,
            panels: vec![("a".into(), vec![[0.1, -0.9], [0.9, 0.9], [0.9, 0.8]])],
            marks: vec![[0.5, 0.0]],
        };
        let h = maps.histogram(&[[0.1, -0.9], [0.9, 0.9], [0.9, 0.8], [1.5, 0.0]]);
        assert_eq!(h[0][0], 1.0);
        assert_eq!(h[3][3], 2.0);
        assert_eq!(h.iter().flatten().sum::<f64>(), 3.0);
        let dir = tempfile::tempdir().expect("tempdir");
        let png = dir.path().join("v.png");
        maps.render(&png).expect("render");
        assert!(std::fs::metadata(&png).expect("png").len() > 1000);
    }
}
