//! Domain randomisation as an [`Env`]: every `reset(seed)` draws ξ ~ p_φ (from that seed)
//! and rebuilds the scene's private model with ξ's overrides, so PPO's many agents see a
//! fresh simulated world per episode (thesis Eq. 7.1, Sec. 7.3.1). The draw is clipped to the
//! valid ranges; a draw whose model cannot be built or reset is redrawn (up to 10 times) and
//! counted, and a draw that diverges mid-episode ends its episode (truncated) and is counted.

use crate::Sim2RealError;
use crate::distribution::ParamDistribution;
use crate::params::ParamSpace;
use crate::policy::MeanPolicy;
use closedloop_core::{CoreError, Env, EnvSpec, EnvState, Outcome, Step, StepInfo, rng_from_seed};
use closedloop_nets::Backend;
use closedloop_rl::{IterationStats, Ppo, PpoConfig};
use closedloop_sim::{MujocoEnv, Override, Scene};
use std::sync::Arc;

/// What the randomised env samples from.
#[derive(Debug, Clone)]
pub struct Randomization {
    /// The scene.
    pub scene: Scene,
    /// The parameter space.
    pub space: ParamSpace,
    /// p_φ(ξ).
    pub distribution: ParamDistribution,
    /// Overrides applied before ξ's (fixed modelling choices).
    pub fixed: Vec<Override>,
}

impl Randomization {
    /// The full override list for ξ: the fixed overrides, then ξ's.
    pub fn overrides(&self, xi: &[f64]) -> Result<Vec<Override>, Sim2RealError> {
        let mut o = self.fixed.clone();
        o.extend(self.space.overrides(xi)?);
        Ok(o)
    }
}

/// An env that re-randomises its parameters on every reset.
pub struct RandomizedEnv {
    source: Arc<Randomization>,
    env: MujocoEnv,
    spec: EnvSpec,
    xi: Vec<f64>,
    redraws: usize,
    diverged: usize,
    last_obs: Vec<f64>,
}

const SALT: u64 = 0x5157_0a7e_d1ce_f00d;

impl RandomizedEnv {
    /// An env over `source`, starting at the distribution's mean (clipped).
    pub fn new(source: Arc<Randomization>) -> Result<Self, Sim2RealError> {
        let xi = source.space.clip(&source.distribution.mean);
        let env = MujocoEnv::new(&source.scene, &source.overrides(&xi)?)?;
        let spec = env.spec().clone();
        Ok(Self {
            source,
            env,
            spec,
            xi,
            redraws: 0,
            diverged: 0,
            last_obs: Vec::new(),
        })
    }

    /// ξ of the current episode.
    pub fn xi(&self) -> &[f64] {
        &self.xi
    }

    /// Draws that had to be redrawn so far.
    pub fn redraws(&self) -> usize {
        self.redraws
    }

    /// Episodes cut short because their draw diverged mid-episode.
    pub fn diverged(&self) -> usize {
        self.diverged
    }

    /// The current episode's simulator env.
    pub fn inner(&self) -> &MujocoEnv {
        &self.env
    }
}

impl Env for RandomizedEnv {
    fn spec(&self) -> &EnvSpec {
        &self.spec
    }

    fn reset(&mut self, seed: u64) -> Result<Vec<f64>, CoreError> {
        let mut rng = rng_from_seed(seed ^ SALT);
        let src = Arc::clone(&self.source);
        let mut last = None;
        for _ in 0..10 {
            let xi = src.distribution.sample(&src.space, 1, &mut rng).remove(0);
            let built = src
                .overrides(&xi)
                .map_err(|e| e.to_string())
                .and_then(|o| MujocoEnv::new(&src.scene, &o).map_err(|e| e.to_string()));
            match built {
                Ok(mut env) => match env.reset(seed) {
                    Ok(obs) => {
                        self.env = env;
                        self.xi = xi;
                        self.last_obs.clone_from(&obs);
                        return Ok(obs);
                    }
                    Err(e) => last = Some(e.to_string()),
                },
                Err(e) => last = Some(e),
            }
            self.redraws += 1;
        }
        Err(CoreError::Simulator(format!(
            "10 parameter draws in a row could not be simulated; last: {}",
            last.unwrap_or_default()
        )))
    }

    /// A step of the current draw. A draw whose simulation diverges mid-episode (an extreme
    /// ξ from a wide distribution) ends that episode as if its time were up — truncated at
    /// the last finite observation with zero reward, so learners bootstrap from it and a
    /// blow-up is neither a reward nor a penalty — and is counted in [`Self::diverged`];
    /// the next reset draws again.
    fn step(&mut self, action: &[f64]) -> Result<Step, CoreError> {
        match self.env.step(action) {
            Err(CoreError::Diverged { .. }) => {
                self.diverged += 1;
                Ok(Step {
                    obs: self.last_obs.clone(),
                    reward: 0.0,
                    outcome: Outcome::Truncated,
                    info: StepInfo::default(),
                })
            }
            Ok(step) => {
                self.last_obs.clone_from(&step.obs);
                Ok(step)
            }
            Err(e) => Err(e),
        }
    }

    fn get_state(&self) -> EnvState {
        self.env.get_state()
    }

    fn set_state(&mut self, state: &EnvState) -> Result<(), CoreError> {
        self.env.set_state(state)
    }

    fn observe(&self) -> Vec<f64> {
        self.env.observe()
    }
}

/// What [`train_randomized`] returns.
pub struct Trained {
    /// The policy after the last iteration (mean action).
    pub policy: MeanPolicy,
    /// Every PPO iteration's statistics.
    pub stats: Vec<IterationStats>,
    /// Parameter draws that had to be redrawn.
    pub redraws: usize,
    /// Episodes cut short because their draw diverged mid-episode.
    pub diverged: usize,
}

/// PPO (`cfg.agents` randomised envs) for `iterations` iterations on `source`, warm-started
/// from `warm` if given (Sec. 7.4.3); `on_iteration` sees each iteration's statistics.
pub fn train_randomized(
    source: Arc<Randomization>,
    cfg: PpoConfig,
    warm: Option<&MeanPolicy>,
    iterations: usize,
    on_iteration: &mut dyn FnMut(usize, &IterationStats),
) -> Result<Trained, Sim2RealError> {
    let mut envs: Vec<RandomizedEnv> = (0..cfg.agents.max(1))
        .map(|_| RandomizedEnv::new(Arc::clone(&source)))
        .collect::<Result<_, _>>()?;
    let spec = envs[0].spec().clone();
    let mut ppo = Ppo::new(
        cfg,
        spec.observation.dim(),
        spec.action.dim(),
        Backend::Flex,
    )?;
    if let Some(p) = warm {
        ppo.warm_start(&p.model, p.normalizer.clone())?;
    }
    let mut stats = Vec::with_capacity(iterations);
    for i in 0..iterations {
        let s = ppo.iteration(&mut envs)?;
        on_iteration(i, &s);
        stats.push(s);
    }
    Ok(Trained {
        policy: MeanPolicy {
            model: ppo.model(),
            normalizer: ppo.normalizer().clone(),
        },
        stats,
        redraws: envs.iter().map(RandomizedEnv::redraws).sum(),
        diverged: envs.iter().map(RandomizedEnv::diverged).sum(),
    })
}
