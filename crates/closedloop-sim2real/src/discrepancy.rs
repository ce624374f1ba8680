//! The observation discrepancy D(τ_sim, τ_real) of thesis Eq. 7.4:
//!
//! D = w_ℓ1 Σ_t ‖W ∘ g(o_sim − o_real)_t‖₁ + w_ℓ2 Σ_t ‖W ∘ g(o_sim − o_real)_t‖₂²,
//!
//! with per-dimension importance weights W and g a Gaussian filter along time applied to the
//! difference, "to account for misalignments of the trajectories" (Sec. 7.3.3). The filter
//! follows `scipy.ndimage.gaussian_filter1d`: standard deviation σ in time steps, kernel
//! radius ⌊truncate · σ + ½⌋ steps, mirrored ("reflect") boundaries — Table A.3's σ = 5 and
//! truncation 4 are scipy's `sigma` and (default) `truncate`.
//!
//! Episodes of unequal length (a simulated episode that terminated early, a recorded one cut
//! short) are handled by an explicit [`LengthPolicy`]: by default the shorter one is held at
//! its last observation up to the longer's length, so a trajectory that stops early is
//! charged for where it stopped rather than rewarded with fewer terms.

use crate::Sim2RealError;
use serde::{Deserialize, Serialize};

/// What to do when the two observation sequences differ in length.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum LengthPolicy {
    /// Repeat the shorter sequence's last observation up to the longer's length.
    #[default]
    HoldLast,
    /// Compare only the common prefix.
    Truncate,
}

/// Settings of D (Table A.3 defaults).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct DiscrepancyConfig {
    /// w_ℓ1.
    pub l1_weight: f64,
    /// w_ℓ2.
    pub l2_weight: f64,
    /// Gaussian filter σ in time steps (0 turns the filter off).
    pub smoothing_sigma_steps: f64,
    /// Filter radius in units of σ (scipy's `truncate`).
    pub smoothing_truncate: f64,
    /// Unequal lengths.
    pub length: LengthPolicy,
}

impl Default for DiscrepancyConfig {
    fn default() -> Self {
        Self {
            l1_weight: 0.5,
            l2_weight: 1.0,
            smoothing_sigma_steps: 5.0,
            smoothing_truncate: 4.0,
            length: LengthPolicy::HoldLast,
        }
    }
}

/// The normalised Gaussian kernel for σ (steps) and truncate; `[1]` when σ is 0.
pub fn gaussian_kernel(sigma: f64, truncate: f64) -> Vec<f64> {
    if sigma <= 0.0 {
        return vec![1.0];
    }
    let r = (truncate * sigma + 0.5).floor() as i64;
    let k: Vec<f64> = (-r..=r)
        .map(|i| (-0.5 * (i as f64 / sigma).powi(2)).exp())
        .collect();
    let s: f64 = k.iter().sum();
    k.into_iter().map(|v| v / s).collect()
}

/// Index `i` mirrored into `0..n` (scipy "reflect": d c b a | a b c d | d c b a).
fn reflect(i: i64, n: i64) -> usize {
    let period = 2 * n;
    let m = i.rem_euclid(period);
    (if m < n { m } else { period - 1 - m }) as usize
}

/// Filters `x` (one dimension over time) with `kernel`.
pub fn smooth(x: &[f64], kernel: &[f64]) -> Vec<f64> {
    let n = x.len() as i64;
    let r = (kernel.len() / 2) as i64;
    (0..n)
        .map(|t| {
            kernel
                .iter()
                .enumerate()
                .map(|(k, w)| w * x[reflect(t + k as i64 - r, n)])
                .sum()
        })
        .collect()
}

