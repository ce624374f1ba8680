//! The Table 4.1 evaluation (Sec. 4.5.2–4.5.3): random grasps of an object, each judged
//! by the stability predictor; a grasp predicted to fail is regrasped by a policy up to
//! `max_regrasps` times until one is predicted stable, which is then lifted and shaken.
//!
//! Per trial the same random pose is grasped twice (a trial is a function of its pose):
//! once shaken as it is — the "no regrasp" column, the success rate of random grasps —
//! and once through the predictor-and-regrasp chain. "Held within k regrasps" counts
//! trials whose chain ended held after at most k regrasps (k = 0: predicted stable at
//! once and held); a chain still predicted to fail after `max_regrasps` is a failure, as
//! is a grasp predicted stable but dropped.

use crate::TactileError;
use crate::general::GeneralPolicy;
use crate::hand::HandWorld;
use crate::regrasp::{ADJUSTMENT_DIMS, GraspWorld, LinearRegrasp};
use serde::Serialize;

/// Anything that maps a failed grasp's features to a grasp adjustment.
pub trait RegraspPolicy {
    /// The adjustment for features `phi`.
    fn adjust(&self, phi: &[f64]) -> Result<[f64; ADJUSTMENT_DIMS], TactileError>;
}

impl RegraspPolicy for LinearRegrasp {
    fn adjust(&self, phi: &[f64]) -> Result<[f64; ADJUSTMENT_DIMS], TactileError> {
        LinearRegrasp::adjust(self, phi)
    }
}

impl RegraspPolicy for GeneralPolicy {
    fn adjust(&self, phi: &[f64]) -> Result<[f64; ADJUSTMENT_DIMS], TactileError> {
        let v = self.act(phi)?;
        if v.len() != ADJUSTMENT_DIMS {
            return Err(TactileError::Shape(format!(
                "the general policy gives {} outputs, a grasp adjustment has {ADJUSTMENT_DIMS}",
                v.len()
            )));
        }
        Ok(std::array::from_fn(|k| v[k]))
    }
}

/// One object's row of Table 4.1.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RegraspEvaluation {
    /// Trials.
    pub trials: usize,
    /// Random grasps held through the shake without any regrasp.
    pub held_without_regrasp: usize,
    /// Trials whose first grasp the predictor judged stable.
    pub predicted_stable_first: usize,
    /// Entry k: trials held within k regrasps (k = 0 … max_regrasps).
    pub held_within: Vec<usize>,
    /// Regrasps made.
    pub regrasps: usize,
    /// Of the grasps the predictor judged, those it judged right (the ones shaken).
    pub predictor_right: usize,
    /// Grasps shaken after a stable prediction.
    pub predictor_judged: usize,
}

impl RegraspEvaluation {
    /// Success without regrasp.
    pub fn base_rate(&self) -> f64 {
        self.held_without_regrasp as f64 / self.trials.max(1) as f64
    }

    /// Success within k regrasps.
    pub fn rate_within(&self, k: usize) -> f64 {
        self.held_within.get(k).copied().unwrap_or(0) as f64 / self.trials.max(1) as f64
    }
}

/// Evaluates `policy` on `trials` random grasps of `world`'s object.
pub fn evaluate(
    world: &mut HandWorld<'_>,
    policy: &dyn RegraspPolicy,
    trials: usize,
    max_regrasps: usize,
    progress: &dyn Fn(usize, usize),
) -> Result<RegraspEvaluation, TactileError> {
    let mut ev = RegraspEvaluation {
        trials,
        held_without_regrasp: 0,
        predicted_stable_first: 0,
        held_within: vec![0; max_regrasps + 1],
        regrasps: 0,
        predictor_right: 0,
        predictor_judged: 0,
    };
    for i in 0..trials {
        let pose = world.next_pose();
        let first = world.grasp_at(pose)?;
        let held0 = world.shake()?;
        ev.held_without_regrasp += usize::from(held0);
        // The chain: the same grasp again (identical: a trial is a function of its pose).
        let mut grasp = if first.predicted_stable {
            first
        } else {
            world.grasp_at(pose)?
        };
        let mut ended = None;
        for r in 0..=max_regrasps {
            if r > 0 {
                grasp = world.regrasp(&policy.adjust(&grasp.features)?)?;
                ev.regrasps += 1;
            }
            if grasp.predicted_stable {
                let held = if r == 0 { held0 } else { world.shake()? };
                ev.predictor_judged += 1;
                ev.predictor_right += usize::from(held);
                ended = Some((r, held));
                break;
            }
        }
        if let Some((0, _)) = ended {
            ev.predicted_stable_first += 1;
        }
        if let Some((r, true)) = ended {
            for k in r..=max_regrasps {
                ev.held_within[k] += 1;
            }
        }
        progress(i + 1, trials);
    }
    Ok(ev)
}
