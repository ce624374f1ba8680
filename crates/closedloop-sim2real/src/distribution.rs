//! The simulation-parameter distribution p_φ(ξ) = N(μ, Σ) with a full covariance (thesis
//! Sec. 7.3.3), sampled with every component clipped into its valid range, and its REPS
//! update (Peters et al. 2010) under a KL bound between successive distributions with a
//! minimum temperature of the sample weights (Table A.3), through
//! [`closedloop_traj::reps`] — the same REPS as chapters 2 and 4.
//!
//! A covariance that is not positive definite (degenerate after an update, or given so) is
//! repaired by adding the smallest multiple of I that makes its Cholesky factor exist; the
//! jitter is returned so that callers report it. Samples whose cost is not finite (a
//! blown-up simulation) are discarded and counted, never weighted.

use crate::Sim2RealError;
use crate::params::ParamSpace;
use closedloop_core::seed::{Rng, standard_normal};
use closedloop_traj::reps::{GaussianSearch, RepsConfig};
use closedloop_traj::spd::cholesky_jitter;
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// N(μ, Σ) over ξ.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ParamDistribution {
    /// Mean μ, in ξ order.
    pub mean: Vec<f64>,
    /// Covariance Σ, row-major.
    pub cov: Vec<Vec<f64>>,
}

/// What one REPS update did.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct UpdateInfo {
    /// Samples used.
    pub used: usize,
    /// Samples discarded for a non-finite cost.
    pub discarded: usize,
    /// Temperature η of the weights.
    pub temperature: f64,
    /// Effective sample size 1 / Σ w².
    pub effective_samples: f64,
    /// KL(p_new ‖ p_old) of the Gaussians.
    pub kl: f64,
}

impl ParamDistribution {
    /// N(mean, diag(std²)); errors on mismatched lengths or a non-positive std.
    pub fn diagonal(mean: &[f64], std: &[f64]) -> Result<Self, Sim2RealError> {
        if mean.len() != std.len() || mean.is_empty() {
            return Err(Sim2RealError::Config(format!(
                "distribution: {} means and {} standard deviations",
                mean.len(),
                std.len()
            )));
        }
        if let Some(s) = std.iter().find(|s| !(**s > 0.0 && s.is_finite())) {
            return Err(Sim2RealError::Config(format!(
                "distribution: standard deviation {s} is not positive"
            )));
        }
        let n = mean.len();
        let cov = (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| if i == j { std[i] * std[i] } else { 0.0 })
                    .collect()
            })
            .collect();
        Ok(Self {
            mean: mean.to_vec(),
            cov,
        })
    }

    /// Dimension.
    pub fn dim(&self) -> usize {
        self.mean.len()
    }

    fn mean_vec(&self) -> DVector<f64> {
        DVector::from_column_slice(&self.mean)
    }

    fn cov_mat(&self) -> DMatrix<f64> {
        let n = self.dim();
        DMatrix::from_fn(n, n, |i, j| self.cov[i][j])
    }

    fn set(&mut self, mean: &DVector<f64>, cov: &DMatrix<f64>) {
        let n = mean.len();
        self.mean = mean.iter().copied().collect();
        self.cov = (0..n)
            .map(|i| (0..n).map(|j| cov[(i, j)]).collect())
            .collect();
    }

    /// Standard deviations (square roots of the diagonal).
    pub fn std(&self) -> Vec<f64> {
        (0..self.dim())
            .map(|i| self.cov[i][i].max(0.0).sqrt())
            .collect()
    }

    /// Checks shape and finiteness against `space`, and repairs a covariance that is not
    /// positive definite; returns the jitter added to its diagonal (0 when none was needed).
    pub fn validate(&mut self, space: &ParamSpace) -> Result<f64, Sim2RealError> {
        let n = space.dim();
        if self.mean.len() != n || self.cov.len() != n || self.cov.iter().any(|r| r.len() != n) {
            return Err(Sim2RealError::Config(format!(
                "distribution has dimension {} (covariance {}×{}), the parameter space {n}",
                self.mean.len(),
                self.cov.len(),
                self.cov.first().map_or(0, Vec::len)
            )));
        }
        if self
            .mean
            .iter()
            .chain(self.cov.iter().flatten())
            .any(|v| !v.is_finite())
        {
            return Err(Sim2RealError::Config(
                "distribution has non-finite entries".into(),
            ));
        }
        let c = self.cov_mat();
        let sym = (&c + c.transpose()) * 0.5;
        let (_, jitter) = cholesky_jitter(&sym);
        let fixed = sym + DMatrix::identity(n, n) * jitter;
        let mean = self.mean_vec();
        self.set(&mean, &fixed);
        Ok(jitter)
    }

    /// `count` samples, each clipped into the valid ranges of `space`.
    pub fn sample(&self, space: &ParamSpace, count: usize, rng: &mut Rng) -> Vec<Vec<f64>> {
        let l = cholesky_jitter(&self.cov_mat()).0.l();
        let mu = self.mean_vec();
        (0..count)
            .map(|_| {
                let e = DVector::from_iterator(
                    self.dim(),
                    (0..self.dim()).map(|_| standard_normal(rng)),
                );
                let x = &mu + &l * e;
                space.clip(x.as_slice())
            })
            .collect()
    }

    /// One REPS update from samples `xi` and their costs (lower is better). Non-finite
    /// costs are discarded; fewer than two usable samples is an error.
    pub fn reps_update(
        &mut self,
        xi: &[Vec<f64>],
        costs: &[f64],
        cfg: &RepsConfig,
    ) -> Result<UpdateInfo, Sim2RealError> {
        let (kept, c): (Vec<DVector<f64>>, Vec<f64>) = xi
            .iter()
            .zip(costs)
            .filter(|(_, c)| c.is_finite())
            .map(|(x, c)| (DVector::from_column_slice(x), *c))
            .unzip();
        let discarded = xi.len() - kept.len();
        if kept.len() < 2 {
            return Err(Sim2RealError::Diverged {
                discarded,
                total: xi.len(),
            });
        }
        let old = self.clone();
        let mut search = GaussianSearch {
            mean: self.mean_vec(),
            cov: self.cov_mat(),
        };
        let eta = search.update(&kept, &c, cfg);
        // The weights the update used, at its temperature (no second dual search).
        let (w, _) = closedloop_traj::pi2::softmax_weights(&c, eta);
        self.set(&search.mean, &search.cov);
        Ok(UpdateInfo {
            used: kept.len(),
            discarded,
            temperature: eta,
            effective_samples: 1.0 / w.iter().map(|v| v * v).sum::<f64>(),
            kl: gaussian_kl(self, &old),
        })
    }
}

