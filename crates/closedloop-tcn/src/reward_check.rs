//! A check of a TCN reward before any learning (the question behind Fig. 5.6's
//! comparison): does the reward rank a scripted robot pour above scripted non-pours? On
//! the imitation's own [`TcnEnv`] instance (same camera, same reset), the robot plays
//! scripted palm paths of [`crate::motion`] as its servo targets — pours, spills, tips,
//! moves, and holding still (the imitation's initial controller) — and each rollout's
//! total reward against the demonstration is recorded with the beads it transferred. The
//! pour-rank accuracy is the share of (pour, non-pour) pairs in which the pour has the
//! higher reward: 1 for a reward that prefers pouring, ½ for one blind to it. It does not
//! learn anything.

use crate::TcnError;
use crate::imitate::ImitationConfig;
use crate::model::Embedder;
use crate::motion::{SequenceKind, plan};
use crate::tcn_env::TcnEnv;
use closedloop_core::Env;
use closedloop_core::seed::{SeedSeq, rng_from_seed};
use closedloop_sim::Scene;
use closedloop_traj::Condition;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// What the robot plays.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Script {
    /// Holds its reset pose (the imitation's initial controller without noise).
    Hold,
    /// A scripted palm path of this kind, starting from the grasp.
    Path(SequenceKind),
}

impl Script {
    /// The scripts of a check: the pour and every non-pour.
    pub const ALL: [Script; 5] = [
        Script::Path(SequenceKind::Pour),
        Script::Path(SequenceKind::Spill),
        Script::Path(SequenceKind::Tip),
        Script::Path(SequenceKind::Move),
        Script::Hold,
    ];

    /// A short name (`pour`, `hold`).
    pub fn label(self) -> &'static str {
        match self {
            Script::Hold => "hold",
            Script::Path(k) => k.label(),
        }
    }
}

/// One scripted rollout.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScriptedRollout {
    /// What was played.
    pub script: Script,
    /// Seed of the path's randomness.
    pub seed: u64,
    /// Total TCN reward against the demonstration.
    pub reward: f64,
    /// Beads in the recipient at the end.
    pub beads: usize,
}

/// The rollouts of one reward and its pour-rank accuracy.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RewardCheck {
    /// Every rollout.
    pub rollouts: Vec<ScriptedRollout>,
    /// Share of (pour, non-pour) pairs with the pour rewarded higher (ties count ½).
    pub pour_rank_accuracy: f64,
}

impl RewardCheck {
    /// Mean reward of `script`'s rollouts (NaN without any).
    pub fn mean_reward(&self, script: Script) -> f64 {
        let r: Vec<f64> = self
            .rollouts
            .iter()
            .filter(|r| r.script == script)
            .map(|r| r.reward)
            .collect();
        r.iter().sum::<f64>() / r.len() as f64
    }
}

/// Plays `script` on `env` (reset to `condition`); returns the total reward, the beads
/// transferred and the embedding per step index (after the reset, then after every step:
/// the layout of a demonstration's embedding).
pub fn play(
    env: &mut TcnEnv,
    condition: &Condition,
    script: Script,
    seed: u64,
) -> Result<(f64, usize, Vec<Vec<f32>>), TcnError> {
    let x0 = condition
        .reset(env)
        .map_err(|e| TcnError::Config(e.to_string()))?;
    let horizon = env.spec().max_episode_steps;
    let (source, recipient) = env.containers();
    let path = match script {
        Script::Hold => None,
        Script::Path(kind) => Some(plan(
            kind,
            true,
            source,
            recipient,
            horizon,
            &mut rng_from_seed(seed),
        )),
    };
    let (mut total, mut seen) = (0.0, Vec::with_capacity(horizon + 1));
    seen.push(env.embedding().to_vec());
    for t in 0..horizon {
        let action = path
            .as_ref()
            .map_or(x0[..4].to_vec(), |p| p.pose(t + 1).to_vec());
        let step = env.step(&action)?;
        total += step.reward;
        seen.push(env.embedding().to_vec());
        if step.outcome.is_done() {
            break;
        }
    }
    Ok((total, env.labels().in_recipient, seen))
}

/// Checks the reward of `embedder` against `demo` (one embedding per step) with `seeds`
/// rollouts per path script (one for holding still, which is deterministic), on the
/// instance and camera of `config`.
pub fn check_reward(
    scene: &Scene,
    embedder: Arc<Embedder>,
    demo: Vec<Vec<f32>>,
    config: &ImitationConfig,
    seeds: usize,
    root_seed: u64,
) -> Result<RewardCheck, TcnError> {
    let mut env = TcnEnv::new(
        scene,
        embedder,
        Arc::new(demo),
        config.reward,
        &config.camera,
        config.size,
    )?;
    let condition = Condition::from_seed(config.instance_seed);
    let mut rollouts = Vec::new();
    for script in Script::ALL {
        let n = if script == Script::Hold {
            1
        } else {
            seeds.max(1)
        };
        for i in 0..n {
            let seed = SeedSeq::new(root_seed).child(i as u64);
            let (reward, beads, _) = play(&mut env, &condition, script, seed)?;
            rollouts.push(ScriptedRollout {
                script,
                seed,
                reward,
                beads,
            });
        }
    }
    let pours: Vec<f64> = rollouts
        .iter()
        .filter(|r| r.script == Script::Path(SequenceKind::Pour))
        .map(|r| r.reward)
        .collect();
    let (mut wins, mut pairs) = (0.0, 0usize);
    for other in rollouts
        .iter()
        .filter(|r| r.script != Script::Path(SequenceKind::Pour))
    {
        for p in &pours {
            pairs += 1;
            wins += if *p > other.reward {
                1.0
            } else if *p == other.reward {
                0.5
            } else {
                0.0
            };
        }
    }
    Ok(RewardCheck {
        rollouts,
        pour_rank_accuracy: wins / pairs.max(1) as f64,
    })
}
