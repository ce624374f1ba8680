//! Imitation of one third-person video with the TCN reward (thesis Sec. 5.3.2, 5.4.2,
//! Fig. 5.6): the demonstration's frames are embedded once; the robot (a
//! [`crate::tcn_env::TcnEnv`]) learns a time-varying linear-Gaussian controller with PILQR
//! (closedloop-traj) on one instance, from a controller that holds the source still with
//! Gaussian exploration noise. After every iteration the noise-free controller is rolled
//! out and the beads it puts into the recipient are counted — the outcome the thesis
//! compares rewards by. It does not train a global policy.

use crate::TcnError;
use crate::domain::RewardNorm;
use crate::model::Embedder;
use crate::reward::{TcnReward, cost_spec};
use crate::tcn_env::TcnEnv;
use closedloop_core::{Env, ResolvedCost};
use closedloop_sim::task::{PourLabels, PourTask};
use closedloop_sim::{MujocoEnv, Scene};
use closedloop_traj::{Algo, Condition, Scheme, TrainConfig as TrajConfig, Trainer};
use serde::{Deserialize, Serialize};
use std::sync::Arc;
use std::time::Instant;

/// Settings of one imitation run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ImitationConfig {
    /// PILQR iterations.
    pub iterations: usize,
    /// Rollouts per iteration.
    pub samples: usize,
    /// The robot's camera.
    pub camera: String,
    /// Image size (must match the embedder's).
    pub size: (usize, usize),
    /// Reward weights.
    pub reward: TcnReward,
    /// Initial exploration standard deviation of the servo targets (x, y, z in m, roll in
    /// rad).
    pub init_std: [f64; 4],
    /// Reset seed of the robot's instance (container placement).
    pub instance_seed: u64,
    /// Seed of the sampling.
    pub seed: u64,
    /// How the reward's embeddings are normalised ([`crate::domain`]); the caller builds
    /// the reward's two sides with [`crate::domain::reward_sides`] ([`imitate`] and the
    /// reward check take them as given).
    pub normalisation: RewardNorm,
}

impl Default for ImitationConfig {
    fn default() -> Self {
        Self {
            iterations: 10,
            samples: 10,
            camera: "fixed".into(),
            size: (96, 96),
            reward: TcnReward::default(),
            init_std: [0.04, 0.04, 0.03, 0.6],
            instance_seed: 1,
            seed: 0,
            normalisation: RewardNorm::default(),
        }
    }
}

/// One iteration's measurements.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ImitationPoint {
    /// Iterations done (0: the initial controller).
    pub iteration: usize,
    /// Mean TCN cost of the iteration's rollouts (None before training).
    pub mean_cost: Option<f64>,
    /// Share of the iteration's rollouts with at least half the beads transferred.
    pub sample_success: Option<f64>,
    /// Beads in the recipient after the noise-free rollout.
    pub beads: usize,
    /// Total TCN reward of the noise-free rollout.
    pub reward: f64,
}

/// The learning curve of one run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ImitationOutcome {
    /// Per iteration, starting with the initial controller.
    pub curve: Vec<ImitationPoint>,
    /// Beads in the source at the start.
    pub beads_total: usize,
    /// Every 10th camera frame of the last noise-free rollout (RGB at the config's size).
    pub final_frames: Vec<Vec<u8>>,
    /// Wall time (s).
    pub wall_s: f64,
}

/// What the PILQR driver reads from an env besides the `Env` contract: the pouring
/// attributes, and the camera frame where the env has one.
trait Observed: Env + Send {
    fn pour_labels(&self) -> Result<PourLabels, TcnError>;
    fn camera_frame(&mut self) -> Result<Option<Vec<u8>>, TcnError>;
}

impl Observed for TcnEnv {
    fn pour_labels(&self) -> Result<PourLabels, TcnError> {
        Ok(self.labels())
    }
    fn camera_frame(&mut self) -> Result<Option<Vec<u8>>, TcnError> {
        Ok(Some(self.frame()?.rgb))
    }
}

impl Observed for MujocoEnv {
    fn pour_labels(&self) -> Result<PourLabels, TcnError> {
        Ok(PourTask::new(self.model())?.labels(self.data()))
    }
    fn camera_frame(&mut self) -> Result<Option<Vec<u8>>, TcnError> {
        Ok(None)
    }
}

/// The noise-free rollout's reward and every `frame_every`-th camera frame (none when 0
/// or when the env has no camera).
fn noise_free<E: Observed>(
    env: &mut E,
    trainer: &Trainer,
    condition: &Condition,
    frame_every: usize,
) -> Result<(f64, Vec<Vec<u8>>), TcnError> {
    let ctl = &trainer.locals[0].controller;
    let mut x = condition
        .reset(env)
        .map_err(|e| TcnError::Config(e.to_string()))?;
    let mut total = 0.0;
    let mut frames = Vec::new();
    for t in 0..trainer.horizon {
        if frame_every > 0 && t % frame_every == 0 {
            frames.extend(env.camera_frame()?);
        }
        let u: Vec<f64> = ctl.mean_action(t, &x).iter().copied().collect();
        let step = env.step(&u)?;
        total += step.reward;
        x = step.obs;
        if step.outcome.is_done() {
            break;
        }
    }
    Ok((total, frames))
}

