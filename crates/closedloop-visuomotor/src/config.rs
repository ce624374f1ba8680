//! The one typed configuration of a visuomotor PI-GPS run (thesis Sec. 2.5.3); its defaults
//! and the two task presets live here only.

use crate::policy::HeadTrainConfig;
use closedloop_traj::Noise;
use serde::{Deserialize, Serialize};

/// What follows the initialisation iterations.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum AfterInit {
    /// Global policy sampling (Algorithm 1): new random instances every iteration.
    Global,
    /// More local sampling on the demonstrated instances (the thesis' comparison).
    Local,
}

/// A visuomotor PI-GPS run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct GpsVisionConfig {
    /// Camera the policy sees through.
    pub camera: String,
    /// Demonstrated instances (= instances per global iteration).
    pub demos: usize,
    /// Local-sampling (MDGPS with PI2) iterations on the demonstrated instances that
    /// initialise the global policy (the thesis: 2).
    pub init_iterations: usize,
    /// What the remaining iterations do.
    pub after_init: AfterInit,
    /// Iterations after the initialisation (door: 5, pick-and-place: 20).
    pub iterations_after_init: usize,
    /// Rollouts per instance per iteration (the thesis: 10).
    pub samples: usize,
    /// Initial exploration noise of the arm torques as an angular acceleration (rad/s²):
    /// each joint's torque noise is its inertia times this, so light wrist joints are not
    /// shaken harder than the shoulder ([`crate::demos::exploration_variance`]). Default 2:
    /// with smoothed noise, 1 left the door's full-state probe at 23 % of the test poses
    /// (3 seeds) against 30 % with 2 and the rest of the defaults below.
    pub arm_accel_std: f64,
    /// How the rollouts' noise is drawn: the reference implementation's smoothed noise
    /// (σ = 2 steps, renormalised) by default; white noise left the door's full-state
    /// probe at 11 % of the test poses and 13 % of the demonstrated instances (3 seeds),
    /// smoothed 23 % / 40 % (`docs/results/visuomotor.md`, issue-33 table).
    pub noise: Noise,
    /// Earlier policy fits replayed in every head fit (the thesis' "experience replay"
    /// future work, Sec. 2.5.3; `closedloop_traj::ReplayBuffer`): with 6, 2 rad/s² noise and
    /// the 0.5-nat step, the probe's policy solved 87 % of the demonstrated instances at
    /// the end instead of 40 % (3 seeds), so the fresh instances no longer push the old
    /// ones out; 0 fits on the current iteration only.
    pub policy_replay: usize,
    /// Initial exploration variance of the gripper command.
    pub gripper_variance: f64,
    /// Factor on Σ_π when global sampling starts (the thesis raises the control noise so
    /// that a random instance's handle is touched in ≥ 10 % of the rollouts).
    pub global_noise_scale: f64,
    /// Adam step size of the head during initialisation (the thesis: 5e-3).
    pub lr_init: f64,
    /// Step size during global sampling (door 1e-3, pick-and-place 1e-4).
    pub lr_global: f64,
    /// Head training (epochs, batch); its learning rate is set from the two above.
    pub head: HeadTrainConfig,
    /// PI2's KL bound per step (nats). 0.5: the reference's default of 1 ended the door
    /// probe (with the noise and replay above) at 23 % of the test poses, 0.5 at 43 %
    /// (3 seeds each).
    pub kl_step: f64,
    /// Weight of MDGPS-PI2's −log π(u|x) cost term during initialisation.
    pub policy_cost_weight: f64,
    /// Curriculum for global sampling: the instances start this fraction of the way from
    /// the demonstrated poses to fresh random ones and reach 1 at the last iteration (the
    /// thesis widened the pick-and-place area this way); `None` samples the whole area.
    pub curriculum_start: Option<f64>,
    /// Random test instances the global policy is evaluated on (the thesis: 30).
    pub test_instances: usize,
    /// Evaluate after every n-th iteration (and after the last).
    pub eval_every: usize,
    /// Root seed (demonstration instances, sampling noise, head initialisation).
    pub seed: u64,
}

impl Default for GpsVisionConfig {
    fn default() -> Self {
        Self {
            camera: "shoulder".into(),
            demos: 5,
            init_iterations: 2,
            after_init: AfterInit::Global,
            iterations_after_init: 5,
            samples: 10,
            arm_accel_std: 2.0,
            noise: Noise::REFERENCE,
            policy_replay: 6,
            gripper_variance: 1e-4,
            global_noise_scale: 2.0,
            lr_init: 5e-3,
            lr_global: 1e-3,
            head: HeadTrainConfig::default(),
            kl_step: 0.5,
            policy_cost_weight: 0.01,
            curriculum_start: None,
            test_instances: 30,
            eval_every: 1,
            seed: 0,
        }
    }
}

impl GpsVisionConfig {
    /// The thesis' settings for a task: `arm7_door_v1` (2 + 5 iterations, lr 5e-3 → 1e-3)
    /// or `arm7_pickplace_v1` (2 + 20 iterations, lr 5e-3 → 1e-4, widening curriculum, and
    /// half the door's initial arm noise).
    pub fn for_task(scene: &str) -> Self {
        match scene {
            // 1 rad/s²: with smoothed noise, 2 left the demonstrations' controllers
            // placing the bottle in 32-40 % of their rollouts and the full-state probe's
            // policy at 0-17 % of the test poses; 1 keeps 82-86 % and 17-33 % (issue 33).
            "arm7_pickplace_v1" => Self {
                arm_accel_std: 1.0,
                iterations_after_init: 20,
                lr_global: 1e-4,
                curriculum_start: Some(0.25),
                ..Self::default()
            },
            _ => Self::default(),
        }
    }

    /// Total iterations.
    pub fn iterations(&self) -> usize {
        self.init_iterations + self.iterations_after_init
    }

    /// Checks values a run cannot work with.
    pub fn validate(&self) -> Result<(), crate::VisuomotorError> {
        let bad = |m: &str| Err(crate::VisuomotorError::Config(m.into()));
        if self.demos == 0 || self.samples < 2 {
            return bad("at least one demonstration and two samples per instance are needed");
        }
        if self.init_iterations == 0 {
            return bad("the global policy needs at least one initialisation iteration");
        }
        if !(self.arm_accel_std > 0.0
            && self.gripper_variance > 0.0
            && self.global_noise_scale > 0.0)
        {
            return bad("variances and the noise scale must be positive");
        }
        if !(self.lr_init > 0.0 && self.lr_global > 0.0 && self.kl_step > 0.0) {
            return bad("learning rates and the KL step must be positive");
        }
        if let Some(c) = self.curriculum_start
            && !(0.0..=1.0).contains(&c)
        {
            return bad("curriculum_start must be in [0, 1]");
        }
        Ok(())
    }
}
