//! A visuomotor PI-GPS run (thesis Sec. 2.4–2.5.3, Algorithm 1): the local controllers
//! start from the demonstrations; `init_iterations` of MDGPS with PI2 on the demonstrated
//! instances train the visuomotor head; then either global policy sampling (new random
//! instances every iteration, the noisy global policy samples, one PI2 step per instance,
//! regression of the head onto the improved actions; lower learning rate, raised noise,
//! optional widening curriculum) or more local sampling, for comparison. After iterations
//! (every `eval_every`) the noise-free global policy is tested on random instances.
//! The policy learns the arm torques; the gripper follows the demonstrations' time schedule
//! on every rollout ([`ActionSchedule`], applied by the envs).
//!
//! The whole run serialises (trainer, policy, history), so the caller can save it after
//! every iteration and resume a killed run. Files and progress bars are the caller's.

use crate::VisuomotorError;
use crate::config::{AfterInit, GpsVisionConfig};
use crate::demos::{self, Demonstration};
use crate::policy::{PolicyInputs, VisionPolicy};
use crate::schedule::ActionSchedule;
use crate::trunk::FrozenTrunk;
use crate::visual_env::{Timers, Timing, VisualEnv};
use closedloop_core::{Env, ResolvedCost, SeedSeq};
use closedloop_sim::{MujocoEnv, Scene};
use closedloop_traj::eval::{EvalSummary, evaluate};
use closedloop_traj::pi2::Pi2Config;
use closedloop_traj::policy::{GlobalPolicy, NoisyGlobal};
use closedloop_traj::{Algo, Condition, IterationStats, Scheme, TrainConfig, Trainer};
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// Seed stream of the test instances (disjoint from training instances by construction of
/// the child seeds).
const TEST_STREAM: u64 = 0x7e57_0000_0000;

/// What one iteration did.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct IterationRecord {
    /// Iteration index (0-based).
    pub iteration: usize,
    /// `init`, `global` or `local`.
    pub phase: String,
    /// The trainer's statistics (costs per instance, policy loss).
    pub stats: IterationStats,
    /// Curriculum fraction of this iteration's instances, if any.
    pub curriculum: Option<f64>,
    /// Test of the noise-free global policy after the iteration, if run.
    pub test: Option<EvalSummary>,
    /// The same noise-free policy on the demonstrated instances (run with the test): how
    /// well it fits where it was taught, and whether global sampling makes it forget.
    #[serde(default)]
    pub demonstrated: Option<EvalSummary>,
    /// Simulation / rendering / trunk time of the iteration (thread-seconds; the test
    /// rollouts included).
    pub timing: Timing,
    /// Wall time of the iteration (s), test included.
    pub wall_s: f64,
}

/// The resumable run.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct GpsVisionRun {
    /// Settings.
    pub config: GpsVisionConfig,
    /// Scene name.
    pub scene: String,
    /// The trajectory-RL state (local controllers, iteration count).
    pub trainer: Trainer,
    /// The visuomotor global policy.
    pub policy: VisionPolicy,
    /// Reset seeds of the demonstrated instances.
    pub demo_seeds: Vec<u64>,
    /// One record per iteration.
    pub history: Vec<IterationRecord>,
    /// Test before any training (the global policy as initialised: meaningless torques).
    pub initial_test: Option<EvalSummary>,
    /// The open-loop actuators' schedule from the demonstrations (the gripper), which the
    /// envs apply in place of the policy's output on every rollout ([`ActionSchedule`]).
    #[serde(default)]
    pub schedule: ActionSchedule,
}

