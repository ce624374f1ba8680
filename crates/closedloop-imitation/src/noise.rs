//! Instance noise (thesis Sec. 6.5, after Sønderby et al. 2016): Gaussian noise added to
//! the discriminator's standardised inputs, expert and generator alike, so that the two
//! distributions overlap and the discriminator cannot become perfect and flatten the
//! generator's reward; annealed linearly as the generator improves. It does not choose
//! when to anneal from the training's progress (the schedule is fixed in iterations).

use closedloop_core::seed::{Rng, standard_normal};
use serde::{Deserialize, Serialize};

/// A linearly annealed noise level, in units of the inputs' standard deviation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct InstanceNoise {
    /// Standard deviation at iteration 0.
    pub initial_std: f64,
    /// Standard deviation from `anneal_iterations` on.
    pub final_std: f64,
    /// Iterations over which the level falls linearly (0: `final_std` throughout).
    pub anneal_iterations: usize,
}

impl Default for InstanceNoise {
    fn default() -> Self {
        Self {
            initial_std: 0.5,
            final_std: 0.0,
            anneal_iterations: 200,
        }
    }
}

impl InstanceNoise {
    /// No noise at all.
    pub const NONE: Self = Self {
        initial_std: 0.0,
        final_std: 0.0,
        anneal_iterations: 0,
    };

    /// The standard deviation at `iteration`.
    pub fn std(&self, iteration: usize) -> f64 {
        if iteration >= self.anneal_iterations {
            return self.final_std;
        }
        let f = iteration as f64 / self.anneal_iterations as f64;
        self.initial_std + f * (self.final_std - self.initial_std)
    }

    /// Adds N(0, std²) to every entry of `rows`.
    pub fn perturb(std: f64, rows: &mut [Vec<f64>], rng: &mut Rng) {
        if std <= 0.0 {
            return;
        }
        for v in rows.iter_mut().flatten() {
            *v += std * standard_normal(rng);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_level_falls_linearly_then_stays() {
        let n = InstanceNoise {
            initial_std: 1.0,
            final_std: 0.2,
            anneal_iterations: 10,
        };
        assert_eq!(n.std(0), 1.0);
        assert!((n.std(5) - 0.6).abs() < 1e-12);
        assert_eq!(n.std(10), 0.2);
        assert_eq!(n.std(1000), 0.2);
        assert_eq!(InstanceNoise::NONE.std(0), 0.0);
        let mut rows = vec![vec![0.0; 3]; 2000];
        InstanceNoise::perturb(0.5, &mut rows, &mut closedloop_core::seed::rng_from_seed(1));
        let var = rows.iter().flatten().map(|v| v * v).sum::<f64>() / 6000.0;
        assert!((var.sqrt() - 0.5).abs() < 0.03, "{}", var.sqrt());
    }
}
