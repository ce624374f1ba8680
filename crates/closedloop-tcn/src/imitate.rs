//! Imitation of one third-person video with the TCN reward (thesis Sec. 5.3.2, 5.4.2,
//! Fig. 5.6): the demonstration's frames are embedded once; the robot (a
//! [`crate::tcn_env::TcnEnv`]) learns a time-varying linear-Gaussian controller with PILQR
//! (closedloop-traj) on one instance, from a controller that holds the source still with
//! Gaussian exploration noise. After every iteration the noise-free controller is rolled
//! out and the beads it puts into the recipient are counted — the outcome the thesis
//! compares rewards by. It does not train a global policy.

use crate::TcnError;
use crate::model::Embedder;
use crate::reward::{TcnReward, cost_spec};
use crate::tcn_env::TcnEnv;
use closedloop_core::{Env, ResolvedCost};
use closedloop_sim::Scene;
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

/// The noise-free rollout's beads, reward and every `frame_every`-th camera frame (none
/// when 0).
fn noise_free(
    env: &mut TcnEnv,
    trainer: &Trainer,
    condition: &Condition,
    frame_every: usize,
) -> Result<(usize, f64, Vec<Vec<u8>>), TcnError> {
    let ctl = &trainer.locals[0].controller;
    let mut x = condition
        .reset(env)
        .map_err(|e| TcnError::Config(e.to_string()))?;
    let mut total = 0.0;
    let mut frames = Vec::new();
    for t in 0..trainer.horizon {
        if frame_every > 0 && t % frame_every == 0 {
            frames.push(env.frame()?.rgb);
        }
        let u: Vec<f64> = ctl.mean_action(t, &x).iter().copied().collect();
        let step = env.step(&u)?;
        total += step.reward;
        x = step.obs;
        if step.outcome.is_done() {
            break;
        }
    }
    Ok((env.labels().in_recipient, total, frames))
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
    let condition = Condition::from_seed(config.instance_seed);
    let x0 = condition
        .reset(&mut envs[0])
        .map_err(|e| TcnError::Config(e.to_string()))?;
    let beads_total = envs[0].labels().in_source;
    // The servo targets that hold the robot where the reset put it.
    let hold: Vec<f64> = x0[..4].to_vec();
    let traj = TrajConfig {
        algo: Algo::Pilqr,
        scheme: Scheme::Local,
        samples: config.samples,
        init_variance_per_action: Some(config.init_std.iter().map(|s| s * s).collect()),
        seed: config.seed,
        ..TrajConfig::default()
    };
    let mut trainer = Trainer::new(
        traj,
        vec![condition.clone()],
        spec.max_episode_steps,
        spec.observation.names.len(),
        &hold,
    )
    .map_err(|e| TcnError::Config(e.to_string()))?;
    let mut curve = Vec::new();
    let (beads, reward, mut final_frames) = noise_free(&mut envs[0], &trainer, &condition, 10)?;
    let first = ImitationPoint {
        iteration: 0,
        mean_cost: None,
        sample_success: None,
        beads,
        reward,
    };
    progress(&first);
    curve.push(first);
    for i in 1..=config.iterations {
        let stats = trainer
            .iterate(&mut envs, &cost, None)
            .map_err(|e| TcnError::Config(format!("PILQR iteration {i}: {e}")))?;
        let (beads, reward, frames) = noise_free(&mut envs[0], &trainer, &condition, 10)?;
        final_frames = frames;
        let p = ImitationPoint {
            iteration: i,
            mean_cost: Some(stats.mean_cost),
            sample_success: stats.success_rate.first().copied(),
            beads,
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
    use closedloop_sim::MujocoEnv;
    use closedloop_sim::task::PourTask;
    let started = Instant::now();
    let mut envs: Vec<MujocoEnv> = (0..threads.max(1))
        .map(|_| MujocoEnv::new(scene, &[]))
        .collect::<Result<_, _>>()?;
    let spec = envs[0].spec().clone();
    let cost_spec = cost.unwrap_or_else(|| envs[0].cost_spec().clone());
    let cost = ResolvedCost::resolve(&cost_spec, &spec.observation.names)
        .map_err(|e| TcnError::Config(e.to_string()))?;
    let task = PourTask::new(envs[0].model())?;
    let condition = Condition::from_seed(config.instance_seed);
    let x0 = condition
        .reset(&mut envs[0])
        .map_err(|e| TcnError::Config(e.to_string()))?;
    let beads_total = task.labels(envs[0].data()).in_source;
    let traj = TrajConfig {
        algo: Algo::Pilqr,
        scheme: Scheme::Local,
        samples: config.samples,
        init_variance_per_action: Some(config.init_std.iter().map(|s| s * s).collect()),
        seed: config.seed,
        ..TrajConfig::default()
    };
    let mut trainer = Trainer::new(
        traj,
        vec![condition.clone()],
        spec.max_episode_steps,
        spec.observation.names.len(),
        &x0[..4],
    )
    .map_err(|e| TcnError::Config(e.to_string()))?;
    let mut curve = Vec::new();
    for i in 0..=config.iterations {
        let stats = if i == 0 {
            None
        } else {
            Some(
                trainer
                    .iterate(&mut envs, &cost, None)
                    .map_err(|e| TcnError::Config(format!("PILQR iteration {i}: {e}")))?,
            )
        };
        let env = &mut envs[0];
        let mut x = condition
            .reset(env)
            .map_err(|e| TcnError::Config(e.to_string()))?;
        let mut reward = 0.0;
        for t in 0..trainer.horizon {
            let u: Vec<f64> = trainer.locals[0]
                .controller
                .mean_action(t, &x)
                .iter()
                .copied()
                .collect();
            let step = env.step(&u)?;
            reward += step.reward;
            x = step.obs;
            if step.outcome.is_done() {
                break;
            }
        }
        let p = ImitationPoint {
            iteration: i,
            mean_cost: stats.as_ref().map(|s| s.mean_cost),
            sample_success: stats.as_ref().and_then(|s| s.success_rate.first().copied()),
            beads: task.labels(env.data()).in_recipient,
            reward,
        };
        progress(&p);
        curve.push(p);
    }
    Ok(ImitationOutcome {
        curve,
        beads_total,
        final_frames: Vec::new(),
        wall_s: started.elapsed().as_secs_f64(),
    })
}
