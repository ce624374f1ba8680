//! Actions the visuomotor policy does not learn: the thesis' policy sends torques to the
//! seven arm joints (Sec. 2.5.1), nothing else. Actuators that the demonstration TVLGs only
//! replay open loop — here the gripper's position servo, which the demonstrations close
//! (and, for pick-and-place, open) at fixed steps — follow the demonstrations' time
//! schedule on every instance, training and test alike, like a robot program's timed
//! "close gripper". The policy still outputs those dimensions; [`crate::VisualEnv`]
//! overrides them with the schedule before stepping.
//!
//! Why: a time-less policy has to infer "close now" from images and arm state alone, and a
//! regression onto a ±1 step switches early wherever the states before and after the
//! switch look alike — measured on the door, it closed the gripper up to 8 cm short of the
//! handle on 3 of 5 demonstrated instances, while the same policy's arm torques with the
//! scheduled gripper opened the door on all 5.

use crate::VisuomotorError;
use crate::demos::{Demonstration, observed_joint};
use closedloop_core::Env;
use closedloop_sim::MujocoEnv;
use serde::{Deserialize, Serialize};

/// Fixed per-step values of some action dimensions.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ActionSchedule {
    /// Scheduled action indices.
    pub dims: Vec<usize>,
    /// Their names (`ctrl:<actuator>`), for the checkpoint.
    pub names: Vec<String>,
    /// `values[t][k]`: dimension `dims[k]` at step t (the last row holds past the end).
    pub values: Vec<Vec<f64>>,
}

impl ActionSchedule {
    /// The open-loop actuators of `env` (no torque motor on an observed joint) at the mean
    /// of the demonstrations' commands per step; empty if every actuator has feedback.
    pub fn from_demonstrations(
        demos: &[Demonstration],
        env: &MujocoEnv,
    ) -> Result<Self, VisuomotorError> {
        let spec = env.spec();
        let mut dims = Vec::new();
        for (i, a) in spec.action.names.iter().enumerate() {
            if observed_joint(env, a)?.is_none() {
                dims.push(i);
            }
        }
        let steps = demos.iter().map(|d| d.actions.len()).min().unwrap_or(0);
        if dims.is_empty() || steps == 0 {
            return Ok(Self::default());
        }
        let n = demos.len() as f64;
        let values = (0..steps)
            .map(|t| {
                dims.iter()
                    .map(|&i| demos.iter().map(|d| d.actions[t][i]).sum::<f64>() / n)
                    .collect()
            })
            .collect();
        Ok(Self {
            names: dims.iter().map(|&i| spec.action.names[i].clone()).collect(),
            dims,
            values,
        })
    }

    /// Whether nothing is scheduled.
    pub fn is_empty(&self) -> bool {
        self.dims.is_empty() || self.values.is_empty()
    }

    /// Overwrites the scheduled dimensions of `action` with their step-`t` values.
    pub fn apply(&self, t: usize, action: &mut [f64]) {
        let Some(row) = self.values.get(t).or(self.values.last()) else {
            return;
        };
        for (&i, &v) in self.dims.iter().zip(row) {
            if let Some(a) = action.get_mut(i) {
                *a = v;
            }
        }
    }
}
