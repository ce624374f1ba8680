//! The one typed configuration of a trajectory-RL run; its defaults live here only.

use crate::dynamics::{DynamicsConfig, PriorConfig};
use crate::lqr::LqrConfig;
use crate::pi2::Pi2Config;
use crate::pilqr::PilqrConfig;
use crate::reps::RepsConfig;
use serde::{Deserialize, Serialize};

/// The local-policy optimiser.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Hash)]
#[serde(rename_all = "kebab-case")]
pub enum Algo {
    /// LQR-FLM (Sec. 3.3.1).
    Lqr,
    /// PI2 (Sec. 3.3.2).
    Pi2,
    /// PILQR (Algorithm 2).
    Pilqr,
}

/// How MDGPS and global policy sampling linearise the global policy into the TVLG their
/// local steps are bounded against.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, Hash)]
#[serde(rename_all = "kebab-case")]
pub enum Linearization {
    /// ∂π/∂x at each step's mean sampled state ([`crate::policy::linearize`]).
    Jacobian,
    /// Regression of π's outputs on the sampled states under a trajectory-wide prior
    /// ([`crate::policy_fit::linearize_on_samples`], the reference implementation's way).
    /// The default: on the reacher (16 conditions × 3 rollouts, 2×32 MLP) MDGPS-LQR-FLM
    /// ended closer to the targets than with the Jacobian in 6 of 7 paired runs, one tie;
    /// MDGPS-PILQR ended further in 3 of 3 (docs/results/traj_reproductions.md).
    #[default]
    Regression,
}

/// What the global policy is regressed onto after a PI-GPS global-sampling step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, Hash)]
#[serde(rename_all = "kebab-case")]
pub enum GlobalTargets {
    /// The new local controller's mean K_t x + k_t^new at each sampled state: the old
    /// policy's linearisation with PI2's new feed-forward (Algorithm 1 read literally).
    #[default]
    Linearization,
    /// π_old(x) + (k_t^new − k_t^old): the old policy itself shifted by PI2's change of the
    /// feed-forward, so the policy's own non-linear feedback is kept where the linear
    /// regression of π on 10 rollouts would replace it by its residual-laden fit.
    PolicyShift,
}

/// The KL bound of an LQR-FLM step (`Algo::Lqr`; PILQR's LQR stage is always per step).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, Hash)]
#[serde(rename_all = "kebab-case")]
pub enum LqrBound {
    /// One bound on the trajectory's total KL, Σ_t KL_t ≤ T·ε, with one η (the reference's
    /// `TrajOptLQRPython`, `cons_per_step` False, which its LQR-FLM baseline and MDGPS use).
    #[default]
    Trajectory,
    /// KL_t ≤ ε at every step, one η_t each (Appendix A.1.1's per-step form).
    PerStep,
}

/// How MDGPS weights the local controllers' actions when it fits the global policy.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, Hash)]
#[serde(rename_all = "kebab-case")]
pub enum PolicyWeights {
    /// By the local controller's precision C_t⁻¹ (the reference implementation's
    /// `tgt_prc`), and Σ_π = 1 / mean diag(C_t⁻¹) (its `policy_opt.var`): steps where the
    /// controller is sure of its action (late, near the goal) weigh most.
    #[default]
    Precision,
    /// Every (state, action) pair alike, and Σ_π = mean C_t (this project's earlier rule).
    Uniform,
}

/// How samples are drawn and what (if anything) is trained from them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Hash)]
#[serde(rename_all = "kebab-case")]
pub enum Scheme {
    /// Local controllers on fixed conditions, no global policy.
    Local,
    /// MDGPS: local sampling on fixed conditions, local steps constrained against the
    /// global policy, supervised training on the optimised controls (Sec. 3.5).
    Mdgps,
    /// PI-GPS with global policy sampling: new random instances every iteration, rollouts
    /// of the noisy global policy, one PI2 step per instance (Algorithm 1, Sec. 2.4.2).
    GlobalSampling,
    /// PI-GPS-W: as `GlobalSampling`, but the global policy is trained on the sampled
    /// controls weighted by PI2's P_{i,t} (Sec. 2.5.2 baseline).
    GlobalWeighted,
    /// REPS on the global policy's samples: episode weights from the REPS dual, weighted
    /// regression onto the sampled controls (Sec. 2.5.2 baseline).
    GlobalReps,
}

impl Scheme {
    /// Whether the scheme trains a global policy.
    pub fn has_global_policy(self) -> bool {
        self != Scheme::Local
    }
    /// Whether rollouts come from the global policy on fresh instances.
    pub fn samples_globally(self) -> bool {
        matches!(
            self,
            Scheme::GlobalSampling | Scheme::GlobalWeighted | Scheme::GlobalReps
        )
    }
}

