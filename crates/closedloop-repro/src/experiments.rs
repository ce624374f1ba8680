//! The reproductions by CLI name, and dispatch.

use crate::{Budget, Report, ReproError, door, gripper, point_mass, reacher};

/// The experiments by CLI name.
pub const EXPERIMENTS: &[(&str, &str)] = &[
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
];

/// Runs experiment `name`.
pub fn run_experiment(
    name: &str,
    budget: Budget,
    seed: u64,
    threads: usize,
    progress: &dyn Fn(&str),
) -> Result<Report, ReproError> {
    match name {
        "fig3.3-gripper" => gripper::run(budget, seed, threads, progress),
        "fig2.6-point-mass" => point_mass::run(budget, seed, threads, progress),
        "fig3.3-reacher" => reacher::run(budget, seed, threads, progress),
        "fig3.4-door" => door::run(budget, seed, threads, progress),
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
