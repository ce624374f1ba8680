//! Matrix heat maps as PNG — one panel per matrix on a symmetric colour scale (blue
//! negative, white zero, red positive), shared by all panels or per panel, e.g. a parameter
//! distribution's covariance after each SimOpt update (thesis Fig. 7.7). Row/column i is
//! parameter i; the legend below the panels names them.

use crate::ReproError;
use crate::plot::ensure_font;
use plotters::prelude::*;
use std::path::Path;

/// Square matrices drawn side by side.
#[derive(Debug, Clone)]
pub struct HeatMaps {
    /// Caption over all panels.
    pub title: String,
    /// Panel captions and row-major n×n matrices (all of one n).
    pub panels: Vec<(String, Vec<Vec<f64>>)>,
    /// Names of the n rows/columns.
    pub labels: Vec<String>,
    /// Panels per row of the figure.
    pub columns: usize,
    /// One colour scale for all panels (else each panel's own, written in its caption).
    pub shared_scale: bool,
}

fn pe<E: std::fmt::Debug>(e: E) -> ReproError {
    ReproError::Plot(format!("{e:?}"))
}

/// Blue (−1) · white (0) · red (+1), clamped.
fn diverging(v: f64) -> RGBColor {
    let t = v.clamp(-1.0, 1.0);
    let mix = |a: f64| (255.0 * (1.0 - a)).round() as u8;
    if t >= 0.0 {
        RGBColor(255, mix(t * 0.85), mix(t * 0.85))
    } else {
        RGBColor(mix(-t * 0.85), mix(-t * 0.85), 255)
    }
}

fn max_abs(m: &[Vec<f64>]) -> f64 {
    m.iter()
        .flatten()
        .filter(|v| v.is_finite())
        .fold(0.0_f64, |a, v| a.max(v.abs()))
        .max(1e-300)
}

/// Integer tick labels only (the cells are centred on the integers).
fn tick(v: &f64) -> String {
    if (v - v.round()).abs() < 1e-6 {
        format!("{}", v.round() as i64)
    } else {
        String::new()
    }
}

impl HeatMaps {
    /// The colour scale's half-width: the largest |entry| over all panels.
    pub fn scale(&self) -> f64 {
        self.panels
            .iter()
            .map(|(_, m)| max_abs(m))
            .fold(1e-300, f64::max)
    }

    /// Renders to a PNG, 300 px per panel plus the legend.
    pub fn render(&self, path: &Path) -> Result<(), ReproError> {
        ensure_font()?;
        let n = self.labels.len();
        if self.panels.is_empty() || n == 0 {
            return Err(ReproError::Plot(format!("{}: nothing to plot", self.title)));
        }
        if let Some((name, _)) = self
            .panels
            .iter()
            .find(|(_, m)| m.len() != n || m.iter().any(|r| r.len() != n))
        {
            return Err(ReproError::Plot(format!(
                "{}: panel '{name}' is not {n}×{n}",
                self.title
            )));
        }
        let cols = self.columns.clamp(1, self.panels.len());
        let rows = self.panels.len().div_ceil(cols);
        let legend_rows = n.div_ceil(3);
        let (w, h) = (
            300 * cols as u32,
            300 * rows as u32 + 70 + 20 * legend_rows as u32,
        );
        let root = BitMapBackend::new(path, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(pe)?;
        let root = root.titled(&self.title, ("sans-serif", 22)).map_err(pe)?;
        let (grid, legend) = root.split_vertically(300 * rows as u32);
        let shared = self.scale();
        let hi = n as f64 - 0.5;
        for (area, (caption, m)) in grid.split_evenly((rows, cols)).iter().zip(&self.panels) {
            let scale = if self.shared_scale {
                shared
            } else {
                max_abs(m)
            };
            let caption = if self.shared_scale {
                caption.clone()
            } else {
                format!("{caption} (±{scale:.2})")
            };
            let mut chart = ChartBuilder::on(area)
                .caption(caption, ("sans-serif", 16))
                .margin(8)
                .x_label_area_size(20)
                .y_label_area_size(24)
                .build_cartesian_2d(-0.5..hi, hi..-0.5)
                .map_err(pe)?;
            chart
                .configure_mesh()
                .disable_mesh()
                .x_labels(n + 1)
                .y_labels(n + 1)
                .x_label_formatter(&tick)
                .y_label_formatter(&tick)
                .label_style(("sans-serif", 11))
                .draw()
                .map_err(pe)?;
            chart
                .draw_series(m.iter().enumerate().flat_map(|(i, row)| {
                    row.iter().enumerate().map(move |(j, v)| {
                        let c = if v.is_finite() {
                            diverging(v / scale)
                        } else {
                            RGBColor(0, 0, 0)
                        };
                        let (x, y) = (j as f64, i as f64);
                        Rectangle::new([(x - 0.5, y - 0.5), (x + 0.5, y + 0.5)], c.filled())
                    })
                }))
                .map_err(pe)?;
        }
        let style = ("sans-serif", 14).into_font();
        let key = if self.shared_scale {
            format!("colour: −{shared:.3e} (blue) · 0 (white) · +{shared:.3e} (red)")
        } else {
            "colour: −max (blue) · 0 (white) · +max (red), max |entry| per panel in its caption"
                .to_string()
        };
        legend
            .draw(&Text::new(key, (10, 6), style.clone()))
            .map_err(pe)?;
        for (i, l) in self.labels.iter().enumerate() {
            let (r, c) = (i / 3, i % 3);
            legend
                .draw(&Text::new(
                    format!("{i}: {l}"),
                    (10 + c as i32 * (w as i32 / 3), 30 + 20 * r as i32),
                    style.clone(),
                ))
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
    fn renders_panels_and_rejects_ragged_matrices() {
        let dir = tempfile::tempdir().expect("tmp");
        let eye = vec![vec![1.0, -0.5], vec![-0.5, 0.25]];
        let mut h = HeatMaps {
            title: "cov".into(),
            panels: vec![("p0".into(), eye.clone()), ("p1".into(), eye)],
            labels: vec!["a".into(), "b".into()],
            columns: 2,
            shared_scale: true,
        };
        assert_eq!(h.scale(), 1.0);
        let p = dir.path().join("h.png");
        h.render(&p).expect("render");
        assert_eq!(&std::fs::read(&p).expect("png")[..4], b"\x89PNG");
        h.shared_scale = false;
        h.render(&p).expect("render per-panel scales");
        h.panels[1].1.pop();
        let err = h.render(&dir.path().join("bad.png")).expect_err("ragged");
        assert!(err.to_string().contains("not 2×2"), "{err}");
        assert_eq!(diverging(0.0), RGBColor(255, 255, 255));
        assert_eq!(diverging(-5.0).2, 255);
    }
}
