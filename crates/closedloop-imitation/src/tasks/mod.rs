//! The tasks of chapter 6's experiments, as `Env`s whose reward is one skill's (for
//! training its expert) or none (for the generator, whose reward the discriminator gives).

mod reacher;
mod skills;

pub use reacher::{MultiReacher, MultiReacherConfig};
pub use skills::SkillTask;

#[cfg(test)]
mod tests;
