//! The adversarial imitation loop (thesis Sec. 6.3–6.5): GAIL and the intention GAN. Each
//! iteration the generator — PPO on the tasks wrapped in [`LatentEnv`], rewarded by the
//! last update's [`GeneratorScorer`] — collects a batch; the recorded (s, a, i) update
//! the discriminator against the expert pairs (with the annealed instance noise) and, for
//! the intention GAN, the intention predictor; a new snapshot of both becomes the reward.
//! The discriminator's accuracies and the predictor's loss — Sec. 6.5's collapse
//! diagnostics — are reported every iteration. GAIL is the intention GAN with one
//! intention and no intention cost. The generator's optimiser is the thesis' TRPO or
//! closedloop-rl's PPO (`generator`, PPO by default: faster per environment step here).
//! The loop does not write files.

use crate::ImitationError;
use crate::batch::Pairs;
use crate::discriminator::{DiscriminatorStats, DiscriminatorTraining, GailDiscriminator};
use crate::intention::{IntentionTrainer, PredictorTraining};
use crate::latent::LatentSpec;
use crate::latent_env::{LatentEnv, PairReward, Recorded, Recorder, RewardSlot};
use crate::reward::GeneratorReward;
use crate::scorer::GeneratorScorer;
use closedloop_core::Env;
use closedloop_nets::{Backend, Latent};
use closedloop_rl::{OnPolicy, OnPolicyConfig};
use serde::{Deserialize, Serialize};
use std::sync::{Arc, Mutex, RwLock};

/// Settings of one run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct GanConfig {
    /// Generator iterations.
    pub iterations: usize,
    /// The latent (`None`: GAIL — one intention, no predictor, no intention cost).
    #[serde(with = "latent_text")]
    pub latent: Option<LatentSpec>,
    /// The discriminator's training.
    pub discriminator: DiscriminatorTraining,
    /// The predictor's training (intention GAN only).
    pub predictor: PredictorTraining,
    /// The generator's reward.
    pub reward: GeneratorReward,
    /// The generator's optimiser and its settings (its `agents` is set to the number of
    /// tasks).
    pub generator: OnPolicyConfig,
}

impl Default for GanConfig {
    fn default() -> Self {
        Self {
            iterations: 100,
            latent: None,
            discriminator: DiscriminatorTraining::default(),
            predictor: PredictorTraining::default(),
            reward: GeneratorReward::default(),
            generator: OnPolicyConfig::default(),
        }
    }
}

mod latent_text {
    use crate::latent::LatentSpec;
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(v: &Option<LatentSpec>, s: S) -> Result<S::Ok, S::Error> {
        match v {
            Some(l) => s.serialize_some(&l.to_string()),
            None => s.serialize_none(),
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<LatentSpec>, D::Error> {
        Option::<String>::deserialize(d)?
            .map(|t| t.parse().map_err(serde::de::Error::custom))
            .transpose()
    }
}

/// One iteration's measurements.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GanIteration {
    /// 0-based iteration.
    pub iteration: usize,
    /// Environment steps so far.
    pub env_steps: usize,
    /// Mean return of the generator's finished episodes under its reward.
    pub generator_return: f64,
    /// The generator step's mean KL.
    pub generator_kl: f64,
    /// The discriminator's update.
    pub discriminator: DiscriminatorStats,
    /// The predictor's negative log-likelihood after its update (intention GAN only).
    pub predictor_loss: Option<f64>,
    /// Wall time of the generator's collection (reward scoring included) and step (s).
    pub generator_seconds: f64,
    /// Wall time of the discriminator's and the predictor's updates and the new reward
    /// snapshot (s).
    pub judges_seconds: f64,
}

/// A run in progress: the generator, both judges and the envs sharing the reward slot.
pub struct GanRun<E: Env> {
    expert: Pairs,
    discriminator: GailDiscriminator,
    predictor: Option<IntentionTrainer>,
    reward: GeneratorReward,
    slot: RewardSlot,
    /// One recorder per env, drained in env order (so the judges' data, and with it the
    /// run, do not depend on how the collector's threads interleave).
    records: Vec<Recorder>,
    envs: Vec<LatentEnv<E>>,
    generator: OnPolicy,
    latent: LatentSpec,
    iteration: usize,
}

impl<E: Env + Send> GanRun<E> {
    /// A run on `tasks` (one per generator agent) against `expert`'s pairs (the tasks'
    /// states and actions, without intentions).
    pub fn new(tasks: Vec<E>, expert: &Pairs, config: &GanConfig) -> Result<Self, ImitationError> {
        let (obs_dim, action_dim) = task_dims(&tasks)?;
        let discriminator =
            GailDiscriminator::new(config.discriminator.clone(), expert, obs_dim, action_dim)?;
        Self::with_discriminator(tasks, expert, config, discriminator)
    }

