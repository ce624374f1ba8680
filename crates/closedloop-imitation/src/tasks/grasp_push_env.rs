//! The gripper-pusher as an [`Env`] (the action mapping onto torques and the gripper servo,
//! the skill reward and success) and as a [`SkillTask`] (every skill's reward, the start's
//! skill achieved, the table-plane points). See the parent module for the task itself.

use super::{GRASP_PUSH_SKILLS, GRIPPER_RANGE, GraspPush, TORQUES};
use crate::tasks::SkillTask;
use closedloop_core::seed::rng_from_seed;
use closedloop_core::{CoreError, Env, EnvSpec, EnvState, Outcome, Step};
use rand::RngExt;

impl Env for GraspPush {
    fn spec(&self) -> &EnvSpec {
        &self.spec
    }
    fn reset(&mut self, seed: u64) -> Result<Vec<f64>, CoreError> {
        self.env.reset(seed)?;
        self.started = self
            .config
            .start
            .unwrap_or_else(|| usize::from(rng_from_seed(seed ^ 0x57A7).random_bool(0.5)));
        self.place(seed, self.started == 0);
        self.obs = self.full(&self.env.observe());
        Ok(self.obs.clone())
    }
    fn step(&mut self, action: &[f64]) -> Result<Step, CoreError> {
        closedloop_core::env::validate_action(&self.spec.action, action)?;
        let mut ctrl: Vec<f64> = action
            .iter()
            .map(|u| self.config.torque_scale * u.clamp(-1.0, 1.0))
            .collect();
        ctrl[TORQUES] = 0.5 * GRIPPER_RANGE * (action[TORQUES].clamp(-1.0, 1.0) + 1.0);
        let mut step = self.env.step(&ctrl)?;
        self.obs = self.full(&step.obs);
        step.obs = self.obs.clone();
        let reward = self
            .config
            .skill
            .map_or(0.0, |j| self.skill_reward(j, action));
        step.reward = reward;
        step.info.reward_terms = vec![("skill".into(), reward)];
        step.info.success = self.config.skill.is_some_and(|j| self.achieves(j));
        if step.outcome == Outcome::Terminated {
            step.outcome = Outcome::Truncated;
        }
        Ok(step)
    }
    /// The simulator's state with the episode's start (which skill's) appended.
    fn get_state(&self) -> EnvState {
        self.env.get_state().with_extra(&[self.started as f64])
    }
    /// Restores the simulator state and the episode's start.
    fn set_state(&mut self, state: &EnvState) -> Result<(), CoreError> {
        let (inner, started) = state.split_extra(1)?;
        self.env.set_state(&inner)?;
        self.started = started[0] as usize;
        self.obs = self.full(&self.env.observe());
        Ok(())
    }
    fn observe(&self) -> Vec<f64> {
        self.obs.clone()
    }
}

impl GraspPush {
    /// Whether the current state achieves skill `j` (grasped; the block at the goal).
    pub fn achieves(&self, j: usize) -> bool {
        if j == 0 {
            self.grasped()
        } else {
            self.block_to_goal() < self.config.goal_radius
        }
    }
}

impl SkillTask for GraspPush {
    fn skills(&self) -> usize {
        GRASP_PUSH_SKILLS.len()
    }
    fn skill_rewards(&self, action: &[f64]) -> Vec<f64> {
        (0..GRASP_PUSH_SKILLS.len())
            .map(|j| self.skill_reward(j, action))
            .collect()
    }
    /// The episode's start's skill if its state achieves it.
    fn achieved(&self) -> Option<usize> {
        Some(self.started).filter(|&j| self.achieves(j))
    }
    /// The grip site's and the block's positions in the table plane (m).
    fn point(&self) -> Vec<f64> {
        let (g, b) = (
            self.data().site_xpos()[self.ids.grip],
            self.data().xpos()[self.ids.block],
        );
        vec![g[0], g[1], b[0], b[1]]
    }
}
