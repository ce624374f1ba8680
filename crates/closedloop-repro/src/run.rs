//! Running a trajectory-RL training on a MuJoCo task in-process: envs, the task's cost
//! bound to its observation, conditions, trainer and (optionally) a global policy, linear or
//! an MLP.
//! `closedloop train traj` and the reproductions share these pieces.

use crate::ReproError;
use closedloop_core::{Env, EnvSpec, ResolvedCost, SeedSeq};
use closedloop_rl::global_policy::{MlpGlobalConfig, MlpGlobalPolicy};
use closedloop_sim::{MujocoEnv, Scene};
use closedloop_traj::policy::{GlobalPolicy, LinearPolicy};
use closedloop_traj::policy_subset::InputSubset;
use closedloop_traj::{Condition, IterationStats, TrainConfig, Trainer};
use nalgebra::DMatrix;

/// `threads` envs of the scene's own task.
pub fn make_envs(scene: &Scene, threads: usize) -> Result<Vec<MujocoEnv>, ReproError> {
    (0..threads.max(1))
        .map(|_| Ok(MujocoEnv::new(scene, &[])?))
        .collect()
}

/// The task's cost bound to its observation names.
pub fn task_cost(env: &MujocoEnv) -> Result<ResolvedCost, ReproError> {
    ResolvedCost::resolve(env.cost_spec(), &env.spec().observation.names)
        .map_err(|e| ReproError::Usage(format!("task cost: {e}")))
}

/// Conditions from a spec: `N` seeded reset draws, `thesis` (all hand-placed ones) or
/// `thesis:i` (one of them).
pub fn build_conditions(
    env: &mut MujocoEnv,
    spec: &str,
    seed: u64,
) -> Result<Vec<Condition>, ReproError> {
    if let Some(rest) = spec.strip_prefix("thesis") {
        let n = env.task().fixed_conditions();
        if n == 0 {
            return Err(ReproError::Usage(format!(
                "task {} has no hand-placed conditions; pass a count",
                env.task().name()
            )));
        }
        let indices: Vec<usize> = match rest.strip_prefix(':') {
            None if rest.is_empty() => (0..n).collect(),
            Some(i) => vec![
                i.parse()
                    .map_err(|_| ReproError::Usage(format!("condition index '{i}'")))?,
            ],
            None => {
                return Err(ReproError::Usage(
                    "conditions: expected a count, 'thesis' or 'thesis:<index>'".into(),
                ));
            }
        };
        return indices
            .into_iter()
            .map(|i| {
                Ok(Condition {
                    seed: 0,
                    state: Some(env.condition_state(i)?),
                })
            })
            .collect();
    }
    let n: usize = spec.parse().map_err(|_| {
        ReproError::Usage(format!("conditions: '{spec}' is not a count or 'thesis'"))
    })?;
    if n == 0 {
        return Err(ReproError::Usage("conditions must be at least 1".into()));
    }
    let seeds = SeedSeq::new(seed ^ 0xC0D1_7105);
    Ok((0..n)
        .map(|m| Condition::from_seed(seeds.child(m as u64)))
        .collect())
}

/// Each condition's first observation.
pub fn initial_states(
    env: &mut MujocoEnv,
    conditions: &[Condition],
) -> Result<Vec<Vec<f64>>, ReproError> {
    conditions
        .iter()
        .map(|c| c.reset(env).map_err(ReproError::from))
        .collect()
}

/// Per action: (0.3 · half its range)² where bounded, 1 otherwise.
pub fn default_variances(spec: &EnvSpec) -> Vec<f64> {
    let a = &spec.action;
    a.low
        .iter()
        .zip(&a.high)
        .map(|(l, h)| {
            let half = 0.5 * (h - l);
            if half.is_finite() && half > 0.0 {
                (0.3 * half).powi(2)
            } else {
                1.0
            }
        })
        .collect()
}

/// The family of global policy a run trains, for schemes that train one.
#[derive(Debug, Clone, PartialEq)]
pub enum GlobalFamily {
    /// Linear in the observation, fitted with forgetting factor `memory`
    /// ([`LinearPolicy::memory`]).
    Linear {
        /// Forgetting factor.
        memory: f64,
    },
    /// An MLP mean (closedloop-rl, Burn) with these hidden widths.
    Mlp {
        /// Hidden widths.
        hidden: Vec<usize>,
    },
    /// An MLP that reads only the state dimensions `inputs`, fitted for `epochs` passes in
    /// minibatches of `batch` (the reference's door network: joint angles and velocities,
    /// 4 000 steps of 25).
    MlpOn {
        /// Hidden widths.
        hidden: Vec<usize>,
        /// The state dimensions it reads.
        inputs: Vec<usize>,
        /// Passes over the samples per fit.
        epochs: usize,
        /// Minibatch size.
        batch: usize,
    },
}

