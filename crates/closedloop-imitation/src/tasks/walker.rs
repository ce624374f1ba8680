//! The Walker-2D of thesis Sec. 6.6 (Fig. 6.1 left, Fig. 6.5): `walker2d_v1`'s planar
//! biped (17 observations, 6 torques, 1000 steps of 8 ms, ended by a fall) with three
//! skills — 0 run forward, 1 run backward, 2 jump — whose rewards follow Gym's Walker2d:
//!
//! - run forward: v_x + b − c‖u‖², run backward: −v_x + b − c‖u‖²,
//! - jump: b + w_h · max(0, Δz) − w_x |v_x| − c‖u‖²,
//!
//! with v_x the torso's forward speed over the step (m/s), Δz its height above the
//! standing pose (m), the alive bonus b = 1, c = 10⁻³ and w_h = 10, w_x = 1 (so hopping in
//! place pays and drifting does not). Without a skill the reward is 0 (the generator's
//! comes from the discriminator). An episode *achieved* a skill by what it did as a whole:
//! at least `min_steps` steps upright, then a mean speed beyond ±`run_speed` (forward /
//! backward), or else a torso lift above `jump_height` at some step (jump). It trains
//! nothing; the thesis does not give its rewards, these are ours.

use super::SkillTask;
use crate::ImitationError;
use closedloop_core::{CoreError, Env, EnvSpec, EnvState, Step};
use closedloop_sim::task::WALKER_TORSO_REST_M;
use closedloop_sim::{MujocoEnv, Scene, TaskKind};
use serde::{Deserialize, Serialize};

/// The walker's skills, in index order.
pub const WALKER_SKILLS: [&str; 3] = ["run forward", "run backward", "jump"];

/// Settings of [`Walker`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct WalkerConfig {
    /// The skill whose reward the env gives (None: reward 0).
    pub skill: Option<usize>,
    /// Reward per step for staying upright.
    pub alive_bonus: f64,
    /// Weight of the torque penalty.
    pub torque_weight: f64,
    /// Jump reward per metre of torso above the standing pose.
    pub height_weight: f64,
    /// Jump penalty per m/s of forward or backward speed.
    pub drift_weight: f64,
    /// Mean speed (m/s) beyond which an episode ran.
    pub run_speed: f64,
    /// Torso lift (m) above which an episode that did not run jumped.
    pub jump_height: f64,
    /// Steps an episode must stay upright to achieve anything.
    pub min_steps: usize,
}

impl Default for WalkerConfig {
    fn default() -> Self {
        Self {
            skill: None,
            alive_bonus: 1.0,
            torque_weight: 1e-3,
            height_weight: 10.0,
            drift_weight: 1.0,
            run_speed: 0.5,
            jump_height: 0.1,
            min_steps: 300,
        }
    }
}

/// What the last step and the episode so far did.
#[derive(Debug, Clone, Copy, Default)]
struct Motion {
    /// Forward speed over the last step (m/s).
    vx: f64,
    /// Torso height above the standing pose after it (m).
    lift: f64,
    /// Forward position at the reset (m).
    x0: f64,
    /// Forward position now (m).
    x: f64,
    /// Steps taken.
    steps: usize,
    /// Highest lift so far (m).
    peak: f64,
}

/// `walker2d_v1` with its three skills.
pub struct Walker {
    env: MujocoEnv,
    config: WalkerConfig,
    motion: Motion,
}

impl Walker {
    /// The task on `scene` (a walker2d_v1-compatible MJCF).
    pub fn new(scene: &Scene, config: WalkerConfig) -> Result<Self, ImitationError> {
        if let Some(j) = config.skill.filter(|j| *j >= WALKER_SKILLS.len()) {
            return Err(ImitationError::Config(format!(
                "skill {j} of the walker, whose skills are 0 {}, 1 {}, 2 {}",
                WALKER_SKILLS[0], WALKER_SKILLS[1], WALKER_SKILLS[2]
            )));
        }
        let env = MujocoEnv::with_task(scene, TaskKind::Walker2d, &[])
            .map_err(|e| ImitationError::Config(e.to_string()))?;
        Ok(Self {
            env,
            config,
            motion: Motion::default(),
        })
    }

