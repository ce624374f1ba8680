//! The tasks of chapter 6's experiments, as `Env`s whose reward is one skill's (for
//! training its expert) or none (for the generator, whose reward the discriminator gives):
//! the reacher with k targets, the Walker-2D with three skills, the gripper-pusher's
//! grasp and push-when-grasped, and [`ImitationTask`] to choose between them at run time.

mod any;
mod grasp_push;
mod reacher;
mod skills;
mod walker;

pub use any::ImitationTask;
pub use grasp_push::{GRASP_PUSH_SKILLS, GraspPush, GraspPushConfig};
pub use reacher::{MultiReacher, MultiReacherConfig};
pub use skills::SkillTask;
pub use walker::{WALKER_SKILLS, Walker, WalkerConfig};

#[cfg(test)]
mod tests;