/// A trajectory-RL run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrainConfig {
    /// Local optimiser.
    pub algo: Algo,
    /// Sampling / training scheme.
    pub scheme: Scheme,
    /// Rollouts per condition per iteration.
    pub samples: usize,
    /// How the local controllers start (default K = 0, k = 0 with `init_variance`).
    #[serde(default)]
    pub init: crate::InitController,
    /// Initial controller variance (K = 0, k = 0), for every action dimension.
    pub init_variance: f64,
    /// Per-action initial variances; overrides `init_variance` when given (actions with very
    /// different ranges, e.g. joint torques and a gripper opening in metres).
    #[serde(default)]
    pub init_variance_per_action: Option<Vec<f64>>,
    /// Floor of every covariance's eigenvalues.
    pub min_variance: f64,
    /// LQR-FLM base KL step per time step (nats), for `Algo::Lqr`.
    pub lqr_kl_step: f64,
    /// LQR-FLM's KL bound: on the whole trajectory or per step.
    #[serde(default)]
    pub lqr_bound: LqrBound,
    /// LQR-FLM step multiplier bounds.
    pub lqr_step_mult: (f64, f64),
    /// PILQR settings (LQR stage, PI2 stage, step adaptation).
    pub pilqr: PilqrConfig,
    /// PI2 settings for `Algo::Pi2` and the global-sampling schemes.
    pub pi2: Pi2Config,
    /// LQR dual search.
    pub lqr: LqrConfig,
    /// Dynamics regression.
    pub dynamics: DynamicsConfig,
    /// GMM dynamics prior.
    pub prior: PriorConfig,
    /// REPS, for `Scheme::GlobalReps`.
    pub reps: RepsConfig,
    /// MDGPS-PI2: weight of the −log π(u|x) term added to the costs (Sec. 2.4.3).
    pub policy_cost_weight: f64,
    /// MDGPS and global sampling: how the global policy is linearised for the local steps'
    /// KL bound (and, in global sampling, into the controller whose new means π is fitted to).
    #[serde(default)]
    pub policy_linearization: Linearization,
    /// MDGPS: how the supervised step weights the local controllers' actions.
    #[serde(default)]
    pub policy_weights: PolicyWeights,
    /// MDGPS: after the first iteration, roll out the noisy global policy on the training
    /// conditions instead of the local controllers (the reference's `sample_on_policy`,
    /// Montgomery & Levine 2016; its door experiment uses it). The local step then starts
    /// from, and is bounded against, the policy's linearisation on those samples.
    #[serde(default)]
    pub sample_on_policy: bool,
    /// MDGPS-LQR-FLM: adapt the KL step once for all conditions, from the mean over them
    /// of the predicted and actual improvements of the global policy's linearisation (the
    /// reference's `_stepadjust`: "the same step size for all conditions"); false adapts
    /// each condition's step from its own local controller (the local scheme's rule).
    #[serde(default = "yes")]
    pub mdgps_shared_step: bool,
    /// Which actions rollouts record for learning (default: the commanded ones, as the
    /// reference implementation).
    #[serde(default)]
    pub actions: crate::samples::ActionRecord,
    /// Global sampling with PI2: the regression targets.
    #[serde(default)]
    pub global_targets: GlobalTargets,
    /// Earlier fits replayed in every global-policy fit (0: the current iteration's data
    /// only, the thesis; see `trainer::replay`).
    #[serde(default)]
    pub policy_replay: usize,
    /// Exploration noise of the rollouts: white, or smoothed over time as the reference
    /// implementation's agents draw it by default ([`crate::Noise::REFERENCE`]).
    #[serde(default)]
    pub noise: crate::Noise,
    /// Root seed.
    pub seed: u64,
}

impl Default for TrainConfig {
    fn default() -> Self {
        Self {
            algo: Algo::Pilqr,
            scheme: Scheme::Local,
            samples: 20,
            init: crate::InitController::Zero,
            init_variance: 1.0,
            init_variance_per_action: None,
            min_variance: 1e-6,
            lqr_kl_step: 0.2,
            lqr_bound: LqrBound::default(),
            lqr_step_mult: (0.01, 10.0),
            pilqr: PilqrConfig::default(),
            pi2: Pi2Config::default(),
            lqr: LqrConfig::default(),
            dynamics: DynamicsConfig::default(),
            prior: PriorConfig::default(),
            reps: RepsConfig::default(),
            policy_cost_weight: 0.01,
            policy_linearization: Linearization::default(),
            policy_weights: PolicyWeights::default(),
            sample_on_policy: false,
            mdgps_shared_step: true,
            actions: crate::samples::ActionRecord::Commanded,
            noise: crate::Noise::White,
            policy_replay: 0,
            global_targets: GlobalTargets::Linearization,
            seed: 0,
        }
    }
}

fn yes() -> bool {
    true
}

impl TrainConfig {
    /// The initial controller covariance for `du` actions.
    pub fn initial_covariance(
        &self,
        du: usize,
    ) -> Result<nalgebra::DMatrix<f64>, crate::TrajError> {
        match &self.init_variance_per_action {
            None => Ok(nalgebra::DMatrix::identity(du, du) * self.init_variance),
            Some(v) if v.len() == du && v.iter().all(|x| *x > 0.0) => Ok(
                nalgebra::DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(v)),
            ),
            Some(v) => Err(crate::TrajError::Config(format!(
                "init_variance_per_action has {} values (all must be positive) for {du} actions",
                v.len()
            ))),
        }
    }

    /// Checks values a run cannot work with.
    pub fn validate(&self) -> Result<(), crate::TrajError> {
        let bad = |m: &str| Err(crate::TrajError::Config(m.into()));
        if self.samples < 2 {
            return bad("samples per condition must be at least 2");
        }
        // NaN fails `> 0.0` too.
        let positive = |v: f64| v > 0.0;
        if !positive(self.init_variance) || !positive(self.min_variance) {
            return bad("init_variance and min_variance must be positive");
        }
        if !positive(self.lqr_kl_step) || !positive(self.pi2.kl_step) {
            return bad("KL steps must be positive");
        }
        if self.sample_on_policy && self.scheme != Scheme::Mdgps {
            return bad("on-policy sampling is an MDGPS option");
        }
        if self.scheme.samples_globally() && self.algo != Algo::Pi2 {
            return bad("global policy sampling uses PI2 as the local optimiser (Algorithm 1)");
        }
        Ok(())
    }
}
