//! Simulated rollouts for SimOpt (Alg. 3 line 8): for every parameter sample ξ and every
//! real episode, the scene with ξ applied, started where the real episode started, driven
//! either closed-loop by the policy (the default, Sec. 7.3.3) or open-loop by the real
//! episode's recorded actions (the alternative of Sec. 7.4.5). All (sample, episode) pairs
//! advance in lock step, so the policy runs one batched forward per control step while the
//! simulators step in parallel on every core. A pair whose simulation blows up yields `None`
//! (its sample is later discarded and counted), never NaN observations.

use crate::Sim2RealError;
use crate::policy::BatchPolicy;
use closedloop_core::Env;
use closedloop_sim::{MujocoEnv, Override, Probe, Scene};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Where an episode starts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Start {
    /// The task's reset distribution with this seed.
    Seed(u64),
    /// The task's reset with seed 0, then these joints set (`qpos:<joint>` names and
    /// values) at rest.
    Joints(Vec<(String, f64)>),
}

/// One observed episode: its start, the selected observations `[T+1][dims]` (the first is
/// the initial observation) and the actions `[T][action_dim]` that were applied.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Episode {
    /// Start.
    pub start: Start,
    /// Selected observations, initial one first.
    pub observations: Vec<Vec<f64>>,
    /// Applied actions.
    pub actions: Vec<Vec<f64>>,
    /// Task success at the end (None when unknown, e.g. recorded data).
    pub success: Option<bool>,
    /// Undiscounted return (None when unknown).
    pub episode_return: Option<f64>,
}

/// How simulated episodes are driven.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum RolloutMode {
    /// The policy on the simulated observations.
    #[default]
    ClosedLoop,
    /// The real episode's actions, replayed.
    OpenLoop,
}

/// One lock-stepped simulated episode.
struct Slot {
    env: MujocoEnv,
    probes: Vec<Probe>,
    obs: Vec<f64>,
    episode: Episode,
    /// Index of the real episode this one mirrors (its start, and its actions in open loop).
    real: usize,
    ret: f64,
    done: bool,
    failed: bool,
}

impl Slot {
    fn read(&self) -> Vec<f64> {
        self.probes
            .iter()
            .map(|p| p.read(self.env.data()))
            .collect()
    }
}

/// Puts `env` at `start`; returns the full observation.
pub fn start_env(env: &mut MujocoEnv, start: &Start) -> Result<Vec<f64>, Sim2RealError> {
    match start {
        Start::Seed(s) => Ok(env.reset(*s)?),
        Start::Joints(joints) => {
            env.reset(0)?;
            for (name, v) in joints {
                let probe = Probe::parse(env.model(), name)?;
                let adr = probe.qpos_address().ok_or_else(|| {
                    Sim2RealError::Config(format!(
                        "start state: '{name}' is not a qpos:<joint> name"
                    ))
                })?;
                env.data_mut().qpos_mut()[adr] = *v;
            }
            env.data_mut().qvel_mut().fill(0.0);
            env.data_mut().forward();
            Ok(env.observe())
        }
    }
}

/// Runs every (override set, start) pair: `overrides[i]` is sample i's full override list,
/// `starts[j]` with `replays[j]` (open loop) the j-th real episode. Returns per sample the
/// episodes over `names` (None when any of its episodes diverged). `max_steps` caps each
/// episode (the task's limit applies too).
#[allow(clippy::too_many_arguments)]
pub fn simulate(
    scene: &Scene,
    overrides: &[Vec<Override>],
    starts: &[Start],
    replays: Option<&[Vec<Vec<f64>>]>,
    names: &[String],
    policy: &mut dyn BatchPolicy,
    max_steps: usize,
) -> Result<Vec<Option<Vec<Episode>>>, Sim2RealError> {
    let pairs: Vec<(usize, usize)> = (0..overrides.len())
        .flat_map(|i| (0..starts.len()).map(move |j| (i, j)))
        .collect();
    let built: Vec<Result<Option<Slot>, Sim2RealError>> = pairs
        .par_iter()
        .map(|&(i, j)| {
            let mut env = match MujocoEnv::new(scene, &overrides[i]) {
                Ok(e) => e,
                Err(e @ closedloop_sim::SimError::InvalidValue { .. }) => return Err(e.into()),
                Err(_) => return Ok(None),
            };
            let probes = Probe::parse_all(env.model(), names)?;
            let obs = match start_env(&mut env, &starts[j]) {
                Ok(o) => o,
                Err(Sim2RealError::Env(_)) => return Ok(None),
                Err(e) => return Err(e),
            };
            let mut slot = Slot {
                env,
                probes,
                obs,
                episode: Episode {
                    start: starts[j].clone(),
                    observations: Vec::new(),
                    actions: Vec::new(),
                    success: None,
                    episode_return: None,
                },
                real: j,
                ret: 0.0,
                done: false,
                failed: false,
            };
            let first = slot.read();
            slot.episode.observations.push(first);
            Ok(Some(slot))
        })
        .collect();
    let mut slots: Vec<Option<Slot>> = built.into_iter().collect::<Result<_, _>>()?;
    for t in 0..max_steps {
        let active: Vec<usize> = (0..slots.len())
            .filter(|&k| slots[k].as_ref().is_some_and(|s| !s.done))
            .collect();
        if active.is_empty() {
            break;
        }
        let closed: Vec<usize> = if replays.is_some() {
            Vec::new()
        } else {
            active
        };
        let batch: Vec<Vec<f64>> = closed
            .iter()
            .filter_map(|&k| slots[k].as_ref().map(|s| s.obs.clone()))
            .collect();
        let mut actions: Vec<Option<Vec<f64>>> = vec![None; slots.len()];
        if !batch.is_empty() {
            for (k, a) in closed.iter().zip(policy.act(&batch)?) {
                actions[*k] = Some(a);
            }
        }
        slots
            .par_iter_mut()
            .zip(actions.par_iter())
            .for_each(|(slot, action)| {
                let Some(s) = slot.as_mut() else { return };
                if s.done {
                    return;
                }
                let a = match (replays.map(|r| &r[s.real]), action) {
                    (Some(r), _) => match r.get(t) {
                        Some(a) => a.clone(),
                        None => {
                            s.done = true;
                            return;
                        }
                    },
                    (None, Some(a)) => a.clone(),
                    (None, None) => return,
                };
                match s.env.step(&a) {
                    Ok(step) => {
                        s.ret += step.reward;
                        s.obs = step.obs;
                        let o = s.read();
                        s.episode.observations.push(o);
                        s.episode.actions.push(a);
                        if step.outcome != closedloop_core::Outcome::Running {
                            s.done = true;
                        }
                    }
                    Err(_) => {
                        s.failed = true;
                        s.done = true;
                    }
                }
            });
    }
    let mut out: Vec<Option<Vec<Episode>>> = vec![Some(Vec::new()); overrides.len()];
    for ((i, _), slot) in pairs.iter().zip(slots) {
        match slot {
            Some(mut s) if !s.failed => {
                s.episode.success = Some(s.env.task().success(s.env.data()));
                s.episode.episode_return = Some(s.ret);
                if let Some(v) = out[*i].as_mut() {
                    v.push(s.episode);
                }
            }
            _ => out[*i] = None,
        }
    }
    Ok(out)
}
