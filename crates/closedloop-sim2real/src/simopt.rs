//! The SimOpt loop (thesis Alg. 3, Sec. 7.3.2–7.3.3): train a policy with PPO on the scene
//! randomised by p_i (warm-started from the previous iteration's policy, Sec. 7.4.3), roll
//! it out in the held-out reality, then run several REPS updates of p from those same real
//! rollouts — each one samples ξ ~ p, simulates the policy for every ξ from every real
//! episode's start (closed loop by default, or replaying the real actions), scores each ξ
//! by the mean Eq. 7.4 discrepancy over the real episodes, and moves p within the KL bound.
//!
//! Not here: files and progress bars (the CLI), the choice of parameters (the caller's
//! [`ParamSpace`]).

use crate::Sim2RealError;
use crate::discrepancy::{DiscrepancyConfig, discrepancy};
use crate::distribution::ParamDistribution;
use crate::params::ParamSpace;
use crate::policy::{BatchPolicy, MeanPolicy};
use crate::randomized::{Randomization, train_randomized};
use crate::reality::Reality;
use crate::record::{Event, IterationRecord, UpdateRecord};
use crate::rollout::{Episode, RolloutMode, simulate};
use closedloop_core::rng_from_seed;
use closedloop_rl::{IterationStats, PpoConfig};
use closedloop_sim::{Override, Scene};
use closedloop_traj::reps::RepsConfig;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// Settings of the loop (Table A.3 for the update; CPU-sized counts by default).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SimOptConfig {
    /// SimOpt iterations (RL, real rollouts, updates).
    pub iterations: usize,
    /// PPO iterations in the first SimOpt iteration (thesis: 200).
    pub rl_iterations_first: usize,
    /// PPO iterations when warm-started (thesis: 10).
    pub rl_iterations_warm: usize,
    /// Real rollouts per SimOpt iteration (thesis: 3).
    pub real_episodes: usize,
    /// REPS updates per SimOpt iteration from the same real rollouts (thesis: 20 drawer, 3 peg).
    pub updates_per_iteration: usize,
    /// Parameter samples per update (thesis: 9600).
    pub samples_per_update: usize,
    /// REPS: KL bound 1.0, minimum temperature 0.001 (Table A.3).
    pub reps: RepsConfig,
    /// Eq. 7.4 settings.
    pub discrepancy: DiscrepancyConfig,
    /// Observation names the discrepancy sees, with their importance weights W.
    pub observed: Vec<(String, f64)>,
    /// Closed-loop policy rollouts or open-loop replay of the real actions.
    pub mode: RolloutMode,
    /// PPO settings.
    pub ppo: PpoConfig,
    /// Seed of parameter draws and real-rollout starts.
    pub seed: u64,
}

impl Default for SimOptConfig {
    fn default() -> Self {
        Self {
            iterations: 3,
            rl_iterations_first: 100,
            rl_iterations_warm: 20,
            real_episodes: 3,
            updates_per_iteration: 20,
            samples_per_update: 200,
            reps: RepsConfig {
                kl_bound: 1.0,
                min_temperature: 1e-3,
                min_variance: 1e-10,
                prior_samples: 0.0,
            },
            discrepancy: DiscrepancyConfig::default(),
            observed: Vec::new(),
            mode: RolloutMode::ClosedLoop,
            ppo: PpoConfig::default(),
            seed: 0,
        }
    }
}

/// What [`SimOpt::train`] reports.
#[derive(Debug, Clone)]
pub struct TrainOutcome {
    /// The last PPO iteration's statistics (None for zero iterations).
    pub last: Option<IterationStats>,
    /// Parameter draws that had to be redrawn at reset.
    pub redraws: usize,
    /// Training episodes cut short because their draw diverged.
    pub diverged: usize,
}

/// What one iteration observed and fitted after training.
struct Observed {
    real: Vec<Episode>,
    updates: Vec<UpdateRecord>,
    sim_at_mean: Vec<Episode>,
}

/// The SimOpt state: scene, parameters, distribution and the policy being trained.
pub struct SimOpt {
    config: SimOptConfig,
    /// Scene, parameter space, fixed overrides and the current distribution p_i.
    world: Randomization,
    policy: Option<MeanPolicy>,
    iteration: usize,
}

