//! How far predictions are from the recording, made comparable across dimensions of
//! different units: each observed dimension's residual is divided by that dimension's
//! *noise level* estimated from the data itself, so that a perfect model scores about the
//! noise floor whatever the units.
//!
//! Noise level: for white measurement noise of standard deviation σ, the k-th difference
//! Δᵏx has standard deviation σ·√C(2k, k), while a smooth signal's k-th difference shrinks
//! like (ωΔt)ᵏ. Orders 2 to 6 are tried and the smallest robust (median-based) estimate is
//! kept: low orders are inflated by the signal's curvature, high orders are not, and the
//! median ignores the occasional jump at a contact. It does not localise phases or onsets.

use super::shoot::ShootConfig;
use crate::recorded::RealData;

/// Per-dimension noise levels (σ in the dimension's unit), floored at `floor` times the
/// dimension's overall spread (a noise-free dimension would otherwise divide by zero).
pub fn noise_levels(data: &RealData, floor: f64) -> Vec<f64> {
    let n = data.names.len();
    (0..n)
        .map(|k| {
            let mut all: Vec<f64> = Vec::new();
            let mut best = f64::INFINITY;
            for order in 2..=6usize {
                let coef = binomial_row(order);
                let mut d: Vec<f64> = Vec::new();
                for ep in &data.episodes {
                    if order == 2 {
                        all.extend(ep.obs.iter().map(|o| o[k]));
                    }
                    d.extend(ep.obs.windows(order + 1).map(|w| {
                        w.iter()
                            .zip(&coef)
                            .map(|(o, c)| c * o[k])
                            .sum::<f64>()
                            .abs()
                    }));
                }
                if d.is_empty() {
                    continue;
                }
                // Var(Δᵏ noise) = σ² Σ c² = σ² C(2k, k); median |N(0, s²)| = 0.6745 s.
                let scale = coef.iter().map(|c| c * c).sum::<f64>().sqrt();
                best = best.min(median(&mut d) / (0.6745 * scale));
            }
            let spread = std_dev(&all);
            let sigma = if best.is_finite() { best } else { 0.0 };
            sigma.max(floor * spread).max(1e-12)
        })
        .collect()
}

/// Signed binomial coefficients of the k-th difference, (−1)^(k−i) C(k, i).
fn binomial_row(k: usize) -> Vec<f64> {
    let mut row = vec![1.0f64];
    for _ in 0..k {
        let mut next = vec![0.0; row.len() + 1];
        for (i, c) in row.iter().enumerate() {
            next[i] -= c;
            next[i + 1] += c;
        }
        row = next;
    }
    row
}

/// Variance of a zero-mean normal from its absolute values' median (the upper middle one
/// of an even count), (median / 0.6745)²; 0 for none.
pub fn robust_variance(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    (v.get(v.len() / 2).copied().unwrap_or(0.0) / 0.6745).powi(2)
}

fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(f64::total_cmp);
    let m = v.len() / 2;
    if v.len() % 2 == 1 {
        v[m]
    } else {
        0.5 * (v[m - 1] + v[m])
    }
}

fn std_dev(v: &[f64]) -> f64 {
    let n = v.len().max(1) as f64;
    let m = v.iter().sum::<f64>() / n;
    (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / n).sqrt()
}

/// Squared, noise-normalised residuals of one episode: `r[f][k] = ((pred − obs) / σ_k)²`,
/// with the frames `shoot` does not score (segment starts, where the prediction is the
/// observation by construction, and the burn-in) set to NaN so that callers skip them.
pub fn residuals(
    pred: &[Vec<f64>],
    obs: &[Vec<f64>],
    sigma: &[f64],
    shoot: ShootConfig,
) -> Vec<Vec<f64>> {
    pred.iter()
        .zip(obs)
        .enumerate()
        .map(|(f, (p, o))| {
            if !shoot.is_scored(f) {
                vec![f64::NAN; o.len()]
            } else {
                p.iter()
                    .zip(o)
                    .zip(sigma)
                    .map(|((a, b), s)| ((a - b) / s).powi(2))
                    .collect()
            }
        })
        .collect()
}