/// D between two observation sequences (`[T][dims]`, the same dimensions in the same
/// order) with `weights` per dimension.
pub fn discrepancy(
    sim: &[Vec<f64>],
    real: &[Vec<f64>],
    weights: &[f64],
    cfg: &DiscrepancyConfig,
) -> Result<f64, Sim2RealError> {
    if sim.is_empty() || real.is_empty() {
        return Err(Sim2RealError::Config(
            "discrepancy of an empty episode".into(),
        ));
    }
    let dims = weights.len();
    if let Some(bad) = sim.iter().chain(real).find(|o| o.len() != dims) {
        return Err(Sim2RealError::Config(format!(
            "discrepancy: an observation has {} dimensions, the weights {dims}",
            bad.len()
        )));
    }
    let len = match cfg.length {
        LengthPolicy::HoldLast => sim.len().max(real.len()),
        LengthPolicy::Truncate => sim.len().min(real.len()),
    };
    let at = |s: &[Vec<f64>], t: usize, d: usize| s[t.min(s.len() - 1)][d];
    let kernel = gaussian_kernel(cfg.smoothing_sigma_steps, cfg.smoothing_truncate);
    let mut l1 = 0.0;
    let mut l2 = 0.0;
    for (d, &w) in weights.iter().enumerate() {
        if w == 0.0 {
            continue;
        }
        let diff: Vec<f64> = (0..len).map(|t| at(sim, t, d) - at(real, t, d)).collect();
        for v in smooth(&diff, &kernel) {
            l1 += (w * v).abs();
            l2 += (w * v).powi(2);
        }
    }
    let out = cfg.l1_weight * l1 + cfg.l2_weight * l2;
    Ok(if out.is_finite() { out } else { f64::NAN })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn kernel_matches_scipy() {
        // scipy.ndimage's kernel, exp(−x²/2σ²) normalised over x = −20..20 (computed with
        // NumPy): centre and first taps.
        let k = gaussian_kernel(5.0, 4.0);
        assert_eq!(k.len(), 41);
        assert!((k.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        assert!((k[20] - 0.079_791_66).abs() < 1e-8, "{}", k[20]);
        assert!((k[0] - 2.676_712e-5).abs() < 1e-10, "{}", k[0]);
        // reflect mode: a constant stays constant, a step keeps its mean.
        let s = smooth(&[2.0; 7], &k);
        assert!(s.iter().all(|v| (v - 2.0).abs() < 1e-12));
    }

    #[test]
    fn unequal_lengths_are_explicit() {
        let real: Vec<Vec<f64>> = (0..10).map(|t| vec![t as f64]).collect();
        let sim = real[..5].to_vec();
        let cfg = DiscrepancyConfig {
            smoothing_sigma_steps: 0.0,
            ..Default::default()
        };
        let held = discrepancy(&sim, &real, &[1.0], &cfg).expect("d");
        // held at 4: differences 1..5 over the last 5 steps.
        let want: f64 = (1..=5).map(|v| 0.5 * v as f64 + (v * v) as f64).sum();
        assert!((held - want).abs() < 1e-12);
        let cut = DiscrepancyConfig {
            length: LengthPolicy::Truncate,
            ..cfg
        };
        assert_eq!(discrepancy(&sim, &real, &[1.0], &cut).expect("d"), 0.0);
        assert!(discrepancy(&sim, &real, &[1.0, 1.0], &cfg).is_err());
        assert!(discrepancy(&[], &real, &[1.0], &cfg).is_err());
    }

    proptest! {
        /// D ≥ 0, D(a, a) = 0, D is symmetric, and a zero weight hides a dimension.
        #[test]
        fn discrepancy_is_a_symmetric_nonnegative_distance(
            a in prop::collection::vec(prop::collection::vec(-5.0f64..5.0, 2), 1..40),
            b in prop::collection::vec(prop::collection::vec(-5.0f64..5.0, 2), 1..40),
            w in 0.0f64..2.0,
        ) {
            let cfg = DiscrepancyConfig::default();
            let ab = discrepancy(&a, &b, &[w, 1.0], &cfg).expect("d");
            let ba = discrepancy(&b, &a, &[w, 1.0], &cfg).expect("d");
            prop_assert!(ab >= 0.0);
            prop_assert!((ab - ba).abs() <= 1e-9 * (1.0 + ab));
            prop_assert_eq!(discrepancy(&a, &a, &[w, 1.0], &cfg).expect("d"), 0.0);
            let mut a2 = a.clone();
            for o in &mut a2 { o[0] += 3.0; }
            let hidden = discrepancy(&a2, &b, &[0.0, 1.0], &cfg).expect("d");
            let base = discrepancy(&a, &b, &[0.0, 1.0], &cfg).expect("d");
            prop_assert!((hidden - base).abs() < 1e-12);
        }
    }
}