    /// A run that starts from `discriminator` (e.g. one loaded by
    /// [`crate::discriminator_io::load_discriminator`]) instead of a fresh one; its input
    /// statistics are kept, and the predictor standardises with them too.
    pub fn with_discriminator(
        tasks: Vec<E>,
        expert: &Pairs,
        config: &GanConfig,
        discriminator: GailDiscriminator,
    ) -> Result<Self, ImitationError> {
        let (obs_dim, action_dim) = task_dims(&tasks)?;
        if discriminator.dims() != (obs_dim, action_dim) {
            let (o, a) = discriminator.dims();
            return Err(ImitationError::Mismatch(format!(
                "the discriminator judges {o}-dimensional states and {a}-dimensional actions, \
                 the task has {obs_dim} and {action_dim}"
            )));
        }
        expert.check("the expert pairs", obs_dim, action_dim)?;
        let latent = config.latent.unwrap_or(LatentSpec(Latent::Categorical(1)));
        let predictor = match config.latent {
            Some(l) => Some(IntentionTrainer::new(
                config.predictor.clone(),
                l,
                discriminator.normalizer().clone(),
                obs_dim,
                action_dim,
            )?),
            None => None,
        };
        let reward = GeneratorReward {
            lambda_intention: if config.latent.is_some() {
                config.reward.lambda_intention
            } else {
                0.0
            },
            ..config.reward
        };
        let slot: RewardSlot = Arc::new(RwLock::new(None));
        let records: Vec<Recorder> = tasks
            .iter()
            .map(|_| Arc::new(Mutex::new(Recorded::default())))
            .collect();
        let envs: Vec<LatentEnv<E>> = tasks
            .into_iter()
            .zip(&records)
            .map(|(t, r)| LatentEnv::new(t, latent, Arc::clone(&slot), Arc::clone(r)))
            .collect();
        let generator = OnPolicy::new(
            &config.generator.with_agents(envs.len()),
            obs_dim + latent.dim(),
            action_dim,
            Backend::Flex,
        )?;
        let run = Self {
            expert: expert.clone(),
            discriminator,
            predictor,
            reward,
            slot,
            records,
            envs,
            generator,
            latent,
            iteration: 0,
        };
        run.publish()?;
        Ok(run)
    }

    /// Makes the judges' current state the envs' reward.
    fn publish(&self) -> Result<(), ImitationError> {
        let scorer: Arc<dyn PairReward> = Arc::new(GeneratorScorer::snapshot(
            &self.discriminator,
            self.predictor.as_ref(),
            self.reward,
        ));
        *self
            .slot
            .write()
            .map_err(|_| ImitationError::Config("the reward slot is poisoned".into()))? =
            Some(scorer);
        Ok(())
    }

    /// One iteration: the generator's batch and step, the judges' updates on its pairs,
    /// the new reward.
    pub fn iteration(&mut self) -> Result<GanIteration, ImitationError> {
        let t0 = std::time::Instant::now();
        let stats = self.generator.iteration(&mut self.envs)?;
        let t1 = std::time::Instant::now();
        let mut generated = Recorded::default();
        for r in &self.records {
            let mut r = r
                .lock()
                .map_err(|_| ImitationError::Config("a recorder is poisoned".into()))?;
            let part = std::mem::take(&mut *r);
            generated.pairs.obs.extend(part.pairs.obs);
            generated.pairs.actions.extend(part.pairs.actions);
            generated.intentions.extend(part.intentions);
        }
        let d = self
            .discriminator
            .update(&self.expert, &generated.pairs, self.iteration)?;
        let predictor_loss = match self.predictor.as_mut() {
            Some(p) => Some(p.update(&generated.pairs, &generated.intentions)?),
            None => None,
        };
        self.publish()?;
        let point = GanIteration {
            iteration: self.iteration,
            env_steps: stats.env_steps,
            generator_return: stats.mean_return,
            generator_kl: stats.kl,
            discriminator: d,
            predictor_loss,
            generator_seconds: (t1 - t0).as_secs_f64(),
            judges_seconds: t1.elapsed().as_secs_f64(),
        };
        self.iteration += 1;
        Ok(point)
    }

