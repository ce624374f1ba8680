//! The tasks of chapter 6's experiments, as `Env`s whose reward is one skill's (for
//! training its expert) or none (for the generator, whose reward the discriminator gives).

mod reacher;

pub use reacher::{MultiReacher, MultiReacherConfig};

#[cfg(test)]
mod tests;
