//! Quantised readings: an encoder reports positions on a grid (`offset + n·step`), and
//! its error is then not white — while a joint moves slowly its reading stays put for
//! several frames and steps at once, which a velocity estimated from past positions
//! reads as a burst. Where a dimension's readings sit on such a grid, the verdict's
//! bootstrap ([`super::bootstrap`]) quantises its synthetic readings the same way (white
//! noise first, then the grid), so that its null distribution carries that error's
//! structure too. It does not dequantise the data.

use crate::recorded::RealData;
use serde::Serialize;

/// One dimension's reading grid.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Grid {
    /// Spacing (the dimension's unit).
    pub step: f64,
    /// Where the grid sits: readings are `offset + n·step`.
    pub offset: f64,
}

impl Grid {
    /// `x` on the grid.
    pub fn snap(&self, x: f64) -> f64 {
        self.offset + ((x - self.offset) / self.step).round() * self.step
    }

    /// Variance of the rounding error of a signal that moves over many steps, step²/12.
    pub fn variance(&self) -> f64 {
        self.step * self.step / 12.0
    }
}

/// Share of frame-to-frame changes that must be whole multiples of the step.
const ON_GRID: f64 = 0.99;
/// Tolerance of "whole multiple", as a share of the step (storage rounds to float32).
const TOLERANCE: f64 = 0.01;
/// Fewest nonzero changes from which a grid is inferred.
const MIN_CHANGES: usize = 20;

/// Per dimension: its grid, if its readings lie on one (every frame-to-frame change a
/// whole multiple of the smallest nonzero change, at least [`MIN_CHANGES`] of them).
pub fn detect(data: &RealData) -> Vec<Option<Grid>> {
    (0..data.names.len())
        .map(|k| {
            let changes: Vec<f64> = data
                .episodes
                .iter()
                .flat_map(|ep| ep.obs.windows(2).map(move |w| (w[1][k] - w[0][k]).abs()))
                .filter(|d| *d > 0.0 && d.is_finite())
                .collect();
            if changes.len() < MIN_CHANGES {
                return None;
            }
            // Smallest change that is not float32 rounding of an unchanged reading.
            let scale = data
                .episodes
                .iter()
                .flat_map(|ep| ep.obs.iter().map(move |o| o[k].abs()))
                .fold(0.0f64, f64::max)
                .max(1e-12);
            let step = changes
                .iter()
                .copied()
                .filter(|d| *d > 1e-6 * scale)
                .fold(f64::INFINITY, f64::min);
            if !step.is_finite() {
                return None;
            }
            let whole = changes
                .iter()
                .filter(|d| {
                    let r = *d / step;
                    (r - r.round()).abs() < TOLERANCE
                })
                .count();
            if (whole as f64) < ON_GRID * changes.len() as f64 {
                return None;
            }
            // The step by least squares over the changes (each a whole multiple of it),
            // the offset by a circular mean of the readings' phases on that step.
            let (num, den) = changes.iter().fold((0.0, 0.0), |(a, b), d| {
                let n = (d / step).round();
                (a + n * d, b + n * n)
            });
            let step = num / den;
            let tau = std::f64::consts::TAU;
            let (s, c) = data
                .episodes
                .iter()
                .flat_map(|ep| ep.obs.iter().map(move |o| o[k]))
                .fold((0.0, 0.0), |(s, c), x| {
                    let a = tau * x / step;
                    (s + a.sin(), c + a.cos())
                });
            Some(Grid {
                step,
                offset: (s.atan2(c) / tau * step).rem_euclid(step),
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::recorded::RealEpisode;

    fn data(rows: Vec<Vec<f64>>) -> RealData {
        RealData {
            label: "test".into(),
            names: vec!["qpos:a".into(), "qpos:b".into()],
            fps: 50.0,
            frame_skip: 1,
            episodes: vec![RealEpisode {
                index: 0,
                actions: vec![vec![]; rows.len()],
                obs: rows,
                initial_qpos: None,
                initial_qvel: None,
                anchor_obs: None,
            }],
        }
    }

    #[test]
    fn a_grid_is_found_where_readings_sit_on_one_and_not_elsewhere() {
        let q = 1.5e-3;
        let rows: Vec<Vec<f64>> = (0..200)
            .map(|f| {
                let t = f as f64 * 0.02;
                let x = (2.0 * t).sin() * 0.3 + 0.0004;
                vec![(x / q).round() * q + 0.0002, x + 1e-4 * (37.0 * t).sin()]
            })
            .collect();
        let g = detect(&data(rows));
        let a = g[0].expect("the quantised dimension");
        assert!((a.step - q).abs() < 1e-9, "{a:?}");
        assert!((a.snap(0.01) - (0.0002 + (0.0098f64 / q).round() * q)).abs() < 1e-12);
        assert!(g[1].is_none(), "{:?}", g[1]);
    }
}
