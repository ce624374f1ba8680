//! `closedloop-repro`: the thesis' experiments as budgeted, seeded runs over the library
//! crates, each written up as a report folder (Markdown + PNG learning curves + JSON).
//!
//! - [`gripper`]: Fig. 3.3 (left) / A.2 — PI2 vs LQR-FLM vs PILQR on the gripper pusher.
//! - [`point_mass`]: Fig. 2.6 — PI-GPS vs PI-GPS-W vs REPS on the point mass.
//! - [`run`]: in-process training runs (shared with `closedloop train traj`).
//! - [`plot`], [`report`], [`budget`]: learning-curve PNGs, report folders, budgets.
//!
//! It holds no algorithm: every number comes from closedloop-traj on closedloop-sim.

pub mod budget;
pub mod error;
pub mod gripper;
pub mod plot;
pub mod point_mass;
pub mod report;
pub mod run;

pub use budget::Budget;
pub use error::ReproError;
pub use report::Report;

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