    /// The run's exact state between two iterations (see [`crate::resume`]).
    pub fn snapshot(&self) -> Result<crate::resume::GanSnapshot, ImitationError> {
        Ok(crate::resume::GanSnapshot {
            iteration: self.iteration,
            generator: self.generator.snapshot()?,
            discriminator: self.discriminator.snapshot()?,
            predictor: self.predictor.as_ref().map(|p| p.snapshot()).transpose()?,
            envs: self.envs.iter().map(Env::get_state).collect(),
        })
    }

    /// Continues from `snap`, a snapshot of a run with the same settings, tasks and
    /// demonstrations.
    pub fn restore(&mut self, snap: &crate::resume::GanSnapshot) -> Result<(), ImitationError> {
        if snap.envs.len() != self.envs.len()
            || snap.predictor.is_some() != self.predictor.is_some()
        {
            return Err(ImitationError::Mismatch(format!(
                "the saved run has {} agents{}, this one {}{}",
                snap.envs.len(),
                if snap.predictor.is_some() {
                    " and an intention predictor"
                } else {
                    ""
                },
                self.envs.len(),
                if self.predictor.is_some() {
                    " and an intention predictor"
                } else {
                    ""
                },
            )));
        }
        self.generator.restore(&snap.generator)?;
        self.discriminator.restore(&snap.discriminator)?;
        if let (Some(p), Some(s)) = (self.predictor.as_mut(), &snap.predictor) {
            p.restore(s)?;
        }
        for (e, s) in self.envs.iter_mut().zip(&snap.envs) {
            e.set_state(s)
                .map_err(|e| ImitationError::Config(format!("restoring an env: {e}")))?;
        }
        self.iteration = snap.iteration;
        self.publish()
    }

    /// The discriminator (for checkpoints).
    pub fn discriminator(&self) -> &GailDiscriminator {
        &self.discriminator
    }

    /// The generator.
    pub fn generator(&self) -> &OnPolicy {
        &self.generator
    }

    /// What the generator sees and does: the task's observation with the intention
    /// appended (`intention:<j>`), and the task's actions.
    pub fn generator_spec(&self) -> &closedloop_core::EnvSpec {
        self.envs[0].spec()
    }

    /// The latent the generator is conditioned on (one category for GAIL).
    pub fn latent(&self) -> LatentSpec {
        self.latent
    }

    /// The generator, ending the run.
    pub fn into_generator(self) -> OnPolicy {
        self.generator
    }
}

/// The state and action widths of the first of `tasks` (there must be one).
fn task_dims<E: Env>(tasks: &[E]) -> Result<(usize, usize), ImitationError> {
    let first = tasks
        .first()
        .ok_or_else(|| ImitationError::Config("no task to train the generator on".into()))?;
    Ok((first.spec().observation.dim(), first.spec().action.dim()))
}

/// Runs `config.iterations` iterations of a [`GanRun`]; returns the generator and the
/// per-iteration log.
pub fn train_gan<E: Env + Send>(
    tasks: Vec<E>,
    expert: &Pairs,
    config: &GanConfig,
    progress: &mut dyn FnMut(&GanIteration),
) -> Result<(OnPolicy, Vec<GanIteration>), ImitationError> {
    let mut run = GanRun::new(tasks, expert, config)?;
    let mut log = Vec::with_capacity(config.iterations);
    for _ in 0..config.iterations {
        let point = run.iteration()?;
        progress(&point);
        log.push(point);
    }
    Ok((run.into_generator(), log))
}
