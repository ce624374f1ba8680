//! Rollouts of a stochastic controller from one fixed condition, with their noise.
//!
//! States are the environment's observations x_0..x_T (T+1 of them), actions u_0..u_{T-1}
//! as commanded or as applied (clipped to the action space, [`ActionRecord`]), ε_0..ε_{T-1} the standard-normal draws behind
//! each action, and stage costs c_0..c_T from a [`ResolvedCost`]:
//! c_t = l_state(x_t; t−1)·[t ≥ 1] + w_u(t)‖u_t‖² for t < T and c_T = l_state(x_T; T−1), so
//! that Σ_t c_t is exactly minus the episode's reward (the reward of step t is measured on
//! the state after it).

use crate::TrajError;
use crate::cost::StageCost;
use crate::noise::Noise;
use closedloop_core::{Env, EnvState, ResolvedCost, SeedSeq, rng_from_seed};
use nalgebra::DVector;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// A fixed task instance: `reset(seed)`, then `state` if given (e.g. the thesis' hand-placed
/// gripper-pusher conditions).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Condition {
    /// Reset seed.
    pub seed: u64,
    /// State restored after the reset.
    pub state: Option<EnvState>,
}

impl Condition {
    /// The condition `reset(seed)` draws.
    pub fn from_seed(seed: u64) -> Self {
        Self { seed, state: None }
    }

    /// Resets `env` into this condition; returns the first observation.
    pub fn reset<E: Env + ?Sized>(&self, env: &mut E) -> Result<Vec<f64>, TrajError> {
        let obs = env.reset(self.seed)?;
        match &self.state {
            None => Ok(obs),
            Some(s) => {
                env.set_state(s)?;
                Ok(env.observe())
            }
        }
    }
}

/// A stochastic time-indexed policy that draws its noise from the caller: the action at
/// step `t` in state `x` for standard-normal noise `eps` (length [`NoisyPolicy::du`]).
pub trait NoisyPolicy: Sync {
    /// Action dimension.
    fn du(&self) -> usize;
    /// The action.
    fn act(&self, t: usize, x: &[f64], eps: &[f64]) -> Vec<f64>;
}

impl NoisyPolicy for crate::Tvlg {
    fn du(&self) -> usize {
        crate::Tvlg::du(self)
    }
    fn act(&self, t: usize, x: &[f64], eps: &[f64]) -> Vec<f64> {
        self.action(t, x, eps).as_slice().to_vec()
    }
}

/// N rollouts of T steps from one condition.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Samples {
    /// States, [N][T+1], each dx.
    pub x: Vec<Vec<DVector<f64>>>,
    /// Applied actions, [N][T], each du.
    pub u: Vec<Vec<DVector<f64>>>,
    /// Noise behind the actions, [N][T], each du.
    pub noise: Vec<Vec<DVector<f64>>>,
    /// Stage costs, [N][T+1] (the last is the terminal cost).
    pub cost: Vec<Vec<f64>>,
    /// The env's success flag after each rollout's last step, [N] (empty for samples not
    /// made by [`sample`]).
    #[serde(default)]
    pub success: Vec<bool>,
}

impl Samples {
    /// Number of rollouts N.
    pub fn len(&self) -> usize {
        self.x.len()
    }
    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }
    /// Horizon T.
    pub fn horizon(&self) -> usize {
        self.u.first().map_or(0, Vec::len)
    }
    /// State dimension.
    pub fn dx(&self) -> usize {
        self.x
            .first()
            .and_then(|r| r.first())
            .map_or(0, |v| v.len())
    }
    /// Action dimension.
    pub fn du(&self) -> usize {
        self.u
            .first()
            .and_then(|r| r.first())
            .map_or(0, |v| v.len())
    }
    /// Total cost of each rollout.
    pub fn totals(&self) -> Vec<f64> {
        self.cost.iter().map(|c| c.iter().sum()).collect()
    }
    /// Mean total cost.
    pub fn mean_total(&self) -> f64 {
        let t = self.totals();
        t.iter().sum::<f64>() / t.len().max(1) as f64
    }
    /// Cost-to-go S_{i,t} = Σ_{j ≥ t} c_{i,j}, [N][T+1].
    pub fn cost_to_go(&self) -> Vec<Vec<f64>> {
        cost_to_go(&self.cost)
    }

    /// Stage costs of states `x` and actions `u` under `cost` (layout as in the module doc,
    /// the one [`StageCost`] defines).
    pub fn stage_costs(cost: &dyn StageCost, x: &[DVector<f64>], u: &[DVector<f64>]) -> Vec<f64> {
        let t_max = u.len();
        (0..=t_max)
            .map(|t| cost.value(t, x[t].as_slice(), u.get(t).map(|v| v.as_slice())))
            .collect()
    }

    /// Checks that every state and cost is finite.
    pub fn check_finite(&self) -> Result<(), TrajError> {
        for (i, (xs, cs)) in self.x.iter().zip(&self.cost).enumerate() {
            if let Some(t) = xs.iter().position(|x| x.iter().any(|v| !v.is_finite())) {
                return Err(TrajError::NonFinite {
                    what: "state",
                    sample: i,
                    step: t,
                });
            }
            if let Some(t) = cs.iter().position(|c| !c.is_finite()) {
                return Err(TrajError::NonFinite {
                    what: "cost",
                    sample: i,
                    step: t,
                });
            }
        }
        Ok(())
    }
}