/// KL(p ‖ q) of two Gaussians of the same dimension.
pub fn gaussian_kl(p: &ParamDistribution, q: &ParamDistribution) -> f64 {
    let n = p.dim() as f64;
    let (sp, sq) = (p.cov_mat(), q.cov_mat());
    let (lq, _) = cholesky_jitter(&sq);
    let (lp, _) = cholesky_jitter(&sp);
    let d = q.mean_vec() - p.mean_vec();
    let tr = lq.solve(&sp).trace();
    let maha = d.dot(&lq.solve(&d));
    let logdet = |l: &nalgebra::Cholesky<f64, nalgebra::Dyn>| {
        2.0 * l.l().diagonal().iter().map(|v| v.ln()).sum::<f64>()
    };
    0.5 * (tr + maha - n + logdet(&lq) - logdet(&lp))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::{ParamSpec, Scale};
    use closedloop_core::rng_from_seed;
    use closedloop_sim::Scene;
    use closedloop_sim::overrides::Param;

    fn space() -> ParamSpace {
        let scene = Scene::load("drawer_v1").expect("scene");
        let spec = |name: &str, c: usize, range: [f64; 2]| ParamSpec {
            name: name.into(),
            param: Param::BodyPos,
            object: "cabinet".into(),
            component: c,
            scale: Scale::Linear,
            unit: "m".into(),
            range,
        };
        ParamSpace::new(
            vec![spec("x", 0, [-0.3, 0.3]), spec("y", 1, [0.8, 1.1])],
            &scene,
        )
        .expect("space")
    }

    #[test]
    fn samples_stay_in_range_and_a_degenerate_covariance_is_jittered() {
        let space = space();
        let mut d = ParamDistribution::diagonal(&[0.25, 0.95], &[0.2, 0.01]).expect("dist");
        let s = d.sample(&space, 500, &mut rng_from_seed(1));
        assert!(
            s.iter()
                .all(|x| (-0.3..=0.3).contains(&x[0]) && (0.8..=1.1).contains(&x[1]))
        );
        assert!(
            s.iter().any(|x| x[0] == 0.3),
            "clipping at the upper bound happens"
        );
        d.cov = vec![vec![1.0, 1.0], vec![1.0, 1.0]];
        let jitter = d.validate(&space).expect("repaired");
        assert!(jitter > 0.0);
        d.mean = vec![0.0];
        assert!(d.validate(&space).is_err());
        assert!(ParamDistribution::diagonal(&[0.0], &[0.0]).is_err());
    }

    #[test]
    fn reps_moves_towards_low_cost_within_the_kl_bound_and_drops_nan() {
        let space = space();
        let mut d = ParamDistribution::diagonal(&[0.0, 0.95], &[0.05, 0.02]).expect("dist");
        let mut rng = rng_from_seed(3);
        let cfg = RepsConfig {
            kl_bound: 1.0,
            min_temperature: 1e-3,
            min_variance: 1e-10,
            prior_samples: 0.0,
        };
        for _ in 0..15 {
            let xi = d.sample(&space, 200, &mut rng);
            let mut c: Vec<f64> = xi
                .iter()
                .map(|x| (x[0] - 0.15).abs() + (x[1] - 0.9).powi(2))
                .collect();
            c[0] = f64::NAN;
            let info = d.reps_update(&xi, &c, &cfg).expect("update");
            assert_eq!(info.discarded, 1);
            assert!(info.kl.is_finite());
        }
        assert!((d.mean[0] - 0.15).abs() < 0.02, "{:?}", d.mean);
        let all_nan = vec![f64::NAN; 3];
        let e = d
            .reps_update(&vec![vec![0.0, 0.9]; 3], &all_nan, &cfg)
            .expect_err("an error");
        assert!(e.to_string().contains("3 of 3"), "{e}");
    }

    #[test]
    fn kl_of_identical_gaussians_is_zero() {
        let d = ParamDistribution::diagonal(&[0.1, 0.9], &[0.1, 0.3]).expect("dist");
        assert!(gaussian_kl(&d, &d).abs() < 1e-12);
        let mut e = d.clone();
        e.mean[0] += 0.1;
        assert!((gaussian_kl(&e, &d) - 0.5).abs() < 1e-9);
    }
}
