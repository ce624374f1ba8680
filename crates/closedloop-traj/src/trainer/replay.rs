//! Replay of earlier iterations' supervised targets in the global policy's fit.
//!
//! The thesis names experience replay, "reusing old instances for training", as the cure
//! for the policy forgetting old task instances under global policy sampling and leaves it
//! to future work; it lowered the learning rate instead (Sec. 2.5.3). With
//! [`TrainConfig::policy_replay`](super::TrainConfig::policy_replay) = r > 0 every fit also
//! sees the (state, target, precision) triples of the r previous fits, so the policy is
//! regressed onto all recent instances at once; r = 0 (the thesis) fits on the current
//! iteration's data only. Precisions are stored once per (condition, step) — they do not
//! depend on the sample — so an iteration costs its states and targets plus T·M small
//! matrices.
//!
//! Not here: what the targets are (the driver and the global-sampling step make them).

use crate::policy::GlobalPolicy;
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

/// One fit's data: rows with an index into the shared precision table.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct FitBatch {
    /// States.
    pub x: Vec<DVector<f64>>,
    /// Targets.
    pub y: Vec<DVector<f64>>,
    /// Index of each row's precision in `precisions`.
    pub which: Vec<usize>,
    /// The distinct precisions.
    pub precisions: Vec<DMatrix<f64>>,
}

impl FitBatch {
    /// Adds a row whose precision is `precisions[which]`.
    pub fn push(&mut self, x: DVector<f64>, y: DVector<f64>, which: usize) {
        self.x.push(x);
        self.y.push(y);
        self.which.push(which);
    }

    /// Adds a precision and returns its index.
    pub fn precision(&mut self, p: DMatrix<f64>) -> usize {
        self.precisions.push(p);
        self.precisions.len() - 1
    }
}

/// The last fits' data.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct ReplayBuffer {
    batches: VecDeque<FitBatch>,
}

impl ReplayBuffer {
    /// Fits `pi` on `batch` and the up to `keep` batches before it (full precisions when
    /// `precision`, else the scalar weight tr(P)/du), then keeps `batch` and drops the
    /// oldest beyond `keep`. Returns the fit's loss.
    pub fn fit(
        &mut self,
        keep: usize,
        precision: bool,
        pi: &mut dyn GlobalPolicy,
        batch: FitBatch,
        seed: u64,
    ) -> f64 {
        let (mut xs, mut ys, mut ps) = (Vec::new(), Vec::new(), Vec::new());
        for b in self.batches.iter().chain(std::iter::once(&batch)) {
            xs.extend(b.x.iter().cloned());
            ys.extend(b.y.iter().cloned());
            ps.extend(b.which.iter().map(|&i| b.precisions[i].clone()));
        }
        let loss = if precision {
            pi.fit_precision(&xs, &ys, &ps, seed)
        } else {
            let w: Vec<f64> = ps
                .iter()
                .map(|p| p.trace() / p.nrows().max(1) as f64)
                .collect();
            pi.fit(&xs, &ys, &w, seed)
        };
        if keep > 0 {
            self.batches.push_back(batch);
            while self.batches.len() > keep {
                self.batches.pop_front();
            }
        }
        loss
    }

    /// Batches held.
    pub fn len(&self) -> usize {
        self.batches.len()
    }

    /// Whether none is held.
    pub fn is_empty(&self) -> bool {
        self.batches.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::policy::LinearPolicy;

    /// States x ∈ {offset, offset + 1} with targets y = slope · x.
    fn batch(offset: f64, slope: f64) -> FitBatch {
        let mut b = FitBatch::default();
        let p = b.precision(DMatrix::identity(1, 1));
        for x in [offset, offset + 1.0] {
            b.push(
                DVector::from_element(1, x),
                DVector::from_element(1, slope * x),
                p,
            );
        }
        b
    }

    #[test]
    fn a_replayed_batch_stays_in_the_fit_and_the_oldest_leaves() {
        // Without replay the second fit forgets the first batch's targets.
        let mut plain = ReplayBuffer::default();
        let mut pi = LinearPolicy::new(1, 1, 1.0);
        plain.fit(0, true, &mut pi, batch(0.0, 1.0), 0);
        plain.fit(0, true, &mut pi, batch(10.0, 1.0), 0);
        assert!(plain.is_empty());
        // With one batch kept, a fit to a conflicting batch is pulled towards the kept one.
        let mut kept = ReplayBuffer::default();
        let mut a = LinearPolicy::new(1, 1, 1.0);
        let mut b = LinearPolicy::new(1, 1, 1.0);
        kept.fit(1, true, &mut a, batch(0.0, 1.0), 0);
        let mut fresh = ReplayBuffer::default();
        fresh.fit(0, true, &mut b, batch(0.0, 3.0), 0);
        kept.fit(1, true, &mut a, batch(0.0, 3.0), 0);
        let (ya, yb) = (a.mean(&[1.0])[0], b.mean(&[1.0])[0]);
        assert!((yb - 3.0).abs() < 0.05, "{yb}");
        assert!(ya > 1.5 && ya < 2.5, "replayed fit {ya}");
        assert_eq!(kept.len(), 1);
    }
}