/// Reverse cumulative sums of each row.
pub fn cost_to_go(cost: &[Vec<f64>]) -> Vec<Vec<f64>> {
    cost.iter()
        .map(|c| {
            let mut s = vec![0.0; c.len()];
            let mut acc = 0.0;
            for t in (0..c.len()).rev() {
                acc += c[t];
                s[t] = acc;
            }
            s
        })
        .collect()
}

/// Runs `n` rollouts of `policy` from `condition`, spread over `envs` (one thread each).
/// Which action a rollout records: the controller's command or what the env applied after
/// clipping it to the action space.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ActionRecord {
    /// The controller's output, before the env clips it (the reference implementation
    /// stores these: the TVLG's Gaussian, its KL bound, PI2's re-weighting and the fitted
    /// dynamics then all live in the one action space the controller acts in, and the
    /// dynamics absorb the saturation).
    #[default]
    Commanded,
    /// The clipped action the simulator received.
    Applied,
}

/// Rollout i draws its noise from child seed i of `seed`; the result does not depend on
/// the number of envs. Records the applied (clipped) actions; [`sample_with`] chooses.
pub fn sample<E: Env + Send>(
    envs: &mut [E],
    policy: &dyn NoisyPolicy,
    condition: &Condition,
    n: usize,
    horizon: usize,
    cost: &ResolvedCost,
    seed: u64,
) -> Result<Samples, TrajError> {
    sample_with(
        envs,
        policy,
        condition,
        n,
        horizon,
        cost,
        seed,
        ActionRecord::Applied,
        Noise::White,
    )
}

/// As [`sample`], recording the actions as `record` says, with `noise`'s draws.
#[allow(clippy::too_many_arguments)]
pub fn sample_with<E: Env + Send>(
    envs: &mut [E],
    policy: &dyn NoisyPolicy,
    condition: &Condition,
    n: usize,
    horizon: usize,
    cost: &ResolvedCost,
    seed: u64,
    record: ActionRecord,
    noise: Noise,
) -> Result<Samples, TrajError> {
    if envs.is_empty() {
        return Err(TrajError::Config("no environments to sample with".into()));
    }
    let seeds = SeedSeq::new(seed);
    let rollouts = over_envs(envs, n, |env, i| {
        rollout(
            env,
            policy,
            condition,
            horizon,
            cost,
            i,
            seeds.child(i as u64),
            record,
            noise,
        )
    })?;
    let mut out = Samples {
        x: Vec::with_capacity(n),
        u: Vec::with_capacity(n),
        noise: Vec::with_capacity(n),
        cost: Vec::with_capacity(n),
        success: Vec::with_capacity(n),
    };
    for (x, u, noise, c, ok) in rollouts {
        out.x.push(x);
        out.u.push(u);
        out.noise.push(noise);
        out.cost.push(c);
        out.success.push(ok);
    }
    out.check_finite()?;
    Ok(out)
}

/// Runs `job(env, i)` for i in 0..n, in contiguous blocks of indices, one block per env in
/// parallel; results come back in index order, so they do not depend on the number of envs.
/// `envs` must not be empty.
pub(crate) fn over_envs<E, T, F>(envs: &mut [E], n: usize, job: F) -> Result<Vec<T>, TrajError>
where
    E: Send,
    T: Send,
    F: Fn(&mut E, usize) -> Result<T, TrajError> + Sync,
{
    let workers = envs.len().min(n).max(1);
    let per = n.div_ceil(workers);
    let blocks: Vec<Result<Vec<T>, TrajError>> = envs[..workers]
        .par_iter_mut()
        .enumerate()
        .map(|(w, env)| {
            (w * per..((w + 1) * per).min(n))
                .map(|i| job(env, i))
                .collect()
        })
        .collect();
    let mut out = Vec::with_capacity(n);
    for b in blocks {
        out.extend(b?);
    }
    Ok(out)
}

type Rollout = (
    Vec<DVector<f64>>,
    Vec<DVector<f64>>,
    Vec<DVector<f64>>,
    Vec<f64>,
    bool,
);

#[allow(clippy::too_many_arguments)]
fn rollout<E: Env>(
    env: &mut E,
    policy: &dyn NoisyPolicy,
    condition: &Condition,
    horizon: usize,
    cost: &ResolvedCost,
    index: usize,
    seed: u64,
    record: ActionRecord,
    noise: Noise,
) -> Result<Rollout, TrajError> {
    let mut rng = rng_from_seed(seed);
    let draws = noise.draw(&mut rng, horizon, policy.du());
    let space = env.spec().action.clone();
    let mut obs = condition.reset(env)?;
    let mut xs = vec![DVector::from_column_slice(&obs)];
    let (mut us, mut es) = (Vec::with_capacity(horizon), Vec::with_capacity(horizon));
    let mut success = false;
    for t in 0..horizon {
        let eps = draws[t].clone();
        let mut u = policy.act(t, &obs, &eps);
        if u.iter().any(|v| !v.is_finite()) {
            return Err(TrajError::NonFinite {
                what: "action",
                sample: index,
                step: t,
            });
        }
        let mut applied = u.clone();
        space.clip(&mut applied);
        let step = env.step(&applied)?;
        if record == ActionRecord::Applied {
            u = applied;
        }
        obs = step.obs;
        success = step.info.success;
        xs.push(DVector::from_column_slice(&obs));
        us.push(DVector::from_vec(u));
        es.push(DVector::from_vec(eps));
        if step.outcome.is_done() && t + 1 < horizon {
            return Err(TrajError::Config(format!(
                "episode ended at step {} before the horizon {horizon}",
                t + 1
            )));
        }
    }
    let c = Samples::stage_costs(cost, &xs, &us);
    Ok((xs, us, es, c, success))
}