impl GlobalFamily {
    /// A policy for `dx` states and `du` actions with Σ_π = `cov`; an MLP's initial weights
    /// come from `seed`. Fails on inputs outside the state.
    pub fn build(
        &self,
        dx: usize,
        du: usize,
        cov: DMatrix<f64>,
        seed: u64,
    ) -> Result<Box<dyn GlobalPolicy>, ReproError> {
        let mut p: Box<dyn GlobalPolicy> = match self {
            GlobalFamily::Linear { memory } => {
                let mut p = LinearPolicy::new(dx, du, 1.0);
                p.memory = *memory;
                Box::new(p)
            }
            GlobalFamily::Mlp { hidden } => {
                let net = MlpGlobalConfig {
                    hidden: hidden.clone(),
                    seed,
                    ..MlpGlobalConfig::default()
                };
                Box::new(MlpGlobalPolicy::new(net, dx, du, 1.0))
            }
            GlobalFamily::MlpOn {
                hidden,
                inputs,
                epochs,
                batch,
            } => {
                let net = MlpGlobalConfig {
                    hidden: hidden.clone(),
                    epochs: *epochs,
                    batch: *batch,
                    seed,
                    ..MlpGlobalConfig::default()
                };
                let inner = Box::new(MlpGlobalPolicy::new(net, inputs.len(), du, 1.0));
                Box::new(InputSubset::new(inner, inputs.clone(), dx).ok_or_else(|| {
                    ReproError::Usage(format!("policy inputs {inputs:?} of a {dx}-D state"))
                })?)
            }
        };
        p.set_covariance(cov);
        Ok(p)
    }
}

/// A whole training run's result.
pub struct RunResult {
    /// One entry per iteration.
    pub history: Vec<IterationStats>,
    /// The trainer at the end.
    pub trainer: Trainer,
    /// The global policy at the end, if the scheme trains one.
    pub policy: Option<Box<dyn GlobalPolicy>>,
}

/// How a run is executed (not what it optimises).
#[derive(Debug, Clone, PartialEq)]
pub struct RunOptions {
    /// Episode length (default: the task's).
    pub horizon: Option<usize>,
    /// Simulation threads.
    pub threads: usize,
    /// The global policy, for schemes that train one.
    pub policy: GlobalFamily,
}

/// Trains `iterations` iterations on `task` from `conditions` with `config`
/// (`config.init_variance` ≤ 0 picks [`default_variances`] per action).
pub fn run_traj(
    task: &str,
    conditions: &str,
    mut config: TrainConfig,
    iterations: usize,
    opts: &RunOptions,
) -> Result<RunResult, ReproError> {
    let (horizon, threads) = (opts.horizon, opts.threads);
    let scene = Scene::load(task)?;
    let mut envs = make_envs(&scene, threads)?;
    let spec = envs[0].spec().clone();
    let cost = task_cost(&envs[0])?;
    let conds = build_conditions(&mut envs[0], conditions, config.seed)?;
    if config.init_variance <= 0.0 {
        config.init_variance = 1.0;
        config.init_variance_per_action = Some(default_variances(&spec));
    }
    let t = horizon
        .unwrap_or(spec.max_episode_steps)
        .min(spec.max_episode_steps);
    let (dx, du) = (spec.observation.dim(), spec.action.dim());
    let cov = config.initial_covariance(du)?;
    let mut policy = match config.scheme.has_global_policy() {
        true => Some(opts.policy.build(dx, du, cov, config.seed)?),
        false => None,
    };
    let x0 = initial_states(&mut envs[0], &conds)?;
    let mut trainer = Trainer::with_initial_states(config, conds, t, &x0, du)?;
    let mut history = Vec::with_capacity(iterations);
    for _ in 0..iterations {
        let p = policy.as_mut().map(|p| p.as_mut() as &mut dyn GlobalPolicy);
        history.push(trainer.iterate(&mut envs, &cost, p)?);
    }
    Ok(RunResult {
        history,
        trainer,
        policy,
    })
}
