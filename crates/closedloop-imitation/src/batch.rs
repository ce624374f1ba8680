//! State-action pairs as the discriminator and the intention predictor see them: each
//! row is [s, a] standardised by the expert data's statistics (closedloop-rl's
//! `ObsNormalizer`, fixed after it is fitted), turned into `[n, ·]` tensors.

use crate::ImitationError;
use burn::tensor::{Device, Tensor};
use closedloop_nets::convert::matrix;
use closedloop_rl::ObsNormalizer;

/// Matching rows of states and actions.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Pairs {
    /// States, one row per pair.
    pub obs: Vec<Vec<f64>>,
    /// Actions, one row per pair.
    pub actions: Vec<Vec<f64>>,
}

impl Pairs {
    /// Number of pairs.
    pub fn len(&self) -> usize {
        self.obs.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.obs.is_empty()
    }

    /// Checks that there are pairs of `obs_dim` states and `action_dim` actions.
    pub fn check(
        &self,
        what: &str,
        obs_dim: usize,
        action_dim: usize,
    ) -> Result<(), ImitationError> {
        if self.obs.len() != self.actions.len() || self.is_empty() {
            return Err(ImitationError::Mismatch(format!(
                "{what}: {} states and {} actions (need as many, at least one)",
                self.obs.len(),
                self.actions.len()
            )));
        }
        let bad = |rows: &[Vec<f64>], d: usize| rows.iter().position(|r| r.len() != d);
        if let Some(i) = bad(&self.obs, obs_dim) {
            return Err(ImitationError::Mismatch(format!(
                "{what}: state {i} has {} dimensions, the task's states {obs_dim}",
                self.obs[i].len()
            )));
        }
        if let Some(i) = bad(&self.actions, action_dim) {
            return Err(ImitationError::Mismatch(format!(
                "{what}: action {i} has {} dimensions, the task's actions {action_dim}",
                self.actions[i].len()
            )));
        }
        Ok(())
    }

    /// Rows [s, a] (unstandardised).
    pub fn joined(&self) -> Vec<Vec<f64>> {
        self.obs
            .iter()
            .zip(&self.actions)
            .map(|(s, a)| s.iter().chain(a).copied().collect())
            .collect()
    }

    /// Rows [s, a] standardised by `norm`.
    pub fn standardised(&self, norm: &ObsNormalizer) -> Vec<Vec<f64>> {
        self.joined().iter().map(|r| norm.apply(r)).collect()
    }
}

/// `rows` (each `[s, a]`) as `(obs [n, obs_dim], actions [n, action_dim])` tensors.
pub(crate) fn split_tensors(
    rows: &[Vec<f64>],
    obs_dim: usize,
    device: &Device,
) -> Result<(Tensor<2>, Tensor<2>), ImitationError> {
    let width = rows.first().map_or(obs_dim, Vec::len);
    let all = matrix(rows, width, device)?;
    Ok((
        all.clone().narrow(1, 0, obs_dim),
        all.narrow(1, obs_dim, width - obs_dim),
    ))
}
