//! Running observation normalisation (mean and variance over every observation seen in
//! training, merged batch-wise with Chan et al.'s parallel update), as PPO/TRPO on MuJoCo
//! need. Normalised values are clipped to ±`clip`.

use serde::{Deserialize, Serialize};

/// Running mean / variance per observation dimension.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ObsNormalizer {
    /// Mean per dimension.
    pub mean: Vec<f64>,
    /// Variance per dimension.
    pub var: Vec<f64>,
    /// Number of observations merged (fractional start avoids a zero-count division).
    pub count: f64,
    /// Clip of the normalised values.
    pub clip: f64,
}

impl ObsNormalizer {
    /// An identity normaliser for `dim`-dimensional observations.
    pub fn new(dim: usize) -> Self {
        Self {
            mean: vec![0.0; dim],
            var: vec![1.0; dim],
            count: 1e-4,
            clip: 10.0,
        }
    }

    /// Merges a batch of observations into the running statistics.
    pub fn update(&mut self, batch: &[Vec<f64>]) {
        if batch.is_empty() {
            return;
        }
        let n = batch.len() as f64;
        for d in 0..self.mean.len() {
            let m = batch.iter().map(|o| o[d]).sum::<f64>() / n;
            let v = batch.iter().map(|o| (o[d] - m).powi(2)).sum::<f64>() / n;
            let delta = m - self.mean[d];
            let total = self.count + n;
            let m2 = self.var[d] * self.count + v * n + delta * delta * self.count * n / total;
            self.mean[d] += delta * n / total;
            self.var[d] = m2 / total;
        }
        self.count += n;
    }

    /// The normalised, clipped observation.
    pub fn apply(&self, obs: &[f64]) -> Vec<f64> {
        obs.iter()
            .zip(self.mean.iter().zip(&self.var))
            .map(|(o, (m, v))| ((o - m) / (v + 1e-8).sqrt()).clamp(-self.clip, self.clip))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn batched_updates_equal_the_statistics_of_all_data() {
        let data: Vec<Vec<f64>> = (0..50).map(|i| vec![i as f64, (i * i) as f64]).collect();
        let mut n = ObsNormalizer::new(2);
        n.count = 0.0;
        n.var = vec![0.0; 2];
        for chunk in data.chunks(7) {
            n.update(chunk);
        }
        let mean0 = 24.5;
        let var0 = data.iter().map(|o| (o[0] - mean0).powi(2)).sum::<f64>() / 50.0;
        assert!((n.mean[0] - mean0).abs() < 1e-9);
        assert!((n.var[0] - var0).abs() < 1e-9);
    }
}
