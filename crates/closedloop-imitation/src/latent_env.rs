//! The generator's environment (thesis Sec. 6.4): a task whose observation carries the
//! episode's latent intention. At every reset an intention i ~ p(i) is drawn from the
//! reset seed (or a fixed one is used, for per-intention evaluation) and appended to the
//! observation, so that closedloop-rl's PPO / TRPO learn π(a | s, i) unchanged. Every
//! step's (s, a, i) is recorded for the discriminator and intention-predictor updates,
//! and the step's reward comes from a shared [`RewardSlot`] — the generator's reward of
//! the last update — or, while the slot is empty, from the task. It does not train
//! anything.

use crate::batch::Pairs;
use crate::latent::LatentSpec;
use closedloop_core::seed::rng_from_seed;
use closedloop_core::{BoxSpace, CoreError, Env, EnvSpec, EnvState, Step};
use std::sync::{Arc, Mutex, RwLock};

/// A reward of a state, an action and the intention they were taken under.
pub trait PairReward: Send + Sync {
    /// r(s, a, i).
    fn reward(&self, obs: &[f64], action: &[f64], intention: &[f64]) -> f64;
}

/// The reward every [`LatentEnv`] of a run reads (replaced after each update).
pub type RewardSlot = Arc<RwLock<Option<Arc<dyn PairReward>>>>;

/// The (s, a, i) triples the envs of a run recorded.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Recorded {
    /// States and actions.
    pub pairs: Pairs,
    /// The intention of each pair.
    pub intentions: Vec<Vec<f64>>,
}

/// Where the envs of a run record (drained by the trainer after each iteration).
pub type Recorder = Arc<Mutex<Recorded>>;

/// A task seen with a latent intention.
pub struct LatentEnv<E: Env> {
    inner: E,
    latent: LatentSpec,
    fixed: Option<Vec<f64>>,
    intention: Vec<f64>,
    state: Vec<f64>,
    spec: EnvSpec,
    reward: RewardSlot,
    record: Recorder,
}

impl<E: Env> LatentEnv<E> {
    /// `inner` with intentions of `latent`, rewarded from `reward`, recording into
    /// `record`.
    pub fn new(inner: E, latent: LatentSpec, reward: RewardSlot, record: Recorder) -> Self {
        let base = inner.spec().clone();
        let mut names = base.observation.names.clone();
        names.extend((0..latent.dim()).map(|k| format!("intention:{k}")));
        let spec = EnvSpec {
            name: format!("{}+intention", base.name),
            observation: BoxSpace::unbounded(names),
            ..base
        };
        Self {
            inner,
            intention: vec![0.0; latent.dim()],
            latent,
            fixed: None,
            state: Vec::new(),
            spec,
            reward,
            record,
        }
    }

    /// Every episode from now on uses `intention` (None: drawn per episode again).
    pub fn fix_intention(&mut self, intention: Option<Vec<f64>>) {
        self.fixed = intention;
    }

    /// The current episode's intention.
    pub fn intention(&self) -> &[f64] {
        &self.intention
    }

    /// The wrapped task.
    pub fn inner(&self) -> &E {
        &self.inner
    }

    fn full(&self, obs: &[f64]) -> Vec<f64> {
        obs.iter().chain(&self.intention).copied().collect()
    }
}

impl<E: Env> Env for LatentEnv<E> {
    fn spec(&self) -> &EnvSpec {
        &self.spec
    }
    fn reset(&mut self, seed: u64) -> Result<Vec<f64>, CoreError> {
        self.state = self.inner.reset(seed)?;
        self.intention = match &self.fixed {
            Some(i) => i.clone(),
            None => self.latent.sample(&mut rng_from_seed(seed ^ 0x0001_A7E7)),
        };
        Ok(self.full(&self.state))
    }
    /// The task's step; its reward is replaced by the slot's r(s, a, i) when the slot
    /// holds one (the task's own reward stays in `info.reward_terms` as `task`).
    fn step(&mut self, action: &[f64]) -> Result<Step, CoreError> {
        let before = std::mem::take(&mut self.state);
        let mut step = self.inner.step(action)?;
        let task_reward = step.reward;
        if let Some(r) = self
            .reward
            .read()
            .map_err(|_| CoreError::Simulator("the reward slot is poisoned".into()))?
            .as_ref()
        {
            step.reward = r.reward(&before, action, &self.intention);
            step.info.reward_terms = vec![("generator".into(), step.reward)];
        }
        step.info.reward_terms.push(("task".into(), task_reward));
        {
            let mut rec = self
                .record
                .lock()
                .map_err(|_| CoreError::Simulator("the recorder is poisoned".into()))?;
            rec.pairs.obs.push(before);
            rec.pairs.actions.push(action.to_vec());
            rec.intentions.push(self.intention.clone());
        }
        self.state = step.obs.clone();
        step.obs = self.full(&step.obs);
        Ok(step)
    }
    /// The task's state with the episode's intention appended.
    fn get_state(&self) -> EnvState {
        self.inner.get_state().with_extra(&self.intention)
    }
    fn set_state(&mut self, state: &EnvState) -> Result<(), CoreError> {
        let (inner, intention) = state.split_extra(self.latent.dim())?;
        self.inner.set_state(&inner)?;
        self.intention = intention.to_vec();
        self.state = self.inner.observe();
        Ok(())
    }
    fn observe(&self) -> Vec<f64> {
        self.full(&self.inner.observe())
    }
}
