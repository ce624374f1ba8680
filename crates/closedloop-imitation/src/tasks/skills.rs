//! What evaluation needs of a multi-skill task (thesis Sec. 6.6): every skill's reward
//! for the step just taken (so one rollout is scored under each expert's reward, as in
//! Fig. 6.5), which skill — if any — the episode achieved (the targets covered of
//! Fig. 6.3), and a point to plot (the reacher's fingertip). It does not act.

use closedloop_core::Env;

/// A task with several skills.
pub trait SkillTask: Env {
    /// Number of skills.
    fn skills(&self) -> usize;
    /// Each skill's reward for the last step, which applied `action`.
    fn skill_rewards(&self, action: &[f64]) -> Vec<f64>;
    /// The skill the current state achieves (evaluated at the episode's end).
    fn achieved(&self) -> Option<usize>;
    /// A point of the current state for plots (the reacher's fingertip, m).
    fn point(&self) -> Vec<f64>;
}
