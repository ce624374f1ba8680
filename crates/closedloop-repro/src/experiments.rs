//! The reproductions by CLI name, and dispatch.

use crate::tcn_imitation::PouringOptions;
use crate::{
    Budget, Report, ReproError, adaptation, door, drawer_dr, drawer_simopt, generalisation,
    gripper, point_mass, reacher, swing_peg,
};
use closedloop_tactile::InputSource;

/// The experiments by CLI name.
pub const EXPERIMENTS: &[(&str, &str)] = &[
    (
        "fig2.4-adaptation",
        "Fig. 2.4: PI2 vs LQR-FLM adapting a demonstration to a displaced door / bottle",
    ),
    (
        "fig2.7-door",
        "Fig. 2.7 left: visuomotor door opening, global policy sampling vs local sampling",
    ),
    (
        "fig2.7-pickplace",
        "Fig. 2.7 right: visuomotor pick-and-place, global policy sampling vs local sampling",
    ),
    (
        "fig3.3-gripper",
        "Fig. 3.3 left / A.2: PI2 vs LQR-FLM vs PILQR, gripper pusher",
    ),
    (
        "fig2.6-point-mass",
        "Fig. 2.6: PI-GPS vs PI-GPS-W vs REPS, point mass",
    ),
    (
        "fig3.3-reacher",
        "Fig. 3.3 right: MDGPS with LQR-FLM / PILQR / PI2 vs PPO / TRPO, reacher",
    ),
    (
        "fig3.4-door",
        "Fig. 3.4 left: MDGPS with PILQR / LQR-FLM / PI2, door opening",
    ),
    (
        "fig7.4-drawer-dr",
        "Fig. 7.4 left: domain randomisation of the cabinet position, σ 2-10 cm, drawer opening",
    ),
    (
        "fig7.4-drawer-simopt",
        "Sec. 7.4.3-7.4.5 / Fig. 7.4 right, 7.5: SimOpt with the real cabinet 15 / 22 cm away; closed vs open loop",
    ),
    (
        "fig7.7-swing-peg",
        "Sec. 7.4.4 / Fig. 7.6 left, 7.7: SimOpt on swing-peg-in-hole against perturbed rope and robot, covariance heat maps",
    ),
    (
        "fig5.6-pouring",
        "Fig. 5.6: pouring from one third-person video, PILQR on TCN rewards (mv / sv TCN, shuffle & learn, untrained, pixels)",
    ),
    (
        "fig6.3-reacher",
        "Figs. 6.3-6.4: intention GAN vs no intention cost, categorical and continuous latents, reacher with 2 / 4 targets",
    ),
    (
        "fig6.4-one-target",
        "Fig. 6.4 right: one target reached in two ways by two intentions, with / without the intention cost (heat maps, path separation)",
    ),
    (
        "fig6.5-walker",
        "Fig. 6.5 top: Walker-2D run forward / run backward / jump from one unlabelled demonstration set, intention GAN vs no intention cost",
    ),
    (
        "fig6.6-gripper",
        "Fig. 6.6: gripper-pusher grasp and push-when-grasped options from one unlabelled demonstration set; grasp, switch the intention, push",
    ),
    (
        "table4.1-regrasp",
        "Sec. 4.5 / Fig. 4.4 / Table 4.1: grasp-stability SVM on ST-HMP, REPS regrasping, general policy, simulated three-finger hand",
    ),
    (
        "table4.1-regrasp-state",
        "table4.1-regrasp with the regrasp policies reading the principal components of the standardised force-torque / finger-angle part of the descriptor instead of the whole descriptor",
    ),
    (
        "table5.4-pose",
        "Table 5.4: pose imitation by self-regression (Self, Human, TC+Self, TC+Human, TC+Human+Self vs mean / random poses)",
    ),
    (
        "tcn-tables",
        "Tables 5.1-5.3: multi-view TCN vs single-view TCN vs shuffle & learn vs baselines, pouring alignment and attribute classification",
    ),
];

/// The experiments that have a `--scene ref` variant on a scene rebuilt from the author's
/// reference models.
pub const REFERENCE_VARIANTS: &[&str] = &["fig3.3-gripper", "fig3.3-reacher", "fig3.4-door"];