/// PILQR on one instance from the controller that holds the robot where the reset put it,
/// with the noise-free rollout measured before training and after every iteration.
fn run_pilqr<E: Observed>(
    envs: &mut [E],
    cost: &ResolvedCost,
    config: &ImitationConfig,
    started: Instant,
    progress: &mut dyn FnMut(&ImitationPoint),
) -> Result<ImitationOutcome, TcnError> {
    let spec = envs[0].spec().clone();
    let condition = Condition::from_seed(config.instance_seed);
    let x0 = condition
        .reset(&mut envs[0])
        .map_err(|e| TcnError::Config(e.to_string()))?;
    let beads_total = envs[0].pour_labels()?.in_source;
    let traj = TrajConfig {
        algo: Algo::Pilqr,
        scheme: Scheme::Local,
        samples: config.samples,
        init_variance_per_action: Some(config.init_std.iter().map(|s| s * s).collect()),
        seed: config.seed,
        ..TrajConfig::default()
    };
    // The servo targets that hold the robot where the reset put it: its joint positions.
    let mut trainer = Trainer::new(
        traj,
        vec![condition.clone()],
        spec.max_episode_steps,
        spec.observation.names.len(),
        &x0[..4],
    )
    .map_err(|e| TcnError::Config(e.to_string()))?;
    let mut curve = Vec::new();
    let mut final_frames = Vec::new();
    for i in 0..=config.iterations {
        let stats = if i == 0 {
            None
        } else {
            Some(
                trainer
                    .iterate(envs, cost, None)
                    .map_err(|e| TcnError::Config(format!("PILQR iteration {i}: {e}")))?,
            )
        };
        let (reward, frames) = noise_free(&mut envs[0], &trainer, &condition, 10)?;
        final_frames = frames;
        let p = ImitationPoint {
            iteration: i,
            mean_cost: stats.as_ref().map(|s| s.mean_cost),
            sample_success: stats.as_ref().and_then(|s| s.success_rate.first().copied()),
            beads: envs[0].pour_labels()?.in_recipient,
            reward,
        };
        progress(&p);
        curve.push(p);
    }
    Ok(ImitationOutcome {
        curve,
        beads_total,
        final_frames,
        wall_s: started.elapsed().as_secs_f64(),
    })
}

/// Learns from `demo` (the demonstration's embedding per step) with `threads` envs.
pub fn imitate(
    scene: &Scene,
    embedder: Arc<Embedder>,
    demo: Vec<Vec<f32>>,
    config: &ImitationConfig,
    threads: usize,
    progress: &mut dyn FnMut(&ImitationPoint),
) -> Result<ImitationOutcome, TcnError> {
    let started = Instant::now();
    let target = Arc::new(demo);
    let mut envs: Vec<TcnEnv> = (0..threads.max(1))
        .map(|_| {
            TcnEnv::new(
                scene,
                Arc::clone(&embedder),
                Arc::clone(&target),
                config.reward,
                &config.camera,
                config.size,
            )
        })
        .collect::<Result<_, _>>()?;
    let spec = envs[0].spec().clone();
    let dim = target[0].len();
    let cost = ResolvedCost::resolve(&cost_spec(&config.reward, dim), &spec.observation.names)
        .map_err(|e| TcnError::Config(e.to_string()))?;
    run_pilqr(&mut envs, &cost, config, started, progress)
}

/// The oracle reward of the control experiments: a perfect embedding would make the TCN
/// reward a distance to the demonstrated *pose* at each step. As a cost on the robot's
/// joints: per step t, a position term (scale 5 cm) and a roll term (scale 0.5 rad)
/// towards the demonstrated palm pose of the frame after the step, active in [t, t+1).
pub fn oracle_cost(palm: &[[f64; 4]]) -> closedloop_core::CostSpec {
    use closedloop_core::{Component, CostTerm, LossTerm, Schedule, TermKind};
    let joint = |j: usize| {
        [
            "qpos:robot_x",
            "qpos:robot_y",
            "qpos:robot_z",
            "qpos:robot_roll",
        ][j]
    };
    let mut terms = Vec::new();
    for t in 0..palm.len() {
        let p = palm[(t + 1).min(palm.len() - 1)];
        for (name, dims, scale) in [("position", 0..3, 0.05), ("roll", 3..4, 0.5)] {
            terms.push(CostTerm {
                name: format!("{name}_{t}"),
                kind: TermKind::State {
                    loss: LossTerm::new(2.0 / (scale * scale), 0.0),
                    z: dims
                        .map(|j| Component::minus_const(joint(j), p[j]))
                        .collect(),
                },
                weight: Schedule::Window {
                    weight: 1.0,
                    from: t,
                    to: t + 1,
                },
            });
        }
    }
    closedloop_core::CostSpec { terms }
}

/// A control experiment: the same PILQR run from the same initial controller on the plain
/// pouring task with a state cost instead of a video — `None` for the task's privileged
/// reference cost (the source's mouth over the recipient; it does not ask for the tilt),
/// or [`oracle_cost`] of the demonstrated poses. It says whether the optimiser finds the
/// pour in this budget when the reward is as good as it can be.
pub fn state_cost_control(
    scene: &Scene,
    cost: Option<closedloop_core::CostSpec>,
    config: &ImitationConfig,
    threads: usize,
    progress: &mut dyn FnMut(&ImitationPoint),
) -> Result<ImitationOutcome, TcnError> {
    let started = Instant::now();
    let mut envs: Vec<MujocoEnv> = (0..threads.max(1))
        .map(|_| MujocoEnv::new(scene, &[]))
        .collect::<Result<_, _>>()?;
    let spec = envs[0].spec().clone();
    let cost_spec = cost.unwrap_or_else(|| envs[0].cost_spec().clone());
    let cost = ResolvedCost::resolve(&cost_spec, &spec.observation.names)
        .map_err(|e| TcnError::Config(e.to_string()))?;
    run_pilqr(&mut envs, &cost, config, started, progress)
}
