//! `closedloop-imitation`: multi-modal imitation learning with the intention GAN (thesis
//! ch. 6) — the learning parts that sit between the networks (closedloop-nets) and the
//! generator's policy optimiser (closedloop-rl's TRPO / PPO).
//!
//! - [`batch`]: state-action pairs and their standardised [s, a] rows.
//! - [`latent`]: the latent intention i ~ p(i), categorical with k values or continuous
//!   uniform in [−1, 1]^d, parsed from `categorical:K` / `continuous[:D]`.
//! - [`latent_env`]: the generator's env — a task with the episode's intention in its
//!   observation, its (s, a, i) recorded and its reward from a shared slot.
//! - [`fitting`]: the network size and Adam schedule both judges are fitted with.
//! - [`noise`]: the instance noise on the discriminator's inputs and its annealing
//!   (Sec. 6.5).
//! - [`discriminator`]: GAIL's discriminator D(s, a) (Eq. 6.2) trained by Adam on expert
//!   and generator pairs, with its accuracies (the collapse diagnostic of Sec. 6.5).
//! - [`discriminator_io`]: the discriminator as a checkpoint folder, loaded only for a
//!   task of its own widths.
//! - [`intention`]: the intention predictor p(i | s, a) trained on generator samples, with
//!   its loss (the other diagnostic of Sec. 6.5).
//! - [`reward`]: the generator's reward of Eq. 6.9, log D + λ_I log p(i | s, a), in either
//!   sign convention of the discriminator term.
//!
//! - [`scorer`]: that reward as the envs read it, from a snapshot after each update.
//! - [`gan`]: the loop — a PPO or TRPO generator, discriminator and predictor updates, a
//!   new reward — stepped by [`gan::GanRun`].
//! - [`tasks`]: the reacher with k targets (skill j: reach target j), the Walker-2D (run
//!   forward, run backward, jump), the gripper-pusher (grasp, push when grasped, each
//!   from its own start), the [`tasks::SkillTask`] interface evaluation needs and
//!   [`tasks::ImitationTask`], any of them chosen at run time.
//! - [`expert`]: one PPO expert per skill on the task's own reward.
//! - [`demos`]: the experts' rollouts pooled, shuffled and unlabelled (provenance kept for
//!   evaluation only); [`demo_io`]: as a LeRobot dataset.
//! - [`evaluate`]: per-intention rollouts scored under every skill's reward; [`metrics`]:
//!   targets covered (by index and per test reset), mutual information, expert-normalised
//!   returns, path separation.
//! - [`switching`]: Fig. 6.6's test — grasp with one policy, switch to another once the
//!   block is held, and see whether it reaches the goal.
//!
//! It does not hold the humanoid (the stretch goal); only [`demo_io`] and
//! [`discriminator_io`] touch files.

pub mod batch;
pub mod demo_io;
pub mod demos;
pub mod discriminator;
pub mod discriminator_io;
pub mod error;
pub mod evaluate;
pub mod expert;
pub mod fitting;
pub mod gan;
pub mod intention;
pub mod latent;
pub mod latent_env;
pub mod metrics;
pub mod noise;
pub mod resume;
pub mod reward;
pub mod scorer;
pub mod switching;
pub mod tasks;

pub use error::ImitationError;

#[cfg(test)]
mod demos_tests;
#[cfg(test)]
mod gan_tests;
