//! On-policy rollout collection over many agents (PPO and TRPO): one batched policy/value forward per step
//! for all agents, the environments stepped in parallel (rayon), episodes continuing across
//! iterations, truncations bootstrapped from V of the final observation.

use crate::RlError;
use crate::agent::ActorCritic;
use crate::gae::{Segment, gae};
use crate::normalizer::ObsNormalizer;
use closedloop_core::{Env, Outcome};
use closedloop_nets::convert::{matrix, rows, values};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

const HALF_LOG_2PI: f64 = 0.918_938_533_204_672_8;

/// One agent's running episode.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AgentState {
    /// Current raw observation.
    pub obs: Vec<f64>,
    /// Return of the running episode so far.
    pub episode_return: f64,
    /// Steps of the running episode so far.
    pub episode_len: usize,
    /// Episodes this agent has started (the reset seed's counter).
    pub episodes: u64,
}

/// What one iteration collected, flattened over agents and steps.
#[derive(Debug, Clone, Default)]
pub struct Batch {
    /// Normalised observations the policy saw.
    pub obs: Vec<Vec<f64>>,
    /// Raw observations (for the normaliser update).
    pub raw_obs: Vec<Vec<f64>>,
    /// Sampled (unclipped) actions.
    pub actions: Vec<Vec<f64>>,
    /// log π_old(a|s).
    pub log_probs: Vec<f64>,
    /// GAE advantages.
    pub advantages: Vec<f64>,
    /// Value targets.
    pub returns: Vec<f64>,
    /// Returns of the episodes that finished during the iteration.
    pub episode_returns: Vec<f64>,
    /// Lengths of those episodes.
    pub episode_lengths: Vec<usize>,
    /// Whether the success predicate held at the end of each finished episode.
    pub episode_success: Vec<bool>,
}

impl Batch {
    /// Mean return of the episodes that finished (NaN when none did).
    pub fn mean_return(&self) -> f64 {
        let n = self.episode_returns.len();
        if n == 0 {
            return f64::NAN;
        }
        self.episode_returns.iter().sum::<f64>() / n as f64
    }

    /// Share of the finished episodes whose success predicate held (NaN when none did).
    pub fn success_rate(&self) -> f64 {
        let n = self.episode_success.len();
        if n == 0 {
            return f64::NAN;
        }
        self.episode_success.iter().filter(|s| **s).count() as f64 / n as f64
    }

    /// The advantages standardised to zero mean and unit deviation (ε = 1e-8).
    pub fn normalized_advantages(&self) -> Vec<f64> {
        let adv = &self.advantages;
        let n = adv.len() as f64;
        let m = adv.iter().sum::<f64>() / n;
        let sd = (adv.iter().map(|a| (a - m).powi(2)).sum::<f64>() / n).sqrt();
        adv.iter().map(|a| (a - m) / (sd + 1e-8)).collect()
    }
}

/// The reset seed of an agent's `k`-th episode.
pub fn reset_seed(seed: u64, agent: usize, episode: u64) -> u64 {
    closedloop_core::seed::SeedSeq::new(seed).child(((agent as u64) << 32) | episode)
}

/// One agent's steps of the iteration: normalised and raw observations, actions, log-probs.
#[derive(Debug, Clone, Default)]
struct AgentSteps(Vec<Vec<f64>>, Vec<Vec<f64>>, Vec<Vec<f64>>, Vec<f64>);

/// Starts every agent's first episode.
pub fn start_agents<E: Env + Send>(envs: &mut [E], seed: u64) -> Result<Vec<AgentState>, RlError> {
    envs.par_iter_mut()
        .enumerate()
        .map(|(i, env)| {
            Ok(AgentState {
                obs: env.reset(reset_seed(seed, i, 0))?,
                episode_return: 0.0,
                episode_len: 0,
                episodes: 1,
            })
        })
        .collect()
}

/// Means and values of a batch of normalised observations.
fn forward(net: &ActorCritic, obs: &[Vec<f64>]) -> Result<(Vec<Vec<f64>>, Vec<f64>), RlError> {
    let device = net.policy.log_std.val().device();
    let x = matrix(obs, obs[0].len(), &device)?;
    let mu = rows(net.policy.forward(x.clone()))?;
    let v = values(net.value.forward(x))?
        .into_iter()
        .map(f64::from)
        .collect();
    Ok((mu, v))
}

