//! One type for every multi-skill task, so the CLI and the experiments pick a task at run
//! time and keep one generic code path (the learners are generic over `Env`). It only
//! delegates.

use super::{GraspPush, MultiReacher, SkillTask, Walker};
use closedloop_core::{CoreError, Env, EnvSpec, EnvState, Step};

/// A reacher with k targets, the walker or the gripper-pusher.
pub enum ImitationTask {
    /// [`MultiReacher`].
    Reacher(MultiReacher),
    /// [`Walker`].
    Walker(Walker),
    /// [`GraspPush`].
    GraspPush(GraspPush),
}

macro_rules! each {
    ($self:expr, $t:ident => $e:expr) => {
        match $self {
            ImitationTask::Reacher($t) => $e,
            ImitationTask::Walker($t) => $e,
            ImitationTask::GraspPush($t) => $e,
        }
    };
}

impl Env for ImitationTask {
    fn spec(&self) -> &EnvSpec {
        each!(self, t => t.spec())
    }
    fn reset(&mut self, seed: u64) -> Result<Vec<f64>, CoreError> {
        each!(self, t => t.reset(seed))
    }
    fn step(&mut self, action: &[f64]) -> Result<Step, CoreError> {
        each!(self, t => t.step(action))
    }
    fn get_state(&self) -> EnvState {
        each!(self, t => t.get_state())
    }
    fn set_state(&mut self, state: &EnvState) -> Result<(), CoreError> {
        each!(self, t => t.set_state(state))
    }
    fn observe(&self) -> Vec<f64> {
        each!(self, t => t.observe())
    }
}

impl SkillTask for ImitationTask {
    fn skills(&self) -> usize {
        each!(self, t => t.skills())
    }
    fn skill_rewards(&self, action: &[f64]) -> Vec<f64> {
        each!(self, t => t.skill_rewards(action))
    }
    fn achieved(&self) -> Option<usize> {
        each!(self, t => t.achieved())
    }
    fn point(&self) -> Vec<f64> {
        each!(self, t => t.point())
    }
}
