//! What PPO and TRPO share: the actor-critic and its observation normaliser, the agents'
//! running episodes with their exploration-noise generators, the minibatch-order generator,
//! the counters, and the per-iteration collection and parameter check around their
//! different updates.

use crate::RlError;
use crate::agent::ActorCritic;
use crate::normalizer::ObsNormalizer;
use crate::rollout::{AgentState, Batch, collect, start_agents};
use burn::module::Module;
use burn::tensor::Device;
use closedloop_core::Env;
use closedloop_core::seed::{SeedSeq, rng_from_seed};
use closedloop_nets::device::seeded;
use closedloop_nets::{Activation, Backend, NamedTensors, named_tensors};
use rand_chacha::ChaCha8Rng;

use crate::resume::{LearnerState, Snapshot, param_ids, with_param_ids};

/// The nets' shape: hidden widths, nonlinearity, initial log standard deviation.
pub(crate) struct NetShape<'a> {
    pub hidden: &'a [usize],
    pub activation: Activation,
    pub init_log_std: f64,
}

/// The on-policy learner state both engines hold.
pub(crate) struct OnPolicy {
    /// The actor-critic on the training (autodiff) device.
    pub model: ActorCritic,
    /// Observation normaliser.
    pub normalizer: ObsNormalizer,
    agents: Vec<AgentState>,
    noise_rngs: Vec<ChaCha8Rng>,
    /// Order of minibatches.
    pub shuffle_rng: ChaCha8Rng,
    /// Training device.
    pub device: Device,
    /// Iterations completed.
    pub iteration: usize,
    /// Environment steps collected.
    pub env_steps: usize,
    seed: u64,
}

impl OnPolicy {
    /// Seeded nets and generators for `agents` agents.
    pub fn new(
        seed: u64,
        agents: usize,
        (obs_dim, action_dim): (usize, usize),
        shape: NetShape<'_>,
        backend: Backend,
    ) -> Result<Self, RlError> {
        let device = backend.train_device()?;
        let seeds = SeedSeq::new(seed);
        let model = seeded(&device, seeds.child(0), || {
            ActorCritic::new(
                obs_dim,
                action_dim,
                shape.hidden,
                shape.activation,
                shape.init_log_std,
                &device,
            )
        });
        Ok(Self {
            model,
            normalizer: ObsNormalizer::new(obs_dim),
            agents: Vec::new(),
            noise_rngs: (0..agents)
                .map(|i| rng_from_seed(seeds.child(100 + i as u64)))
                .collect(),
            shuffle_rng: rng_from_seed(seeds.child(1)),
            device,
            iteration: 0,
            env_steps: 0,
            seed,
        })
    }

    /// `steps` steps on every agent (one env each) with the current policy, advantages
    /// from GAE(`discount`); starts the agents' episodes on the first call.
    pub fn collect<E: Env + Send>(
        &mut self,
        envs: &mut [E],
        steps: usize,
        discount: (f64, f64),
    ) -> Result<Batch, RlError> {
        if envs.len() != self.noise_rngs.len() {
            return Err(RlError::Config(format!(
                "{} environments for {} agents",
                envs.len(),
                self.noise_rngs.len()
            )));
        }
        if self.agents.is_empty() {
            self.agents = start_agents(envs, self.seed)?;
        }
        let batch = collect(
            &self.model.valid(),
            &self.normalizer,
            envs,
            &mut self.agents,
            &mut self.noise_rngs,
            steps,
            self.seed,
            discount,
        )?;
        self.env_steps += batch.obs.len();
        Ok(batch)
    }

    /// Errors, naming the first non-finite parameter of `model`, at the current iteration.
    pub fn check_finite(&self, model: &ActorCritic) -> Result<(), RlError> {
        let tensors = named_tensors(&model.valid())?;
        match tensors
            .iter()
            .find_map(|(n, (_, v))| v.iter().any(|x| !x.is_finite()).then_some(n))
        {
            Some(name) => Err(RlError::NonFinite {
                what: format!("parameter {name}"),
                iteration: self.iteration,
            }),
            None => Ok(()),
        }
    }

    /// The actor-critic's parameters under PyTorch-style names.
    pub fn named_tensors(&self) -> Result<NamedTensors, RlError> {
        Ok(named_tensors(&self.model.valid())?)
    }

    /// The shared part of a resumable state (the engines add theirs).
    pub fn state(&self) -> LearnerState {
        LearnerState {
            iteration: self.iteration,
            env_steps: self.env_steps,
            normalizer: self.normalizer.clone(),
            agents: self.agents.clone(),
            noise_rngs: self.noise_rngs.clone(),
            shuffle_rng: self.shuffle_rng.clone(),
            param_ids: param_ids(&self.model),
            learning_rate: None,
            normalizer_frozen: false,
        }
    }

    /// Restores the shared part of `snap`: the nets' values and ids, the normaliser, the
    /// agents, the generators and the counters.
    pub fn restore(&mut self, snap: &Snapshot) -> Result<(), RlError> {
        let s = &snap.state;
        if s.noise_rngs.len() != self.noise_rngs.len() {
            return Err(RlError::Config(format!(
                "the saved state has {} agents, this learner {}",
                s.noise_rngs.len(),
                self.noise_rngs.len()
            )));
        }
        let model = closedloop_nets::load_named(self.model.clone(), &snap.tensors)?;
        self.model = with_param_ids(model, &s.param_ids)?;
        self.normalizer = s.normalizer.clone();
        self.agents = s.agents.clone();
        self.noise_rngs = s.noise_rngs.clone();
        self.shuffle_rng = s.shuffle_rng.clone();
        self.iteration = s.iteration;
        self.env_steps = s.env_steps;
        Ok(())
    }
}
