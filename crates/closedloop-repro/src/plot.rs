//! Learning-curve plots as PNG: one line per method with a ±1 std band, optional log-x
//! (Fig. 3.3 right uses one). Text is drawn with DejaVu Sans from the system fonts
//! (Debian `fonts-dejavu-core`, installed by scripts/setup.sh).

use crate::ReproError;
use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};
use serde::Serialize;
use std::path::Path;
use std::sync::OnceLock;

const FONT_PATHS: &[&str] = &[
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
];

/// The series colours of every report figure, in order (cycled).
pub(crate) const PALETTE: [RGBColor; 5] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
];

pub(crate) fn ensure_font() -> Result<(), ReproError> {
    static DONE: OnceLock<Result<(), String>> = OnceLock::new();
    DONE.get_or_init(|| {
        let path = FONT_PATHS
            .iter()
            .find(|p| Path::new(p).exists())
            .ok_or_else(|| "DejaVuSans.ttf not found (run scripts/setup.sh)".to_string())?;
        let bytes = std::fs::read(path).map_err(|e| format!("{path}: {e}"))?;
        register_font(
            "sans-serif",
            FontStyle::Normal,
            Box::leak(bytes.into_boxed_slice()),
        )
        .map_err(|_| format!("{path}: not a usable font"))
    })
    .clone()
    .map_err(ReproError::Plot)
}

/// One curve: mean and (optionally) standard deviation at each x.
#[derive(Debug, Clone, Serialize)]
pub struct Series {
    /// Legend name.
    pub name: String,
    /// x values.
    pub x: Vec<f64>,
    /// Mean y.
    pub mean: Vec<f64>,
    /// Standard deviation of y (band), if any.
    pub std: Option<Vec<f64>>,
}

/// A line plot.
#[derive(Debug, Clone)]
pub struct LinePlot {
    /// Caption.
    pub title: String,
    /// x-axis label.
    pub x_label: String,
    /// y-axis label.
    pub y_label: String,
    /// Curves.
    pub series: Vec<Series>,
    /// Logarithmic x axis.
    pub log_x: bool,
}

fn pe<E: std::fmt::Debug>(e: E) -> ReproError {
    ReproError::Plot(format!("{e:?}"))
}

impl LinePlot {
    /// Renders to a PNG of 900×560 pixels.
    pub fn render(&self, path: &Path) -> Result<(), ReproError> {
        ensure_font()?;
        let finite = |v: &f64| v.is_finite();
        let xs: Vec<f64> = self
            .series
            .iter()
            .flat_map(|s| s.x.iter().copied())
            .filter(finite)
            .collect();
        let ys: Vec<f64> = self
            .series
            .iter()
            .flat_map(|s| {
                let sd = s.std.clone().unwrap_or_else(|| vec![0.0; s.mean.len()]);
                s.mean
                    .iter()
                    .zip(sd)
                    .flat_map(|(m, d)| [m - d, m + d])
                    .collect::<Vec<_>>()
            })
            .filter(finite)
            .collect();
        if xs.is_empty() || ys.is_empty() {
            return Err(ReproError::Plot(format!("{}: nothing to plot", self.title)));
        }
        let (x0, x1) = bounds(&xs, self.log_x);
        let (y0, y1) = bounds(&ys, false);
        let root = BitMapBackend::new(path, (900, 560)).into_drawing_area();
        root.fill(&WHITE).map_err(pe)?;
        let mut b = ChartBuilder::on(&root);
        b.caption(&self.title, ("sans-serif", 22))
            .margin(14)
            .x_label_area_size(44)
            .y_label_area_size(70);
        let colors = PALETTE;
        macro_rules! draw {
            ($chart:expr) => {{
                let mut chart = $chart;
                chart
                    .configure_mesh()
                    .x_desc(self.x_label.as_str())
                    .y_desc(self.y_label.as_str())
                    .label_style(("sans-serif", 15))
                    .draw()
                    .map_err(pe)?;
                for (i, s) in self.series.iter().enumerate() {
                    let c = colors[i % colors.len()];
                    if let Some(sd) = &s.std {
                        let mut band: Vec<(f64, f64)> =
                            s.x.iter()
                                .zip(&s.mean)
                                .zip(sd)
                                .map(|((x, m), d)| (*x, m + d))
                                .collect();
                        band.extend(
                            s.x.iter()
                                .zip(&s.mean)
                                .zip(sd)
                                .rev()
                                .map(|((x, m), d)| (*x, m - d)),
                        );
                        chart
                            .draw_series(std::iter::once(Polygon::new(band, c.mix(0.18))))
                            .map_err(pe)?;
                    }
                    chart
                        .draw_series(LineSeries::new(
                            s.x.iter().copied().zip(s.mean.iter().copied()),
                            c.stroke_width(2),
                        ))
                        .map_err(pe)?
                        .label(s.name.as_str())
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 22, y)], c.stroke_width(2))
                        });
                }
                chart
                    .configure_series_labels()
                    .label_font(("sans-serif", 15))
                    .background_style(WHITE.mix(0.85))
                    .border_style(BLACK)
                    .draw()
                    .map_err(pe)?;
            }};
        }
        if self.log_x {
            draw!(
                b.build_cartesian_2d((x0..x1).log_scale(), y0..y1)
                    .map_err(pe)?
            );
        } else {
            draw!(b.build_cartesian_2d(x0..x1, y0..y1).map_err(pe)?);
        }
        root.present().map_err(pe)?;
        Ok(())
    }
}

pub(crate) fn bounds(v: &[f64], log: bool) -> (f64, f64) {
    let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if log {
        let lo = lo.max(1e-9);
        return (lo * 0.9, hi.max(lo * 1.01) * 1.1);
    }
    let pad = ((hi - lo) * 0.05).max(1e-9);
    (lo - pad, hi + pad)
}

/// Mean and standard deviation over runs, per index (runs of equal length).
pub fn mean_std(runs: &[Vec<f64>]) -> (Vec<f64>, Vec<f64>) {
    let n = runs.iter().map(Vec::len).min().unwrap_or(0);
    let k = runs.len().max(1) as f64;
    (0..n)
        .map(|i| {
            let m = runs.iter().map(|r| r[i]).sum::<f64>() / k;
            let v = runs.iter().map(|r| (r[i] - m).powi(2)).sum::<f64>() / k;
            (m, v.sqrt())
        })
        .unzip()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn renders_a_png_with_bands() {
        let dir = tempfile::tempdir().expect("tmp");
        let p = dir.path().join("c.png");
        let (m, s) = mean_std(&[vec![3.0, 2.0, 1.0], vec![5.0, 2.0, 1.5]]);
        assert_eq!(m, vec![4.0, 2.0, 1.25]);
        assert!((s[0] - 1.0).abs() < 1e-12);
        let plot = LinePlot {
            title: "test".into(),
            x_label: "# samples".into(),
            y_label: "cost".into(),
            series: vec![Series {
                name: "a".into(),
                x: vec![10.0, 20.0, 30.0],
                mean: m,
                std: Some(s),
            }],
            log_x: true,
        };
        plot.render(&p).expect("render");
        let img = image_header(&p);
        assert_eq!(&img, b"\x89PNG");
    }

    fn image_header(p: &Path) -> [u8; 4] {
        let b = std::fs::read(p).expect("png");
        [b[0], b[1], b[2], b[3]]
    }
}
