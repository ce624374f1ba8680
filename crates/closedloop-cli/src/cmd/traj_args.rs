//! `train traj`'s settings that override the defaults or the reference implementation's
//! (`--init`, `--prior`, `--actions`, `--step-rule`, `--init-variance`, `--pi2-kl`,
//! `--lqr-kl`, `--lqr-bound`, `--mdgps-step`, `--policy-weights`, `--on-policy`).

use super::train::TrajArgs;
use anyhow::{Context, Result};
use clap::ValueEnum;
use closedloop_traj::TrainConfig;

/// Initial controllers on the command line.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum InitArg {
    /// K = 0, k = 0, C = the initial variance.
    Zero,
    /// The reference's init_lqr (needs a task whose actuators drive observed joints).
    Lqr,
}

/// Dynamics-prior layouts on the command line.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum PriorArg {
    /// One prior per condition.
    PerCondition,
    /// One prior for all conditions.
    Shared,
}

/// Recorded actions on the command line.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum ActionsArg {
    /// The controller's commands.
    Commanded,
    /// The clipped actions applied.
    Applied,
}

/// PILQR step rules on the command line.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum StepRuleArg {
    /// Adapt the LQR step by the residual ratio (the reference's `res_percent`).
    ResPercent,
    /// Keep the LQR step (the reference's `const`).
    Const,
}

/// LQR-FLM KL bounds on the command line.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum LqrBoundArg {
    /// One bound on the trajectory's total KL (the reference's, the default).
    Trajectory,
    /// One bound per time step.
    PerStep,
}

/// MDGPS step rules on the command line.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum MdgpsStepArg {
    /// One step size for all conditions (the reference's, the default).
    Shared,
    /// Each condition its own.
    PerCondition,
}

/// MDGPS policy-fit weightings on the command line.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum PolicyWeightsArg {
    /// By the local controllers' precisions (the reference's, the default).
    Precision,
    /// All samples alike.
    Uniform,
}

/// The command line's explicit settings, applied over the defaults or the reference's.
pub(super) fn apply_overrides(
    c: &mut TrainConfig,
    a: &TrajArgs,
    envs: &[closedloop_sim::MujocoEnv],
) -> Result<()> {
    match a.init {
        Some(InitArg::Zero) => c.init = closedloop_traj::InitController::Zero,
        Some(InitArg::Lqr) if !matches!(c.init, closedloop_traj::InitController::Lqr(_)) => {
            let (positions, velocities) =
                closedloop_repro::reference::actuated_joint_indices(&envs[0])
                    .context("--init lqr")?;
            c.init = closedloop_traj::InitController::Lqr(closedloop_traj::InitLqr {
                variance: c.init_variance,
                ..closedloop_traj::InitLqr::new(
                    closedloop_core::Env::spec(&envs[0]).dt_s,
                    positions,
                    velocities,
                )
            });
        }
        _ => {}
    }
    match a.prior {
        Some(PriorArg::Shared) => c.prior.shared = true,
        Some(PriorArg::PerCondition) => c.prior.shared = false,
        None => {}
    }
    match a.actions {
        Some(ActionsArg::Commanded) => {
            c.actions = closedloop_traj::samples::ActionRecord::Commanded
        }
        Some(ActionsArg::Applied) => c.actions = closedloop_traj::samples::ActionRecord::Applied,
        None => {}
    }
    if let Some(v) = a.init_variance {
        c.init_variance = v;
        if let closedloop_traj::InitController::Lqr(init) = &mut c.init {
            init.variance = v;
        }
    }
    if let Some(v) = a.pi2_kl {
        c.pi2.kl_step = v;
        c.pilqr.pi2.kl_step = v;
    }
    if let Some(v) = a.lqr_kl {
        c.lqr_kl_step = v;
    }
    match a.step_rule {
        Some(StepRuleArg::ResPercent) => {
            c.pilqr.step_rule = closedloop_traj::pilqr::StepRule::ResPercent
        }
        Some(StepRuleArg::Const) => c.pilqr.step_rule = closedloop_traj::pilqr::StepRule::Const,
        None => {}
    }
    match a.policy_weights {
        Some(PolicyWeightsArg::Precision) => {
            c.policy_weights = closedloop_traj::PolicyWeights::Precision
        }
        Some(PolicyWeightsArg::Uniform) => {
            c.policy_weights = closedloop_traj::PolicyWeights::Uniform
        }
        None => {}
    }
    if a.on_policy {
        c.sample_on_policy = true;
    }
    match a.lqr_bound {
        Some(LqrBoundArg::Trajectory) => c.lqr_bound = closedloop_traj::LqrBound::Trajectory,
        Some(LqrBoundArg::PerStep) => c.lqr_bound = closedloop_traj::LqrBound::PerStep,
        None => {}
    }
    match a.mdgps_step {
        Some(MdgpsStepArg::Shared) => c.mdgps_shared_step = true,
        Some(MdgpsStepArg::PerCondition) => c.mdgps_shared_step = false,
        None => {}
    }
    Ok(())
}
