//! The global policy's TVLG linearisation as a *regression* on the sampled states (what the
//! MDGPS step bounds its KL against, thesis Sec. 3.5): per step t, the joint Gaussian of
//! (x, π(x)) over the N rollouts' states, with a normal-inverse-Wishart prior whose mean and
//! scatter are those of all N·T pairs of the condition (the reference implementation's
//! policy prior with a single mixture component), conditioned to K_t, k_t.
//!
//! Why not the Jacobian ([`crate::policy::linearize`]): a network fitted to a few rollouts
//! has its values pinned at the sampled states but not its slopes, and the Jacobian at the
//! mean state picks those unpinned slopes up; the regression's gains are the ones π shows
//! along the states it is actually used on. For a linear π both give the same K and k
//! (tested). Directions in which the states never vary get zero gain (their effect is in k).

use crate::Tvlg;
use crate::policy::GlobalPolicy;
use crate::spd::{cholesky_jitter, symmetrize};
use nalgebra::{DMatrix, DVector};

/// π linearised on the states `x[i][t]` (N rollouts × T steps) with prior weight
/// `strength` (pseudo-rollouts; the reference implementation's default is 1); C_t = Σ_π plus
/// the regression's residual covariance.
pub fn linearize_on_samples(pi: &dyn GlobalPolicy, x: &[Vec<DVector<f64>>], strength: f64) -> Tvlg {
    let (dx, du) = (pi.dx(), pi.du());
    let n = x.len();
    let t_max = x.first().map_or(0, |r| r.len().saturating_sub(1));
    let dz = dx + du;
    // z = (x, π(x)) for every rollout and step.
    let z: Vec<Vec<DVector<f64>>> = x
        .iter()
        .map(|row| {
            row.iter()
                .take(t_max)
                .map(|xt| {
                    let mut v = DVector::zeros(dz);
                    v.rows_mut(0, dx).copy_from(xt);
                    v.rows_mut(dx, du)
                        .copy_from(&DVector::from_vec(pi.mean(xt.as_slice())));
                    v
                })
                .collect()
        })
        .collect();
    let all: Vec<&DVector<f64>> = z.iter().flatten().collect();
    let (mu0, phi) = moments(&all);
    let (mut gains, mut offsets) = (Vec::with_capacity(t_max), Vec::with_capacity(t_max));
    let mut covs = Vec::with_capacity(t_max);
    for t in 0..t_max {
        let pts: Vec<&DVector<f64>> = z.iter().map(|r| &r[t]).collect();
        let (mu, emp) = moments(&pts);
        let nf = n as f64;
        let d = &mu - &mu0;
        let sigma = symmetrize(
            &((emp * nf
                + &phi * strength
                + (&d * d.transpose()) * (nf * strength / (nf + strength)))
                / (nf + strength)),
        );
        let sxx = sigma.view((0, 0), (dx, dx)).into_owned() + DMatrix::identity(dx, dx) * 1e-9;
        let syx = sigma.view((dx, 0), (du, dx)).into_owned();
        let chol = cholesky_jitter(&sxx).0;
        let k = chol.solve(&syx.transpose()).transpose();
        let mx = mu.rows(0, dx).into_owned();
        let mut_u = mu.rows(dx, du).into_owned();
        offsets.push(&mut_u - &k * &mx);
        // C_t = Σ_π + the regression's conditional covariance Σ_uu − K Σ_xu (the
        // reference's `pol_S += pol_sig`): where π is not linear along the samples, the
        // linearisation says so and the KL bound against it loosens.
        let suu = sigma.view((dx, dx), (du, du)).into_owned();
        covs.push(symmetrize(&(pi.covariance() + suu - &k * syx.transpose())));
        gains.push(k);
    }
    Tvlg::new(gains, offsets, covs, 0.0)
}

/// Mean and (1/N-normalised) scatter of `pts`.
fn moments(pts: &[&DVector<f64>]) -> (DVector<f64>, DMatrix<f64>) {
    let dim = pts.first().map_or(0, |p| p.len());
    let n = pts.len().max(1) as f64;
    let mut mu = DVector::zeros(dim);
    for p in pts {
        mu += *p;
    }
    mu /= n;
    let mut cov = DMatrix::zeros(dim, dim);
    for p in pts {
        let d = *p - &mu;
        cov += &d * d.transpose();
    }
    (mu, cov / n)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::policy::{LinearPolicy, linearize};

    fn states(n: usize, t: usize) -> Vec<Vec<DVector<f64>>> {
        (0..n)
            .map(|i| {
                (0..=t)
                    .map(|s| {
                        let (a, b) = (i as f64, s as f64);
                        DVector::from_vec(vec![0.1 * b + 0.01 * a, (0.3 * b).sin() - 0.02 * a, 1.0])
                    })
                    .collect()
            })
            .collect()
    }

    #[test]
    fn a_linear_policy_is_recovered_exactly_along_the_varying_directions() {
        let mut pi = LinearPolicy::new(3, 2, 0.5);
        pi.weight = DMatrix::from_row_slice(2, 3, &[1.0, -2.0, 0.0, 0.5, 0.25, 0.0]);
        pi.bias = DVector::from_vec(vec![0.3, -0.1]);
        let x = states(3, 10);
        let lin = linearize_on_samples(&pi, &x, 1.0);
        let jac = linearize(&pi, &x[0][..10]);
        for t in 0..10 {
            assert!(
                (&lin.gains[t] - &jac.gains[t]).amax() < 1e-6,
                "t {t}: {}",
                lin.gains[t]
            );
            // Same mean action at every sampled state.
            for row in &x {
                let a = lin.mean_action(t, row[t].as_slice());
                let b = pi.mean(row[t].as_slice());
                assert!((a[0] - b[0]).abs() < 1e-6 && (a[1] - b[1]).abs() < 1e-6);
            }
        }
        assert!(
            (lin.cov(0) - pi.covariance()).amax() < 1e-6,
            "{}",
            lin.cov(0)
        );
    }

    #[test]
    fn a_kinked_policy_gets_the_average_slope_not_the_local_one() {
        // π(x) = |x₀| (one action) sampled on both sides of the kink at step 0: the
        // Jacobian at the mean (x₀ ≈ 0⁺) says slope 1, the regression about 0.
        struct Abs(DMatrix<f64>);
        impl GlobalPolicy for Abs {
            fn dx(&self) -> usize {
                1
            }
            fn du(&self) -> usize {
                1
            }
            fn mean(&self, x: &[f64]) -> Vec<f64> {
                vec![x[0].abs()]
            }
            fn covariance(&self) -> &DMatrix<f64> {
                &self.0
            }
            fn set_covariance(&mut self, c: DMatrix<f64>) {
                self.0 = c;
            }
            fn fit(&mut self, _: &[DVector<f64>], _: &[DVector<f64>], _: &[f64], _: u64) -> f64 {
                0.0
            }
        }
        let pi = Abs(DMatrix::identity(1, 1));
        let x: Vec<Vec<DVector<f64>>> = [-0.5, 0.5, 0.01]
            .iter()
            .map(|v| vec![DVector::from_vec(vec![*v]); 2])
            .collect();
        let lin = linearize_on_samples(&pi, &x, 1.0);
        assert!(lin.gains[0][(0, 0)].abs() < 0.1, "{}", lin.gains[0]);
        assert!((linearize(&pi, &x[2][..1]).gains[0][(0, 0)] - 1.0).abs() < 1e-6);
    }
}