impl SimOpt {
    /// A loop starting from `initial` over `space` on `scene` (with `fixed` overrides).
    pub fn new(
        config: SimOptConfig,
        scene: Scene,
        space: ParamSpace,
        fixed: Vec<Override>,
        mut initial: ParamDistribution,
    ) -> Result<Self, Sim2RealError> {
        initial.validate(&space)?;
        if config.observed.is_empty() {
            return Err(Sim2RealError::Config(
                "SimOpt needs at least one observed dimension for the discrepancy".into(),
            ));
        }
        if config.real_episodes == 0 || config.samples_per_update < 2 {
            return Err(Sim2RealError::Config(
                "SimOpt needs ≥ 1 real episode and ≥ 2 samples per update".into(),
            ));
        }
        Ok(Self {
            config,
            world: Randomization {
                scene,
                space,
                distribution: initial,
                fixed,
            },
            policy: None,
            iteration: 0,
        })
    }

    /// The current distribution.
    pub fn distribution(&self) -> &ParamDistribution {
        &self.world.distribution
    }

    /// The parameter space.
    pub fn space(&self) -> &ParamSpace {
        &self.world.space
    }

    /// The current policy, once trained.
    pub fn policy(&mut self) -> Option<&mut MeanPolicy> {
        self.policy.as_mut()
    }

    /// Continues a run whose first `iteration` iterations are done, from their outcome:
    /// p_iteration (`distribution`) and the policy trained last. Every iteration's seeds
    /// derive from the config's seed and the iteration's index, so the run then goes on
    /// exactly as the uninterrupted one would.
    pub fn resume_at(
        &mut self,
        iteration: usize,
        distribution: ParamDistribution,
        policy: MeanPolicy,
    ) -> Result<(), Sim2RealError> {
        // Checked on a copy: the iteration itself adds (and records) any jitter.
        distribution.clone().validate(&self.world.space)?;
        self.world.distribution = distribution;
        self.policy = Some(policy);
        self.iteration = iteration;
        Ok(())
    }

    /// Takes the current policy out (the next iteration then trains from scratch).
    pub fn take_policy(&mut self) -> Option<MeanPolicy> {
        self.policy.take()
    }

