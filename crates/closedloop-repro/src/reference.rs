//! The author's reference settings (`cbfinn/gps`, the chapter-3 experiments) for the scenes
//! rebuilt from its models, as one place that turns a [`TrainConfig`] into the reference
//! experiment's: initial controller, KL schedule, PILQR's step rule and PI2 stage, dynamics
//! prior. `closedloop train traj` and the reproductions apply them to `*_ref_v1` scenes;
//! docs/results/reference_audit.md lists each value with its source file.

use crate::ReproError;
use closedloop_core::Env;
use closedloop_sim::MujocoEnv;
use closedloop_traj::pi2::CovarianceUpdate;
use closedloop_traj::pilqr::StepRule;
use closedloop_traj::{InitController, InitLqr, TrainConfig};

/// The scenes that have reference settings. (`reacher_ref_v1` has none: the reference
/// repository holds no hyperparameters for its state-based reacher, so the project's
/// defaults apply there.)
pub const REFERENCE_SCENES: [&str; 2] = ["gripper_pusher_ref_v1", "door_ref_v1"];

/// State indices of each actuated joint's position and velocity in the observation
/// (`qpos:<joint>`, `qvel:<joint>` of the joint each motor drives), in actuator order.
pub fn actuated_joint_indices(env: &MujocoEnv) -> Result<(Vec<usize>, Vec<usize>), ReproError> {
    let names = &env.spec().observation.names;
    let find = |n: String| {
        names
            .iter()
            .position(|m| *m == n)
            .ok_or_else(|| ReproError::Usage(format!("the observation has no {n}")))
    };
    let (mut pos, mut vel) = (Vec::new(), Vec::new());
    for a in &env.spec().action.names {
        let a = a.strip_prefix("ctrl:").unwrap_or(a);
        let joint = env
            .motor_joint(a)?
            .ok_or_else(|| ReproError::Usage(format!("actuator {a} drives no joint")))?;
        pos.push(find(format!("qpos:{joint}"))?);
        vel.push(find(format!("qvel:{joint}"))?);
    }
    Ok((pos, vel))
}

/// Applies the reference settings of `env`'s scene to `config`; false (and `config`
/// untouched) when the scene has none.
pub fn apply_reference(env: &MujocoEnv, config: &mut TrainConfig) -> Result<bool, ReproError> {
    let name = env.spec().name.clone();
    if !REFERENCE_SCENES.contains(&name.as_str()) {
        return Ok(false);
    }
    let (positions, velocities) = actuated_joint_indices(env)?;
    // init_var 10 in both experiments, the rest INIT_LG_LQR's defaults.
    let mut init = InitLqr {
        variance: 10.0,
        ..InitLqr::new(env.spec().dt_s, positions, velocities)
    };
    if name == "door_ref_v1" {
        door(config, &mut init);
    } else {
        gripper_pusher(config);
    }
    config.init = InitController::Lqr(init);
    config.pilqr.pi2.covariance = CovarianceUpdate::Damped(10.0);
    config.pilqr.pi2.min_temperature = 1e-3;
    config.dynamics.regularization = 1e-6;
    config.prior.max_clusters = 20;
    config.prior.min_points_per_cluster = 40;
    config.prior.max_rollouts = 20;
    config.prior.strength = 1.0;
    config.prior.shared = false;
    // The reference's initial state variance floor (algorithm.py, `initial_state_var`).
    config.dynamics.min_x0_variance = 1e-6;
    Ok(true)
}

/// experiments/mjc_gripper_pusher_pilqr/hyperparams.py: init_gains 1 / GP_GAINS = 1; the
/// LQR stage's KL step 0.6 → 0.2 under the residual step rule with ALG_PILQR's bounds;
/// the PI2 stage with kl_threshold 1.
fn gripper_pusher(config: &mut TrainConfig) {
    config.pilqr.base_kl_start = 0.6;
    config.pilqr.base_kl_end = 0.2;
    config.pilqr.ratio_decrease = 0.2;
    config.pilqr.ratio_increase = 0.05;
    config.pilqr.min_mult = (0.01, 0.5);
    config.pilqr.max_mult = (10.0, 5.0);
    config.pilqr.pi2.kl_step = 1.0;
}

/// experiments/mjc_door_opening_pilqr/hyperparams.py with algorithm/config.py's
/// ALG_MDGPS_PILQR defaults: init_gains 1 / PR2_GAINS; the LQR stage's KL step 0.4 → 0.2
/// per time step under the 'const' step rule (multipliers stay 1); the PI2 stage (traj_opt
/// PILQR) with kl_threshold 0.5.
fn door(config: &mut TrainConfig, init: &mut InitLqr) {
    init.gains = closedloop_sim::task::PR2_GAINS
        .iter()
        .map(|g| 1.0 / g)
        .collect();
    config.pilqr.base_kl_start = 0.4;
    config.pilqr.base_kl_end = 0.2;
    config.pilqr.step_rule = StepRule::Const;
    config.pilqr.pi2.kl_step = 0.5;
}
