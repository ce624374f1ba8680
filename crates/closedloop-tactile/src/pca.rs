//! Principal component analysis of ST-HMP descriptors (thesis Sec. 4.4.1): the regrasp
//! policies see only the few largest principal components (5 for the individual linear
//! policies, 20 for the general one, Sec. 4.5.2–4.5.3).
//!
//! The descriptors are long (sensors × S × T × M, thousands of values) and the examples
//! fewer, so the components come from whichever scatter matrix is smaller: the d × d
//! covariance, or the n × n Gram matrix of the centred examples, whose eigenvectors u give
//! the components Xᵀu / ‖Xᵀu‖. Each component's sign is fixed so that its largest-magnitude
//! loading is positive, making the projection deterministic.
//!
//! Not here: whitening (the policies take raw projections; the general policy
//! standardises its own inputs).

use crate::TactileError;
use crate::moments::column_means;
use nalgebra::{DMatrix, DVector, SymmetricEigen};
use serde::{Deserialize, Serialize};

/// A fitted projection onto the leading principal components.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Pca {
    /// Mean of the training examples, length d.
    pub mean: Vec<f64>,
    /// Components, one unit vector of length d per row, largest variance first.
    pub components: Vec<Vec<f64>>,
    /// Variance of the training examples along each component.
    pub variance: Vec<f64>,
    /// Total variance of the training examples (sum over all d directions).
    pub total_variance: f64,
}

impl Pca {
    /// Fits `k` components to the rows of `x`.
    pub fn fit(x: &[Vec<f64>], k: usize) -> Result<Self, TactileError> {
        let n = x.len();
        let d = x.first().map_or(0, Vec::len);
        if n < 2 || d == 0 {
            return Err(TactileError::Shape(format!(
                "PCA needs at least 2 examples with features; got {n} of {d}"
            )));
        }
        if let Some(i) = x.iter().position(|r| r.len() != d) {
            return Err(TactileError::Shape(format!(
                "example {i} has {} features, example 0 has {d}",
                x[i].len()
            )));
        }
        if k == 0 || k > d.min(n - 1) {
            return Err(TactileError::Config(format!(
                "{k} components from {n} examples of {d} features (at most {})",
                d.min(n - 1)
            )));
        }
        let mean = column_means(x);
        let centred = DMatrix::from_fn(n, d, |i, j| x[i][j] - mean[j]);
        let total_variance = centred.norm_squared() / (n - 1) as f64;
        let (dirs, vals) = if d <= n {
            let eig = SymmetricEigen::new(centred.tr_mul(&centred) / (n - 1) as f64);
            leading(&eig, k, |v| v)
        } else {
            let eig = SymmetricEigen::new(&centred * centred.transpose() / (n - 1) as f64);
            leading(&eig, k, |u| centred.tr_mul(&u))
        };
        let components = dirs
            .into_iter()
            .map(|v| {
                let v = &v / v.norm().max(1e-300);
                let lead = v.iamax();
                let v = if v[lead] < 0.0 { -v } else { v };
                v.iter().copied().collect()
            })
            .collect();
        Ok(Self {
            mean,
            components,
            variance: vals,
            total_variance,
        })
    }

    /// Components k.
    pub fn dims(&self) -> usize {
        self.components.len()
    }

    /// The projection of `x` on the components (length k).
    pub fn transform(&self, x: &[f64]) -> Result<Vec<f64>, TactileError> {
        if x.len() != self.mean.len() {
            return Err(TactileError::Shape(format!(
                "PCA fitted on {} features; got {}",
                self.mean.len(),
                x.len()
            )));
        }
        Ok(self
            .components
            .iter()
            .map(|c| {
                c.iter()
                    .zip(x)
                    .zip(&self.mean)
                    .map(|((c, v), m)| c * (v - m))
                    .sum()
            })
            .collect())
    }

    /// The projection of `x` in units of each component's standard deviation over the
    /// training examples (whitened).
    pub fn transform_whitened(&self, x: &[f64]) -> Result<Vec<f64>, TactileError> {
        Ok(self
            .transform(x)?
            .iter()
            .zip(&self.variance)
            .map(|(c, v)| c / v.sqrt().max(1e-12))
            .collect())
    }

