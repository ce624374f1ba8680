//! The tasks of chapter 6's experiments, as `Env`s whose reward is one skill's (for
//! training its expert) or none (for the generator, whose reward the discriminator gives):
//! the reacher with k targets and the Walker-2D with three skills, and [`ImitationTask`]
//! to choose between them at run time.

mod any;
mod reacher;
mod skills;
mod walker;

pub use any::ImitationTask;
pub use reacher::{MultiReacher, MultiReacherConfig};
pub use skills::SkillTask;
pub use walker::{WALKER_SKILLS, Walker, WalkerConfig};

#[cfg(test)]
mod tests;
