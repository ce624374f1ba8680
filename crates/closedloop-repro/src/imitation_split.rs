//! How a two-intention reacher generator shares the targets between its intentions when
//! it does so by a rule of its own rather than by the targets' index (their positions are
//! drawn per reset, so "target 0" is only a label): among the test resets on which the two
//! intentions reach different targets, the share on which intention 0's target lies
//! further counter-clockwise about the arm's base, measured from the fingertip's start (the
//! turning direction), and the share on which it is the nearer one. Targets are located
//! by where the paths end (within 5 cm of them). It does not roll anything out.

use closedloop_imitation::evaluate::IntentionRollouts;
use serde::Serialize;

/// The statistics of one generator's split.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SplitRule {
    /// Test resets.
    pub resets: usize,
    /// Resets on which the two intentions reach different targets.
    pub split_resets: usize,
    /// Of those, the share on which intention 0 turns counter-clockwise of intention 1.
    pub first_turns_ccw: f64,
    /// Of those, the share on which intention 0's target is the nearer to the start.
    pub first_nearer: f64,
}

/// The angle of `p` about the origin relative to `from`'s, in (−π, π].
fn turn(from: &[f64], p: &[f64]) -> f64 {
    let t = p[1].atan2(p[0]) - from[1].atan2(from[0]);
    let tau = std::f64::consts::TAU;
    let t = t.rem_euclid(tau);
    if t > std::f64::consts::PI { t - tau } else { t }
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// The split of a generator with exactly two intentions (None otherwise).
pub fn split_rule(results: &[IntentionRollouts]) -> Option<SplitRule> {
    let [a, b] = results else {
        return None;
    };
    let (mut split, mut ccw, mut nearer) = (0usize, 0usize, 0usize);
    for (x, y) in a.rollouts.iter().zip(&b.rollouts) {
        let (Some(i), Some(j)) = (x.achieved, y.achieved) else {
            continue;
        };
        let (Some(start), Some(ex), Some(ey)) = (x.path.first(), x.path.last(), y.path.last())
        else {
            continue;
        };
        if i == j {
            continue;
        }
        split += 1;
        ccw += usize::from(turn(start, ex) > turn(start, ey));
        nearer += usize::from(distance(start, ex) < distance(start, ey));
    }
    let share = |n: usize| {
        if split == 0 {
            f64::NAN
        } else {
            n as f64 / split as f64
        }
    };
    Some(SplitRule {
        resets: a.rollouts.len().min(b.rollouts.len()),
        split_resets: split,
        first_turns_ccw: share(ccw),
        first_nearer: share(nearer),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use closedloop_imitation::evaluate::Rollout;

    fn rollout(seed: u64, achieved: Option<usize>, end: [f64; 2]) -> Rollout {
        Rollout {
            seed,
            skill_returns: vec![0.0, 0.0],
            achieved,
            path: vec![vec![0.2, 0.0], end.to_vec()],
        }
    }

    #[test]
    fn a_turning_rule_is_found_whatever_the_target_index() {
        // Start on +x; intention 0 always ends counter-clockwise (y > 0), intention 1
        // clockwise, the targets' indices swapping between resets.
        let first = IntentionRollouts {
            intention: vec![1.0, 0.0],
            rollouts: vec![
                rollout(0, Some(0), [0.0, 0.2]),
                rollout(1, Some(1), [0.1, 0.1]),
                rollout(2, Some(0), [0.0, 0.2]),
            ],
        };
        let second = IntentionRollouts {
            intention: vec![0.0, 1.0],
            rollouts: vec![
                rollout(0, Some(1), [0.0, -0.1]),
                rollout(1, Some(0), [0.1, -0.15]),
                rollout(2, Some(0), [0.0, 0.2]),
            ],
        };
        let s = split_rule(&[first.clone(), second]).expect("two intentions");
        assert_eq!((s.resets, s.split_resets), (3, 2));
        assert_eq!(s.first_turns_ccw, 1.0);
        assert!((s.first_nearer - 0.5).abs() < 1e-12);
        assert!(split_rule(&[first]).is_none());
    }
}