    /// Fraction of the total variance the components keep.
    pub fn explained(&self) -> f64 {
        self.variance.iter().sum::<f64>() / self.total_variance.max(1e-300)
    }
}

/// The `k` eigenvectors of largest eigenvalue (mapped by `to_feature_space`) and their
/// eigenvalues, largest first.
fn leading(
    eig: &SymmetricEigen<f64, nalgebra::Dyn>,
    k: usize,
    to_feature_space: impl Fn(DVector<f64>) -> DVector<f64>,
) -> (Vec<DVector<f64>>, Vec<f64>) {
    let mut order: Vec<usize> = (0..eig.eigenvalues.len()).collect();
    order.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
    order
        .into_iter()
        .take(k)
        .map(|i| {
            (
                to_feature_space(eig.eigenvectors.column(i).into_owned()),
                eig.eigenvalues[i].max(0.0),
            )
        })
        .unzip()
}

#[cfg(test)]
mod tests {
    use super::*;
    use closedloop_core::seed::{rng_from_seed, standard_normal};

    /// Examples with variance 9, 4, 1 along three orthonormal directions in d dimensions
    /// (plus a little isotropic noise).
    fn data(n: usize, d: usize, seed: u64) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
        let mut rng = rng_from_seed(seed);
        let mut dirs: Vec<Vec<f64>> = Vec::new();
        for _ in 0..3 {
            let mut v: Vec<f64> = (0..d).map(|_| standard_normal(&mut rng)).collect();
            for u in &dirs {
                let p: f64 = v.iter().zip(u).map(|(a, b)| a * b).sum();
                v.iter_mut().zip(u).for_each(|(a, b)| *a -= p * b);
            }
            let norm = v.iter().map(|a| a * a).sum::<f64>().sqrt();
            dirs.push(v.into_iter().map(|a| a / norm).collect());
        }
        let x = (0..n)
            .map(|_| {
                let s = [3.0, 2.0, 1.0].map(|sd| sd * standard_normal(&mut rng));
                (0..d)
                    .map(|j| {
                        5.0 + (0..3).map(|c| s[c] * dirs[c][j]).sum::<f64>()
                            + 0.01 * standard_normal(&mut rng)
                    })
                    .collect()
            })
            .collect();
        (x, dirs)
    }

    #[test]
    fn finds_the_directions_of_largest_variance_on_either_side() {
        // d < n (covariance) and d > n (Gram matrix) must agree with the construction.
        for (n, d) in [(400, 6), (200, 300)] {
            let (x, dirs) = data(n, d, 1);
            let pca = Pca::fit(&x, 3).expect("pca");
            for (c, truth) in pca.components.iter().zip(&dirs) {
                let cos: f64 = c.iter().zip(truth).map(|(a, b)| a * b).sum();
                assert!(cos.abs() > 0.98, "n {n}, d {d}: |cos| {cos}");
            }
            assert!(pca.variance[0] > pca.variance[1] && pca.variance[1] > pca.variance[2]);
            assert!(pca.explained() > 0.95);
            let z = pca.transform(&x[0]).expect("projection");
            assert_eq!(z.len(), 3);
        }
    }

    /// Whitened projections of the training examples have unit variance per component.
    #[test]
    fn whitened_components_have_unit_variance_on_the_training_set() {
        let (x, _) = data(400, 6, 3);
        let pca = Pca::fit(&x, 3).expect("pca");
        let z: Vec<Vec<f64>> = x
            .iter()
            .map(|r| pca.transform_whitened(r).expect("z"))
            .collect();
        for k in 0..3 {
            let var = z.iter().map(|r| r[k] * r[k]).sum::<f64>() / (z.len() - 1) as f64;
            assert!((var - 1.0).abs() < 0.02, "component {k}: variance {var}");
        }
    }

    #[test]
    fn refuses_bad_shapes_and_counts() {
        let (x, _) = data(10, 4, 2);
        assert!(Pca::fit(&x, 0).is_err());
        assert!(Pca::fit(&x, 5).is_err());
        assert!(Pca::fit(&x[..1], 1).is_err());
        let pca = Pca::fit(&x, 2).expect("pca");
        assert!(matches!(
            pca.transform(&[0.0; 3]),
            Err(TactileError::Shape(_))
        ));
    }
}
