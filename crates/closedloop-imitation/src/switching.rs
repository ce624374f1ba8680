//! Fig. 6.6's test (thesis Sec. 6.6.3): on the gripper-pusher, act with one policy (the
//! generator with its grasping intention, or the grasp expert) until the block has been
//! held for a few steps, then switch to another (the pushing intention, the push expert)
//! for a fresh episode of steps from that state, and see whether the block reaches the
//! goal. The thesis switches by hand "once the grasping policy has grasped the block"; the
//! rule here is that, computed. It neither trains nor picks the intentions.

use crate::ImitationError;
use crate::demos::Actor;
use crate::tasks::GraspPush;
use closedloop_core::{CoreError, Env};
use serde::{Deserialize, Serialize};

/// When to switch.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SwitchRule {
    /// Consecutive grasped steps after which the second policy takes over.
    pub hold_steps: usize,
}

impl Default for SwitchRule {
    fn default() -> Self {
        Self { hold_steps: 3 }
    }
}

/// One episode of the test.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SwitchRollout {
    /// Its reset seed.
    pub seed: u64,
    /// The step after which the second policy took over (None: the block was never held
    /// long enough, and the first policy's episode ran out — no switch).
    pub switched_at: Option<usize>,
    /// The block's distance from the goal at the end (m).
    pub final_distance: f64,
    /// Whether the block ended at the goal.
    pub success: bool,
    /// Grip site and block in the table plane after the reset and every step (m).
    pub path: Vec<Vec<f64>>,
}

/// What [`switch_rollouts`] calls after every reset and step (e.g. to render a frame);
/// its `usize` is the step count so far.
pub type Watcher<'a> = dyn FnMut(&mut GraspPush, usize) -> Result<(), ImitationError> + 'a;

/// The [`Watcher`] that looks at nothing.
pub fn unwatched(_: &mut GraspPush, _: usize) -> Result<(), ImitationError> {
    Ok(())
}

/// `episodes` episodes on `env` from seeds `first_seed, …`: `first` until the block has
/// been grasped for `rule.hold_steps` consecutive steps, then `second` for the task's
/// episode length from there. Without a switch the episode ends with the first policy's.
/// `watch` sees the env after every reset and step.
pub fn switch_rollouts(
    env: &mut GraspPush,
    first: &mut Actor<'_>,
    second: &mut Actor<'_>,
    rule: SwitchRule,
    episodes: usize,
    first_seed: u64,
    watch: &mut Watcher<'_>,
) -> Result<Vec<SwitchRollout>, ImitationError> {
    use crate::tasks::SkillTask;
    let sim = |e: CoreError| ImitationError::Config(e.to_string());
    (0..episodes as u64)
        .map(|e| {
            let seed = first_seed + e;
            let mut obs = env.reset(seed).map_err(sim)?;
            let mut path = vec![env.point()];
            watch(env, 0)?;
            let (mut held, mut switched_at) = (0, None);
            for t in 0.. {
                let step = env.step(&first(&obs)?).map_err(sim)?;
                path.push(env.point());
                watch(env, path.len() - 1)?;
                obs = step.obs;
                held = if env.grasped() { held + 1 } else { 0 };
                if held >= rule.hold_steps.max(1) {
                    switched_at = Some(t + 1);
                    break;
                }
                if step.outcome.is_done() {
                    break;
                }
            }
            if switched_at.is_some() {
                // A fresh episode of steps from the grasped state.
                let mut state = env.get_state();
                state.step_index = 0;
                env.set_state(&state).map_err(sim)?;
                obs = env.observe();
                loop {
                    let step = env.step(&second(&obs)?).map_err(sim)?;
                    path.push(env.point());
                    watch(env, path.len() - 1)?;
                    obs = step.obs;
                    if step.outcome.is_done() {
                        break;
                    }
                }
            }
            let d = env.block_to_goal();
            Ok(SwitchRollout {
                seed,
                switched_at,
                final_distance: d,
                success: env.achieves(1),
                path,
            })
        })
        .collect()
}

/// The share of `rollouts` that switched and the share that ended at the goal.
pub fn switch_rates(rollouts: &[SwitchRollout]) -> (f64, f64) {
    let n = rollouts.len().max(1) as f64;
    let switched = rollouts.iter().filter(|r| r.switched_at.is_some()).count();
    let success = rollouts.iter().filter(|r| r.success).count();
    (switched as f64 / n, success as f64 / n)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tasks::GraspPushConfig;
    use closedloop_sim::Scene;

    fn task(start: usize) -> GraspPush {
        let scene = Scene::load("gripper_pusher_v1").expect("scene");
        GraspPush::new(
            &scene,
            GraspPushConfig {
                start: Some(start),
                ..GraspPushConfig::default()
            },
        )
        .expect("task")
    }

    #[test]
    fn switches_once_held_and_runs_a_fresh_episode_after() {
        let mut env = task(1);
        let steps = env.spec().max_episode_steps;
        let mut close =
            |_: &[f64]| -> Result<Vec<f64>, ImitationError> { Ok(vec![0., 0., 0., 0., -1.]) };
        let mut open =
            |_: &[f64]| -> Result<Vec<f64>, ImitationError> { Ok(vec![0., 0., 0., 0., 1.]) };
        let rule = SwitchRule { hold_steps: 3 };
        let mut seen = 0;
        let mut count = |_: &mut GraspPush, _: usize| -> Result<(), ImitationError> {
            seen += 1;
            Ok(())
        };
        let r = switch_rollouts(&mut env, &mut close, &mut open, rule, 2, 5, &mut count)
            .expect("rollouts");
        assert_eq!(
            seen,
            2 * (1 + 3 + steps),
            "watched after every reset and step"
        );
        for x in &r {
            assert_eq!(x.switched_at, Some(3), "held from the in-hand start");
            assert_eq!(x.path.len(), 1 + 3 + steps);
            assert!(!x.success, "still arms do not move the block 12 cm");
            assert!(!env.grasped(), "the second policy opened the hand");
        }
        assert_eq!(switch_rates(&r), (1.0, 0.0));
    }

    #[test]
    fn never_switches_without_a_grasp() {
        let mut env = task(0);
        let steps = env.spec().max_episode_steps;
        let mut still = |_: &[f64]| -> Result<Vec<f64>, ImitationError> { Ok(vec![0.0; 5]) };
        let mut never = |_: &[f64]| -> Result<Vec<f64>, ImitationError> {
            Err(ImitationError::Config(
                "the second policy must not act".into(),
            ))
        };
        let rule = SwitchRule::default();
        let r = switch_rollouts(&mut env, &mut still, &mut never, rule, 2, 0, &mut unwatched)
            .expect("rollouts");
        assert!(
            r.iter()
                .all(|x| x.switched_at.is_none() && x.path.len() == 1 + steps)
        );
        assert_eq!(switch_rates(&r), (0.0, 0.0));
    }
}
