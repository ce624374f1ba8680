//! `closedloop-repro`: the thesis' experiments as budgeted, seeded runs over the library
//! crates, each written up as a report folder (Markdown + PNG learning curves + JSON).
//!
//! - [`adaptation`]: Fig. 2.4 — PI2 vs LQR-FLM adapting a demonstrated trajectory to a
//!   displaced door / bottle.
//! - [`generalisation`] (with [`vision_pretrain`]): Fig. 2.7 — visuomotor policies from
//!   camera images, global policy sampling vs local sampling, door and pick-and-place.
//! - [`gripper`]: Fig. 3.3 (left) / A.2 — PI2 vs LQR-FLM vs PILQR on the gripper pusher;
//!   [`gripper_ref`]: the same on the reference scene with the reference settings.
//! - [`door`]: Fig. 3.4 (left) — MDGPS with PILQR / LQR-FLM / PI2 on door opening;
//!   [`door_ref`]: TVLG PI2 / LQR-FLM / PILQR on the reference door scene.
//! - [`ref_tvlg`]: the TVLG comparison both reference-scene variants share.
//! - [`reacher`]: Fig. 3.3 (right) — MDGPS with LQR-FLM / PILQR / PI2 vs PPO / TRPO on the
//!   reacher ([`reacher_eval`]: its final-distance test measure).
//! - [`point_mass`]: Fig. 2.6 — PI-GPS vs PI-GPS-W vs REPS on the point mass (linear and
//!   MLP global policies).
//! - [`drawer_dr`]: Fig. 7.4 (left) — domain randomisation of the cabinet position.
//! - [`drawer_simopt`]: Sec. 7.4.3–7.4.5 — SimOpt against a shifted cabinet, closed vs open
//!   loop with the handle's x hidden.
//! - [`swing_peg`]: Sec. 7.4.4 / Fig. 7.7 — SimOpt on swing-peg-in-hole against a perturbed
//!   rope and robot, with covariance heat maps.
//! - [`tcn_tables`]: Tables 5.1–5.3 — multi-view vs single-view TCN vs shuffle & learn vs
//!   baselines on rendered multi-view pouring.
//! - [`tcn_imitation`]: Fig. 5.6 — pouring from one video with PILQR on TCN rewards of
//!   different embeddings.
//! - [`tcn_pose`]: Table 5.4 — pose imitation by self-regression through the TCN.
//! - [`imitation_reacher`]: Figs. 6.3–6.4 — the intention GAN with and without its
//!   intention cost, categorical and continuous latents, reacher with 2 / 4 targets;
//!   [`imitation_single`]: Fig. 6.4 right, one target reached in two ways;
//!   [`imitation_split`]: the rule by which two intentions share random targets.
//! - [`imitation_walker`]: Fig. 6.5 — the Walker-2D's three skills, with and without the
//!   intention cost.
//! - [`imitation_gripper`]: Fig. 6.6 — the gripper-pusher's grasping and pushing options,
//!   the intention switched once the block is held.
//! - [`tactile_regrasp`] (with [`tactile_report`]): Sec. 4.5 / Fig. 4.4 / Table 4.1 —
//!   grasp-stability prediction, REPS regrasping and the general policy on the simulated
//!   three-finger hand.
//! - [`tcn_run`]: TCN training runs and evaluation figures (shared with `closedloop train
//!   tcn` / `eval tcn`).
//! - [`visuomotor_budget`]: what each budget means for the visuomotor stages.
//! - [`experiments`]: the registry by CLI name.
//! - `workers`: independent jobs of one experiment (generator variants, TCN and pose training runs)
//!   on worker threads.
//! - [`run`]: in-process training runs (shared with `closedloop train traj`).
//! - [`reference`]: the author's reference settings for the `*_ref_v1` scenes.
//! - [`plot`], [`heatmap`], [`bars`], [`frames`], [`scatter`], [`visits`], [`report`],
//!   [`budget`]: learning-curve, matrix heat-map, bar, camera-frame, scatter and
//!   visitation heat-map PNGs, report folders, budgets.
//!
//! It holds no algorithm: every number comes from closedloop-traj, closedloop-rl and
//! closedloop-sim2real on closedloop-sim.

pub mod adaptation;
pub mod bars;
pub mod budget;
pub mod door;
pub mod door_mdgps;
pub mod door_ref;
pub mod drawer_dr;
pub mod drawer_simopt;
pub mod error;
pub mod experiments;
pub mod frames;
pub mod generalisation;
pub mod gripper;
pub mod gripper_ref;
pub mod heatmap;
pub mod imitation_gripper;
mod imitation_gripper_report;
pub mod imitation_reacher;
mod imitation_report;
mod imitation_runs;
pub mod imitation_single;
pub mod imitation_split;
pub mod imitation_walker;
pub mod plot;
pub mod point_mass;
pub mod reacher;
pub mod reacher_eval;
pub mod ref_tvlg;
pub mod reference;
pub mod report;
pub mod run;
pub mod scatter;
pub mod swing_peg;
pub mod tactile_regrasp;
pub mod tactile_report;
pub mod tcn_imitation;
pub mod tcn_pose;
pub mod tcn_run;
pub mod tcn_tables;
pub mod vision_pretrain;
pub mod visits;
pub mod visuomotor_budget;
mod workers;

#[cfg(test)]
mod state_probe;

pub use budget::Budget;
pub use error::ReproError;
pub use experiments::{EXPERIMENTS, SceneChoice, run_experiment};
pub use report::{Figure, Report};