/// Runs `steps` steps on every agent with `net` (an inference-device module) and returns
/// the batch with advantages computed.
#[allow(clippy::too_many_arguments)]
pub fn collect<E: Env + Send>(
    net: &ActorCritic,
    norm: &ObsNormalizer,
    envs: &mut [E],
    agents: &mut [AgentState],
    rngs: &mut [ChaCha8Rng],
    steps: usize,
    seed: u64,
    (gamma, lambda): (f64, f64),
) -> Result<Batch, RlError> {
    let n = envs.len();
    let log_std: Vec<f64> = values(net.policy.log_std.val())?
        .into_iter()
        .map(f64::from)
        .collect();
    let mut segs = vec![Segment::default(); n];
    let mut per_agent: Vec<AgentSteps> = vec![AgentSteps::default(); n];
    let mut batch = Batch::default();
    for _ in 0..steps {
        let obs_n: Vec<Vec<f64>> = agents.iter().map(|a| norm.apply(&a.obs)).collect();
        let (mu, v) = forward(net, &obs_n)?;
        let mut actions = Vec::with_capacity(n);
        for i in 0..n {
            let mut logp = 0.0;
            let a: Vec<f64> = mu[i]
                .iter()
                .zip(&log_std)
                .map(|(m, ls)| {
                    let z = closedloop_core::seed::standard_normal(&mut rngs[i]);
                    logp += -0.5 * z * z - ls - HALF_LOG_2PI;
                    m + ls.exp() * z
                })
                .collect();
            let AgentSteps(o, r, ac, lp) = &mut per_agent[i];
            o.push(obs_n[i].clone());
            r.push(agents[i].obs.clone());
            ac.push(a.clone());
            lp.push(logp);
            // The value of this state is the previous step's bootstrap, unless that step
            // ended its episode (then its bootstrap was set when it ended).
            if let Some(last) = segs[i].episode_end.last()
                && !last
            {
                let t = segs[i].next_values.len() - 1;
                segs[i].next_values[t] = v[i];
            }
            segs[i].values.push(v[i]);
            actions.push(a);
        }
        let results: Vec<Result<closedloop_core::Step, RlError>> = envs
            .par_iter_mut()
            .zip(actions.par_iter())
            .map(|(env, a)| Ok(env.step(a)?))
            .collect();
        let mut truncated = Vec::new();
        for (i, res) in results.into_iter().enumerate() {
            let step = res?;
            let seg = &mut segs[i];
            seg.rewards.push(step.reward);
            seg.next_values.push(0.0);
            seg.terminal.push(step.outcome == Outcome::Terminated);
            seg.episode_end.push(step.outcome.is_done());
            let ag = &mut agents[i];
            ag.episode_return += step.reward;
            ag.episode_len += 1;
            if step.outcome.is_done() {
                batch.episode_returns.push(ag.episode_return);
                batch.episode_lengths.push(ag.episode_len);
                batch.episode_success.push(step.info.success);
                if step.outcome == Outcome::Truncated {
                    truncated.push((i, norm.apply(&step.obs)));
                }
                ag.obs = envs[i].reset(reset_seed(seed, i, ag.episodes))?;
                ag.episodes += 1;
                ag.episode_return = 0.0;
                ag.episode_len = 0;
            } else {
                ag.obs = step.obs;
            }
        }
        if !truncated.is_empty() {
            let final_obs: Vec<Vec<f64>> = truncated.iter().map(|(_, o)| o.clone()).collect();
            let (_, vf) = forward(net, &final_obs)?;
            for ((i, _), v) in truncated.iter().zip(vf) {
                let t = segs[*i].next_values.len() - 1;
                segs[*i].next_values[t] = v;
            }
        }
    }
    // Bootstrap the segments' open ends from the current observations.
    let obs_n: Vec<Vec<f64>> = agents.iter().map(|a| norm.apply(&a.obs)).collect();
    let (_, v_end) = forward(net, &obs_n)?;
    for (i, seg) in segs.iter_mut().enumerate() {
        if seg.episode_end.last() == Some(&false) {
            let t = seg.next_values.len() - 1;
            seg.next_values[t] = v_end[i];
        }
        // A segment's end is an episode boundary for GAE's running sum.
        let (adv, ret) = gae(seg, gamma, lambda);
        let AgentSteps(o, r, a, lp) = std::mem::take(&mut per_agent[i]);
        batch.obs.extend(o);
        batch.raw_obs.extend(r);
        batch.actions.extend(a);
        batch.log_probs.extend(lp);
        batch.advantages.extend(adv);
        batch.returns.extend(ret);
    }
    Ok(batch)
}