/// Adds white noise of standard deviation `sigma[k]` to column `k` of every row, drawn
/// row by row from `rng` (a bootstrap's fresh measurement noise).
pub fn add_noise(rows: &mut [Vec<f64>], sigma: &[f64], rng: &mut closedloop_core::seed::Rng) {
    for row in rows {
        for (v, s) in row.iter_mut().zip(sigma) {
            *v += s * closedloop_core::seed::standard_normal(rng);
        }
    }
}

/// Mean of the finite values (NaN when there are none): residual tables mark anchors and
/// missing frames with NaN.
pub fn finite_mean(values: impl IntoIterator<Item = f64>) -> f64 {
    let (s, n) = values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    if n == 0 { f64::NAN } else { s / n as f64 }
}

/// Each dimension's share of the total residual (sums to 1), by dimension index.
pub fn dimension_shares(tables: &[Vec<Vec<f64>>], dims: usize) -> Vec<f64> {
    let mut per = vec![0.0; dims];
    for row in tables.iter().flatten() {
        for (k, v) in row.iter().enumerate() {
            if v.is_finite() {
                per[k] += v;
            }
        }
    }
    let total: f64 = per.iter().sum();
    if total > 0.0 {
        per.iter_mut().for_each(|p| *p /= total);
    }
    per
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gap::{RealData, RealEpisode};
    use closedloop_core::seed::rng_from_seed;
    use rand::RngExt;

    fn gaussian(rng: &mut closedloop_core::seed::Rng) -> f64 {
        // Box–Muller.
        let (u, v): (f64, f64) = (rng.random_range(1e-12..1.0), rng.random_range(0.0..1.0));
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    }

    #[test]
    fn noise_levels_are_recovered_from_smooth_noisy_signals() {
        let mut rng = rng_from_seed(3);
        let sig = [1e-3, 0.05];
        let obs: Vec<Vec<f64>> = (0..2000)
            .map(|t| {
                let x = t as f64 * 0.02;
                vec![
                    0.8 * (1.3 * x).sin() + sig[0] * gaussian(&mut rng),
                    40.0 * (0.7 * x).cos() + sig[1] * gaussian(&mut rng),
                ]
            })
            .collect();
        let data = RealData {
            label: "t".into(),
            names: vec!["a".into(), "b".into()],
            fps: 50.0,
            frame_skip: 1,
            episodes: vec![RealEpisode {
                index: 0,
                actions: vec![vec![]; obs.len()],
                obs,
                initial_qpos: None,
                initial_qvel: None,
                anchor_obs: None,
            }],
        };
        let est = noise_levels(&data, 1e-9);
        for (e, s) in est.iter().zip(sig) {
            assert!((e / s - 1.0).abs() < 0.15, "estimated {e}, true {s}");
        }
    }

    #[test]
    fn residuals_skip_anchors_and_shares_point_at_the_wrong_dimension() {
        let obs = vec![vec![0.0, 0.0]; 6];
        let pred: Vec<Vec<f64>> = (0..6).map(|f| vec![0.1, 0.01 * f as f64]).collect();
        let r = residuals(
            &pred,
            &obs,
            &[0.1, 0.01],
            ShootConfig {
                horizon: 3,
                burn_in: 0,
            },
        );
        assert!(r[0][0].is_nan() && r[3][1].is_nan());
        assert!((r[1][0] - 1.0).abs() < 1e-12 && (r[2][1] - 4.0).abs() < 1e-12);
        let shares = dimension_shares(std::slice::from_ref(&r), 2);
        assert!((shares.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        assert!(shares[1] > shares[0], "{shares:?}");
        // Frames 1, 2, 4, 5: dim 0 gives 1 each, dim 1 gives 1, 4, 16, 25.
        let mean = finite_mean(r.iter().flatten().copied());
        assert!((mean - (4.0 + 46.0) / 8.0).abs() < 1e-12);
        assert!(finite_mean([f64::NAN]).is_nan());
    }
}
