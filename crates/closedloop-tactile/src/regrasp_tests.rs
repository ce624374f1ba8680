use super::*;
use closedloop_core::seed::{Rng, standard_normal};

/// A toy world: a grasp is off by e ∈ R⁶ from a good one (std 0.2 per dimension); the
/// features are 2 e₁…₅ (yaw is unobserved); only e₁, e₂ matter, as a box's grasp depends
/// mostly on a few directions: the predictor calls ‖e₁,₂‖ < 0.25 stable and the shake keeps
/// ‖e₁,₂‖ < 0.18. A regrasp moves e by the adjustment, so the best map has −1/2 on the
/// first two diagonal entries.
struct Toy {
    rng: Rng,
    e: [f64; 6],
    grasps: usize,
}

impl Toy {
    fn grasp(&self) -> Grasp {
        Grasp {
            features: self.e[..5].iter().map(|v| 2.0 * v).collect(),
            predicted_stable: self.error() < 0.25,
        }
    }
    fn error(&self) -> f64 {
        self.e[..2].iter().map(|v| v * v).sum::<f64>().sqrt()
    }
}

impl GraspWorld for Toy {
    fn random_grasp(&mut self) -> Result<Grasp, TactileError> {
        self.grasps += 1;
        for v in &mut self.e {
            *v = 0.2 * standard_normal(&mut self.rng);
        }
        Ok(self.grasp())
    }
    fn regrasp(&mut self, a: &[f64; ADJUSTMENT_DIMS]) -> Result<Grasp, TactileError> {
        for (v, d) in self.e.iter_mut().zip(a) {
            *v += d;
        }
        Ok(self.grasp())
    }
    fn shake(&mut self) -> Result<bool, TactileError> {
        Ok(self.error() < 0.18)
    }
}

fn toy(seed: u64) -> Toy {
    Toy {
        rng: rng_from_seed(seed),
        e: [0.0; 6],
        grasps: 0,
    }
}

/// REPS learns to correct failed grasps: the mean regrasp reward climbs from 0.1 to 0.75
/// (seed 3) and the learned map points against the error (diagonal ≈ −0.4).
#[test]
fn reps_learns_a_correcting_linear_map() {
    let cfg = RegraspConfig {
        updates: 15,
        // 0.15 per weight on its 5 features.
        adjustment_std: [0.15 * 5f64.sqrt(); ADJUSTMENT_DIMS],
        seed: 3,
        ..RegraspConfig::default()
    };
    let mut world = toy(1);
    let run = learn_regrasp(&mut world, &cfg).expect("learning");
    let (first, last) = (run.mean_reward[0], *run.mean_reward.last().expect("curve"));
    assert_eq!(run.mean_reward.len(), 16);
    assert!(first < 0.35, "first batch {first}");
    assert!(
        last > 0.7,
        "last batch {last} (curve {:?})",
        run.mean_reward
    );
    let policy = run.policy(5).expect("policy");
    for k in 0..2 {
        let diagonal = policy.weights[k * 5 + k];
        assert!(diagonal < -0.2, "w[{k}][{k}] = {diagonal}");
    }
}

#[test]
fn the_map_and_the_settings_are_checked() {
    assert!(LinearRegrasp::from_theta(&[0.0; 29], 5).is_err());
    let p = LinearRegrasp::from_theta(&(0..12).map(f64::from).collect::<Vec<_>>(), 2).expect("map");
    assert_eq!(
        p.adjust(&[1.0, 1.0]).expect("adjust"),
        [1.0, 5.0, 9.0, 13.0, 17.0, 21.0]
    );
    assert!(p.adjust(&[1.0]).is_err());
    let bad = RegraspConfig {
        samples_per_update: 1,
        ..RegraspConfig::default()
    };
    assert!(learn_regrasp(&mut toy(2), &bad).is_err());
    assert_eq!(
        [Outcome::PredictedFail, Outcome::Dropped, Outcome::Held].map(Outcome::reward),
        [0.0, 0.5, 1.0]
    );
}