/// Which scene an experiment runs on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SceneChoice {
    /// The project's own scene (the default).
    #[default]
    Project,
    /// The scene rebuilt from the reference implementation's model, with its settings.
    Reference,
}

/// Runs experiment `name`. `out` is the report folder; experiments that export trained
/// models (tcn-tables: its selected TCN checkpoints) write them under `out/checkpoints/`.
/// `pouring` holds fig5.6-pouring's options (trained TCNs to load instead of training
/// its own, the reward's normalisation); the other experiments refuse them.
/// `scene` picks the reference-scene variant where one exists ([`REFERENCE_VARIANTS`]).
#[allow(clippy::too_many_arguments)]
pub fn run_experiment(
    name: &str,
    budget: Budget,
    seed: u64,
    threads: usize,
    out: &std::path::Path,
    pouring: &PouringOptions,
    scene: SceneChoice,
    progress: &dyn Fn(&str),
) -> Result<Report, ReproError> {
    if scene == SceneChoice::Reference {
        return match name {
            "fig3.3-gripper" => crate::ref_tvlg::run(
                &crate::gripper_ref::GRIPPER_REF,
                budget,
                seed,
                threads,
                progress,
            ),
            "fig3.3-reacher" => reacher::run(budget, seed, threads, "reacher_ref_v1", progress),
            "fig3.4-door" => {
                crate::ref_tvlg::run(&crate::door_ref::DOOR_REF, budget, seed, threads, progress)
            }
            _ => Err(ReproError::Usage(format!(
                "experiment '{name}' has no reference scene (--scene ref is available for: {})",
                REFERENCE_VARIANTS.join(", ")
            ))),
        };
    }
    if let Some(flag) = pouring.flag_given().filter(|_| name != "fig5.6-pouring") {
        return Err(ReproError::Usage(format!(
            "{flag} is read only by fig5.6-pouring, not by '{name}'"
        )));
    }
    match name {
        "fig2.4-adaptation" => adaptation::run(budget, seed, threads, progress),
        "fig2.7-door" => generalisation::run("arm7_door_v1", budget, seed, threads, progress),
        "fig2.7-pickplace" => {
            generalisation::run("arm7_pickplace_v1", budget, seed, threads, progress)
        }
        "fig3.3-gripper" => gripper::run(budget, seed, threads, progress),
        "fig2.6-point-mass" => point_mass::run(budget, seed, threads, progress),
        "fig3.3-reacher" => reacher::run(budget, seed, threads, "reacher_v1", progress),
        "fig3.4-door" => door::run(budget, seed, threads, progress),
        "fig7.4-drawer-dr" => drawer_dr::run(budget, seed, threads, progress),
        "fig7.4-drawer-simopt" => drawer_simopt::run(budget, seed, threads, progress),
        "fig7.7-swing-peg" => swing_peg::run(budget, seed, threads, progress),
        "fig5.6-pouring" => crate::tcn_imitation::run(budget, seed, threads, pouring, progress),
        "fig6.3-reacher" => crate::imitation_reacher::run(budget, seed, threads, progress),
        "fig6.4-one-target" => crate::imitation_single::run(budget, seed, threads, progress),
        "fig6.5-walker" => crate::imitation_walker::run(budget, seed, progress),
        "fig6.6-gripper" => crate::imitation_gripper::run(budget, seed, progress),
        "table4.1-regrasp" => {
            crate::tactile_regrasp::run(budget, seed, threads, InputSource::Descriptor, progress)
        }
        "table4.1-regrasp-state" => {
            crate::tactile_regrasp::run(budget, seed, threads, InputSource::State, progress)
        }
        "table5.4-pose" => crate::tcn_pose::run(budget, seed, threads, progress),
        "tcn-tables" => {
            crate::tcn_tables::run(budget, seed, threads, &out.join("checkpoints"), progress)
        }
        other => Err(ReproError::Usage(format!(
            "unknown experiment '{other}'; known: {}",
            EXPERIMENTS
                .iter()
                .map(|(n, _)| *n)
                .collect::<Vec<_>>()
                .join(", ")
        ))),
    }
}