    /// Trains PPO on the scene randomised by the current distribution for `iterations`
    /// iterations, warm-starting from the current policy if there is one.
    pub fn train(
        &mut self,
        iterations: usize,
        on_event: &mut dyn FnMut(Event<'_>),
    ) -> Result<TrainOutcome, Sim2RealError> {
        let source = Arc::new(self.world.clone());
        let mut cfg = self.config.ppo.clone();
        cfg.seed = cfg.seed.wrapping_add(1000 * self.iteration as u64);
        let trained = train_randomized(
            source,
            cfg,
            self.policy.as_ref(),
            iterations,
            &mut |index, stats| {
                on_event(Event::Rl {
                    index,
                    total: iterations,
                    stats,
                })
            },
        )?;
        self.policy = Some(trained.policy);
        Ok(TrainOutcome {
            last: trained.stats.last().cloned(),
            redraws: trained.redraws,
            diverged: trained.diverged,
        })
    }

    /// The observed names and weights, split.
    fn observed(&self) -> (Vec<String>, Vec<f64>) {
        self.config.observed.iter().cloned().unzip()
    }

    /// The simulated counterparts of `real` for every sample in `xi` (None where the
    /// simulation diverged): closed loop with `policy`, or replaying the real actions.
    pub fn rollouts_for(
        &self,
        xi: &[Vec<f64>],
        real: &[Episode],
        policy: &mut dyn BatchPolicy,
    ) -> Result<Vec<Option<Vec<Episode>>>, Sim2RealError> {
        let (names, _) = self.observed();
        let overrides: Vec<Vec<Override>> = xi
            .iter()
            .map(|x| self.world.overrides(x))
            .collect::<Result<_, _>>()?;
        let starts: Vec<_> = real.iter().map(|e| e.start.clone()).collect();
        let replays: Option<Vec<Vec<Vec<f64>>>> = (self.config.mode == RolloutMode::OpenLoop)
            .then(|| real.iter().map(|e| e.actions.clone()).collect());
        let max_steps = real.iter().map(|e| e.observations.len()).max().unwrap_or(1);
        let sims = simulate(
            &self.world.scene,
            &overrides,
            &starts,
            replays.as_deref(),
            &names,
            policy,
            max_steps,
        )?;
        Ok(sims)
    }

    /// Mean discrepancy, per parameter sample, of `policy`'s simulated rollouts (or, open
    /// loop, of the real actions replayed) against `real`; NaN for a sample whose
    /// simulation diverged.
    pub fn costs(
        &self,
        xi: &[Vec<f64>],
        real: &[Episode],
        policy: &mut dyn BatchPolicy,
    ) -> Result<Vec<f64>, Sim2RealError> {
        let (_, weights) = self.observed();
        let sims = self.rollouts_for(xi, real, policy)?;
        let cfg = &self.config.discrepancy;
        sims.par_iter()
            .map(|s| match s {
                None => Ok(f64::NAN),
                Some(eps) => {
                    let mut total = 0.0;
                    for (sim, re) in eps.iter().zip(real) {
                        total += discrepancy(&sim.observations, &re.observations, &weights, cfg)?;
                    }
                    Ok(total / real.len() as f64)
                }
            })
            .collect()
    }

    /// `updates_per_iteration` REPS updates of the distribution from the same `real`
    /// episodes (Alg. 3 lines 7–10, repeated as Sec. 7.4.4 does).
    pub fn fit(
        &mut self,
        real: &[Episode],
        policy: &mut dyn BatchPolicy,
        seed: u64,
        on_event: &mut dyn FnMut(Event<'_>),
    ) -> Result<Vec<UpdateRecord>, Sim2RealError> {
        let mut rng = rng_from_seed(seed ^ 0xa5a5);
        let mut updates = Vec::new();
        let total = self.config.updates_per_iteration;
        for index in 0..total {
            let xi = self.world.distribution.sample(
                &self.world.space,
                self.config.samples_per_update,
                &mut rng,
            );
            let costs = self.costs(&xi, real, policy)?;
            let info = self
                .world
                .distribution
                .reps_update(&xi, &costs, &self.config.reps)?;
            let ok: Vec<f64> = costs.iter().copied().filter(|c| c.is_finite()).collect();
            let record = UpdateRecord {
                mean_cost: ok.iter().sum::<f64>() / ok.len() as f64,
                min_cost: ok.iter().copied().fold(f64::INFINITY, f64::min),
                info,
                distribution: self.world.distribution.clone(),
            };
            on_event(Event::Update {
                index,
                total,
                record: &record,
            });
            updates.push(record);
        }
        Ok(updates)
    }

    /// One SimOpt iteration against `reality`.
    pub fn iteration(
        &mut self,
        reality: &mut dyn Reality,
        on_event: &mut dyn FnMut(Event<'_>),
    ) -> Result<IterationRecord, Sim2RealError> {
        let jitter = self.world.distribution.validate(&self.world.space)?;
        let trained_on = self.world.distribution.clone();
        let rl_iterations = if self.policy.is_none() {
            self.config.rl_iterations_first
        } else {
            self.config.rl_iterations_warm
        };
        let TrainOutcome {
            last,
            redraws,
            diverged,
        } = self.train(rl_iterations, on_event)?;
        let seed = self.config.seed.wrapping_add(7919 * self.iteration as u64);
        let mut policy = self
            .policy
            .take()
            .ok_or_else(|| Sim2RealError::Config("no policy after training".into()))?;
        let observed = self.observe_and_fit(reality, &mut policy, seed, on_event);
        self.policy = Some(policy);
        let Observed {
            real,
            updates,
            sim_at_mean,
        } = observed?;
        let known = |f: fn(&Episode) -> Option<f64>| -> Option<f64> {
            let v: Option<Vec<f64>> = real.iter().map(f).collect();
            v.map(|v| v.iter().sum::<f64>() / v.len().max(1) as f64)
        };
        let real_success = known(|e| e.success.map(f64::from));
        let real_return = known(|e| e.episode_return);
        let out = IterationRecord {
            iteration: self.iteration,
            trained_on,
            jitter,
            rl_iterations,
            sim_return: last.as_ref().map_or(f64::NAN, |s| s.mean_return),
            sim_success: last.as_ref().map_or(f64::NAN, |s| s.success_rate),
            real_success,
            real_return,
            updates,
            redraws,
            diverged,
            real,
            sim_at_mean,
        };
        self.iteration += 1;
        Ok(out)
    }

    /// Alg. 3 lines 6–10 with a trained `policy`: the real rollouts, the REPS updates from
    /// them, and the policy simulated at the updated mean from the same starts.
    fn observe_and_fit(
        &mut self,
        reality: &mut dyn Reality,
        policy: &mut MeanPolicy,
        seed: u64,
        on_event: &mut dyn FnMut(Event<'_>),
    ) -> Result<Observed, Sim2RealError> {
        let (names, _) = self.observed();
        let real = reality.rollouts(policy, &names, self.config.real_episodes, seed)?;
        let updates = self.fit(&real, policy, seed, on_event)?;
        let mean = self.world.space.clip(&self.world.distribution.mean);
        let at_mean = self.rollouts_for(&[mean], &real, policy)?;
        Ok(Observed {
            real,
            updates,
            sim_at_mean: at_mean.into_iter().next().flatten().unwrap_or_default(),
        })
    }
}