impl GpsVisionRun {
    /// A fresh run: one TVLG per demonstration, the head of `trunk`'s net untrained.
    pub fn new(
        scene: &Scene,
        config: GpsVisionConfig,
        trunk: &FrozenTrunk,
        demos: &[Demonstration],
        env: &VisualEnv,
    ) -> Result<Self, VisuomotorError> {
        config.validate()?;
        if demos.len() < config.demos {
            return Err(VisuomotorError::Config(format!(
                "{} demonstrations for {} instances",
                demos.len(),
                config.demos
            )));
        }
        let demos = &demos[..config.demos];
        let spec = env.spec();
        let (dx, du) = (spec.observation.dim(), spec.action.dim());
        let mut base = MujocoEnv::new(scene, &[])?;
        // Per demonstrated instance (the inertias depend on its start pose); the first one
        // also sets the trainer's defaults and Σ_π.
        let variances = demos
            .iter()
            .map(|d| {
                demos::exploration_variance(
                    &mut base,
                    d.seed,
                    config.arm_accel_std,
                    config.gripper_variance,
                )
            })
            .collect::<Result<Vec<_>, _>>()?;
        let variance = variances[0].clone();
        let train = TrainConfig {
            algo: Algo::Pi2,
            scheme: Scheme::Mdgps,
            samples: config.samples,
            init_variance: variance.iter().sum::<f64>() / du as f64,
            init_variance_per_action: Some(variance.clone()),
            pi2: Pi2Config {
                kl_step: config.kl_step,
                ..Pi2Config::default()
            },
            policy_cost_weight: config.policy_cost_weight,
            noise: config.noise,
            policy_replay: config.policy_replay,
            seed: config.seed,
            ..TrainConfig::default()
        };
        let conditions = demos.iter().map(|d| Condition::from_seed(d.seed)).collect();
        let horizon = spec.max_episode_steps;
        let mut trainer = Trainer::new(train, conditions, horizon, dx, &vec![0.0; du])?;
        for ((local, d), v) in trainer.locals.iter_mut().zip(demos).zip(&variances) {
            local.controller = demos::tvlg(d, &mut base, dx, v)?;
        }
        let state_names = closedloop_sim::task::robot_state_names();
        let inputs = PolicyInputs::resolve(&spec.observation.names, &state_names, trunk.points())?;
        let mut head = config.head.clone();
        head.learning_rate = config.lr_init;
        let mut policy = VisionPolicy::new(trunk, inputs, dx, head, 1.0)?;
        policy.set_covariance(nalgebra::DMatrix::from_diagonal(
            &nalgebra::DVector::from_column_slice(&variance),
        ));
        let schedule = ActionSchedule::from_demonstrations(demos, &base)?;
        Ok(Self {
            schedule,
            scene: scene.name.clone(),
            demo_seeds: demos.iter().map(|d| d.seed).collect(),
            config,
            trainer,
            policy,
            history: Vec::new(),
            initial_test: None,
        })
    }

    /// Whether all iterations are done.
    pub fn done(&self) -> bool {
        self.trainer.iteration >= self.config.iterations()
    }

    /// The test instances.
    pub fn test_instances(&self) -> Vec<Condition> {
        let s = SeedSeq::new(self.config.seed);
        (0..self.config.test_instances)
            .map(|i| Condition::from_seed(s.child(TEST_STREAM + i as u64)))
            .collect()
    }

    /// Noise-free rollouts of the global policy on the test instances.
    pub fn test(
        &self,
        envs: &mut [VisualEnv],
        cost: &ResolvedCost,
    ) -> Result<EvalSummary, VisuomotorError> {
        self.evaluate_on(envs, cost, &self.test_instances())
    }

    /// Noise-free rollouts of the global policy on the demonstrated instances.
    pub fn on_demonstrated(
        &self,
        envs: &mut [VisualEnv],
        cost: &ResolvedCost,
    ) -> Result<EvalSummary, VisuomotorError> {
        let conds: Vec<Condition> = self
            .demo_seeds
            .iter()
            .map(|&s| Condition::from_seed(s))
            .collect();
        self.evaluate_on(envs, cost, &conds)
    }