    fn x(&self) -> f64 {
        self.env.data().qpos()[0]
    }

    fn lift(&self) -> f64 {
        self.env.data().qpos()[1]
    }

    /// Skill `j`'s reward for the last step, which applied `action`.
    fn skill_reward(&self, j: usize, action: &[f64]) -> f64 {
        let c = &self.config;
        let u2: f64 = action.iter().map(|u| u.clamp(-1.0, 1.0).powi(2)).sum();
        let m = self.motion;
        let task = match j {
            0 => m.vx,
            1 => -m.vx,
            _ => c.height_weight * m.lift.max(0.0) - c.drift_weight * m.vx.abs(),
        };
        task + c.alive_bonus - c.torque_weight * u2
    }

    /// The episode's mean forward speed so far (m/s).
    pub fn mean_speed(&self) -> f64 {
        let m = self.motion;
        (m.x - m.x0) / (m.steps.max(1) as f64 * self.env.spec().dt_s)
    }

    /// The episode's highest torso lift above the standing pose so far (m).
    pub fn peak_lift(&self) -> f64 {
        self.motion.peak
    }
}

impl Env for Walker {
    fn spec(&self) -> &EnvSpec {
        self.env.spec()
    }
    fn reset(&mut self, seed: u64) -> Result<Vec<f64>, CoreError> {
        let obs = self.env.reset(seed)?;
        let x = self.x();
        self.motion = Motion {
            x0: x,
            x,
            lift: self.lift(),
            ..Motion::default()
        };
        Ok(obs)
    }
    fn step(&mut self, action: &[f64]) -> Result<Step, CoreError> {
        let before = self.x();
        let mut step = self.env.step(action)?;
        let (x, lift) = (self.x(), self.lift());
        let m = &mut self.motion;
        m.vx = (x - before) / self.env.spec().dt_s;
        m.x = x;
        m.lift = lift;
        m.steps += 1;
        m.peak = m.peak.max(lift);
        let reward = self
            .config
            .skill
            .map_or(0.0, |j| self.skill_reward(j, action));
        step.reward = reward;
        step.info.reward_terms = vec![("skill".into(), reward)];
        step.info.success = false;
        Ok(step)
    }
    /// The simulator's state with the episode's motion statistics appended.
    fn get_state(&self) -> EnvState {
        let m = self.motion;
        let extra = [m.vx, m.lift, m.x0, m.x, m.steps as f64, m.peak];
        self.env.get_state().with_extra(&extra)
    }
    /// Restores the simulator state and the episode's statistics (start, peak).
    fn set_state(&mut self, state: &EnvState) -> Result<(), CoreError> {
        let (inner, m) = state.split_extra(6)?;
        self.env.set_state(&inner)?;
        self.motion = Motion {
            vx: m[0],
            lift: m[1],
            x0: m[2],
            x: m[3],
            steps: m[4] as usize,
            peak: m[5],
        };
        Ok(())
    }
    fn observe(&self) -> Vec<f64> {
        self.env.observe()
    }
}

impl SkillTask for Walker {
    fn skills(&self) -> usize {
        WALKER_SKILLS.len()
    }
    fn skill_rewards(&self, action: &[f64]) -> Vec<f64> {
        (0..WALKER_SKILLS.len())
            .map(|j| self.skill_reward(j, action))
            .collect()
    }
    fn achieved(&self) -> Option<usize> {
        let c = &self.config;
        if self.motion.steps < c.min_steps {
            return None;
        }
        let v = self.mean_speed();
        if v > c.run_speed {
            Some(0)
        } else if v < -c.run_speed {
            Some(1)
        } else if self.motion.peak > c.jump_height {
            Some(2)
        } else {
            None
        }
    }
    /// The torso centre's forward position and height (m).
    fn point(&self) -> Vec<f64> {
        vec![self.x(), WALKER_TORSO_REST_M + self.lift()]
    }
}

#[cfg(test)]
#[path = "walker_tests.rs"]
mod tests;
