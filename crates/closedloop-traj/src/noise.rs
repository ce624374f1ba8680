//! The exploration noise of a rollout: the standard-normal draws ε_0..ε_{T−1} that a
//! stochastic controller scales by its covariance's Cholesky factor.
//!
//! - [`Noise::White`]: independent draws per step.
//! - [`Noise::Smoothed`]: the reference implementation's default (its `generate_noise` with
//!   `smooth_noise_var` 2 and renormalisation): each action dimension's sequence of draws
//!   is smoothed by a Gaussian filter of σ steps (scipy's `gaussian_filter1d`: reflecting
//!   edges, kernel truncated at 4σ) and divided by its standard deviation over the episode,
//!   so every ε_t still has about unit variance. The noise is then correlated over about
//!   σ steps: a torque-driven arm at 20 Hz is displaced by it, where white noise of the same
//!   variance averages out through the arm's inertia. (The draws then no longer match the
//!   controller's per-step Gaussian exactly; the reference accepts that for smoother,
//!   further-reaching exploration.)
//!
//! Not here: how the draws are seeded (each rollout's own seed, [`crate::samples`]).

use closedloop_core::seed::{Rng, standard_normal};
use serde::{Deserialize, Serialize};

/// How a rollout's noise is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Noise {
    /// Independent standard-normal draws.
    #[default]
    White,
    /// Per action dimension, Gaussian-filtered over time with this σ (steps), then
    /// renormalised to unit variance over the episode.
    Smoothed {
        /// Filter width σ in control steps (the reference: 2).
        sigma_steps: f64,
    },
}

impl Noise {
    /// The reference implementation's default: smoothed with σ = 2 steps.
    pub const REFERENCE: Self = Self::Smoothed { sigma_steps: 2.0 };

    /// `horizon` draws of width `du`, [T][du]. The white draws are taken step by step
    /// (so they equal per-step sampling from the same generator); the smoothed ones filter
    /// the same draws.
    pub fn draw(&self, rng: &mut Rng, horizon: usize, du: usize) -> Vec<Vec<f64>> {
        let mut eps: Vec<Vec<f64>> = (0..horizon)
            .map(|_| (0..du).map(|_| standard_normal(rng)).collect())
            .collect();
        if let Self::Smoothed { sigma_steps } = *self
            && sigma_steps > 0.0
            && horizon > 1
        {
            for j in 0..du {
                let column: Vec<f64> = eps.iter().map(|e| e[j]).collect();
                let mut smooth = gaussian_filter(&column, sigma_steps);
                let n = smooth.len() as f64;
                let mean = smooth.iter().sum::<f64>() / n;
                let var = smooth.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n;
                let sd = var.sqrt();
                if sd > 0.0 {
                    for v in &mut smooth {
                        *v /= sd;
                    }
                }
                for (e, v) in eps.iter_mut().zip(smooth) {
                    e[j] = v;
                }
            }
        }
        eps
    }
}

/// scipy's `gaussian_filter1d(x, sigma)` with its defaults: mode "reflect" (x_{−1} = x_0,
/// x_{−2} = x_1, …), kernel radius ⌊4σ + ½⌋, weights exp(−k²/2σ²) normalised to sum 1.
pub fn gaussian_filter(x: &[f64], sigma: f64) -> Vec<f64> {
    let n = x.len() as isize;
    let radius = (4.0 * sigma + 0.5) as isize;
    let mut w: Vec<f64> = (-radius..=radius)
        .map(|k| (-0.5 * (k as f64 / sigma).powi(2)).exp())
        .collect();
    let z: f64 = w.iter().sum();
    for v in &mut w {
        *v /= z;
    }
    let at = |i: isize| -> f64 {
        // Half-sample symmetric reflection, repeated for kernels wider than the signal.
        let period = 2 * n;
        let mut i = i.rem_euclid(period);
        if i >= n {
            i = period - 1 - i;
        }
        x[i as usize]
    };
    (0..n)
        .map(|i| {
            (-radius..=radius)
                .zip(&w)
                .map(|(k, wk)| wk * at(i + k))
                .sum()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use closedloop_core::rng_from_seed;

    #[test]
    fn the_filter_matches_scipy() {
        // scipy.ndimage.gaussian_filter1d([0, 0, 1, 0, 0, 0, 4], 1.0)
        let y = gaussian_filter(&[0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 4.0], 1.0);
        let want = [
            0.05842299, 0.24210528, 0.39947879, 0.26023421, 0.28768308, 1.18828215, 2.56379349,
        ];
        for (a, b) in y.iter().zip(want) {
            assert!((a - b).abs() < 1e-6, "{y:?}");
        }
    }

    #[test]
    fn smoothed_noise_has_unit_variance_and_correlates_neighbours() {
        let mut rng = rng_from_seed(3);
        let (t, du) = (100, 3);
        let (mut lag1, mut count) = (0.0, 0.0);
        for _ in 0..50 {
            let e = Noise::REFERENCE.draw(&mut rng, t, du);
            for j in 0..du {
                let c: Vec<f64> = e.iter().map(|r| r[j]).collect();
                let m = c.iter().sum::<f64>() / t as f64;
                let v = c.iter().map(|x| (x - m).powi(2)).sum::<f64>() / t as f64;
                assert!((v - 1.0).abs() < 1e-9);
                lag1 += c.windows(2).map(|w| (w[0] - m) * (w[1] - m)).sum::<f64>() / (t - 1) as f64;
                count += 1.0;
            }
        }
        // A σ = 2 Gaussian filter correlates neighbours by exp(−1/(4σ²)) ≈ 0.94.
        let r = lag1 / count;
        assert!(r > 0.85 && r < 0.97, "{r}");
        let mut white = rng_from_seed(3);
        let w = Noise::White.draw(&mut white, t, du);
        let mut again = rng_from_seed(3);
        let first: Vec<f64> = (0..du).map(|_| standard_normal(&mut again)).collect();
        assert_eq!(w[0], first);
    }
}