    fn evaluate_on(
        &self,
        envs: &mut [VisualEnv],
        cost: &ResolvedCost,
        conds: &[Condition],
    ) -> Result<EvalSummary, VisuomotorError> {
        self.schedule_on(envs);
        let noisy = NoisyGlobal::new(&self.policy);
        let policies: Vec<&dyn closedloop_traj::NoisyPolicy> = vec![&noisy; conds.len()];
        let eps = evaluate(envs, &policies, conds, self.trainer.horizon, cost)?;
        Ok(EvalSummary::of(&eps))
    }

    /// Runs the next iteration (and the test, when due).
    pub fn iterate(
        &mut self,
        envs: &mut [VisualEnv],
        base: &mut MujocoEnv,
        cost: &ResolvedCost,
        timers: &Timers,
    ) -> Result<&IterationRecord, VisuomotorError> {
        let (t0, w0) = (timers.snapshot(), Instant::now());
        self.schedule_on(envs);
        let k = self.trainer.iteration;
        let init = k < self.config.init_iterations;
        let global = !init && self.config.after_init == AfterInit::Global;
        if !init && k == self.config.init_iterations {
            // Entering the second phase (Sec. 2.5.3): lower learning rate; for global
            // sampling more control noise and the instance scheme.
            if global {
                self.policy.train.learning_rate = self.config.lr_global;
                let cov = self.policy.covariance() * self.config.global_noise_scale;
                self.policy.set_covariance(cov);
                self.trainer.config.scheme = Scheme::GlobalSampling;
            }
        }
        let mut curriculum = None;
        let stats = if global {
            let instances = match self.config.curriculum_start {
                None => self.trainer.next_fresh_instances(),
                Some(start) => {
                    let g = k - self.config.init_iterations;
                    let span = self.config.iterations_after_init.saturating_sub(1).max(1);
                    let alpha = (start + (1.0 - start) * g as f64 / span as f64).min(1.0);
                    curriculum = Some(alpha);
                    self.blended_instances(base, alpha)?
                }
            };
            self.trainer
                .iterate_on_instances(envs, cost, &mut self.policy, instances)?
        } else {
            self.trainer.iterate(envs, cost, Some(&mut self.policy))?
        };
        let last = self.done();
        let e = self.config.eval_every.max(1);
        let (test, demonstrated) = if last || (k + 1).is_multiple_of(e) {
            (
                Some(self.test(envs, cost)?),
                Some(self.on_demonstrated(envs, cost)?),
            )
        } else {
            (None, None)
        };
        self.history.push(IterationRecord {
            iteration: k,
            phase: if init {
                "init"
            } else if global {
                "global"
            } else {
                "local"
            }
            .into(),
            stats,
            curriculum,
            test,
            demonstrated,
            timing: timers.snapshot().since(&t0),
            wall_s: w0.elapsed().as_secs_f64(),
        });
        Ok(self.history.last().expect("just pushed"))
    }

    /// Hands the schedule to the envs (they may be fresh, e.g. after a resume).
    fn schedule_on(&self, envs: &mut [VisualEnv]) {
        for e in envs {
            e.set_schedule(self.schedule.clone());
        }
    }

    /// Instances a fraction `alpha` of the way from the demonstrated poses (cycled) to
    /// fresh random ones.
    fn blended_instances(
        &self,
        base: &mut MujocoEnv,
        alpha: f64,
    ) -> Result<Vec<Condition>, VisuomotorError> {
        let fresh = self.trainer.next_fresh_instances();
        let mut out = Vec::with_capacity(fresh.len());
        for (m, f) in fresh.iter().enumerate() {
            let d = self.demo_seeds[m % self.demo_seeds.len()];
            base.reset(d)?;
            let a = base.get_state();
            base.reset(f.seed)?;
            let b = base.get_state();
            let s = base.blend_states(&a, &b, alpha)?;
            out.push(Condition {
                seed: f.seed,
                state: Some(s),
            });
        }
        Ok(out)
    }
}
