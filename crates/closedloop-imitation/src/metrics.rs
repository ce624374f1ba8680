//! The computed measures of chapter 6's figures: which skill each intention achieves, how
//! many skills some intention covers, the mutual information between the intention and
//! the achieved skill (Sec. 6.4's objective, measured on rollouts), and each intention's
//! return under each skill's reward normalised between a baseline (0) and that skill's
//! expert (1), as Fig. 6.5 reports it; how far apart two intentions' paths run. It does
//! not roll anything out.

use crate::ImitationError;
use crate::evaluate::{IntentionRollouts, mean_returns};
use serde::{Deserialize, Serialize};

/// Which skills the intentions achieve.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Coverage {
    /// Number of skills.
    pub skills: usize,
    /// Per intention: the share of its episodes that achieved each skill, then the share
    /// that achieved none (`skills + 1` entries).
    pub achieved: Vec<Vec<f64>>,
    /// Per intention: the skill at least half of its episodes achieved.
    pub majority: Vec<Option<usize>>,
    /// Skills that are some intention's majority skill.
    pub covered: usize,
    /// I(intention; achieved outcome) in nats, intentions equally likely, "none" an
    /// outcome of its own.
    pub mutual_information: f64,
    /// The same divided by ln(skills) (1: each skill has its own intentions and is always
    /// achieved by them; 0 for one skill).
    pub normalised_mi: f64,
    /// Per test reset, the share of the skills that some intention achieves on it, averaged
    /// over the resets (the intentions' episodes share their resets): 1 when on every reset
    /// the intentions split the skills between them — whichever intention takes which —
    /// 1/k when they all achieve the same one, 0 when none achieves any. With targets drawn
    /// at random per reset a policy may tie its intentions to a rule of its own (the nearer
    /// target, the left one) instead of to the skill index; the index-based measures above
    /// miss such a split, this one does not. Its maximum is min(intentions, skills) / skills.
    pub per_reset: f64,
}

/// The coverage of `results` on a task of `skills` skills.
pub fn coverage(results: &[IntentionRollouts], skills: usize) -> Coverage {
    let achieved: Vec<Vec<f64>> = results
        .iter()
        .map(|r| {
            let mut counts = vec![0.0; skills + 1];
            for e in &r.rollouts {
                counts[e.achieved.filter(|j| *j < skills).unwrap_or(skills)] += 1.0;
            }
            let n = r.rollouts.len().max(1) as f64;
            counts.iter().map(|c| c / n).collect()
        })
        .collect();
    let majority: Vec<Option<usize>> = achieved
        .iter()
        .map(|p| (0..skills).find(|&j| p[j] >= 0.5))
        .collect();
    let mut hit = vec![false; skills];
    for j in majority.iter().flatten() {
        hit[*j] = true;
    }
    let mi = mutual_information(&achieved);
    Coverage {
        per_reset: per_reset_coverage(results, skills),
        skills,
        covered: hit.iter().filter(|h| **h).count(),
        normalised_mi: if skills > 1 {
            mi / (skills as f64).ln()
        } else {
            0.0
        },
        mutual_information: mi,
        achieved,
        majority,
    }
}

/// [`Coverage::per_reset`]: rollouts are matched across intentions by their position
/// (they share resets, as [`crate::evaluate::per_intention`] rolls them out).
fn per_reset_coverage(results: &[IntentionRollouts], skills: usize) -> f64 {
    let resets = results.iter().map(|r| r.rollouts.len()).min().unwrap_or(0);
    if resets == 0 || skills == 0 {
        return 0.0;
    }
    let total: f64 = (0..resets)
        .map(|e| {
            let mut hit = vec![false; skills];
            for r in results {
                if let Some(j) = r.rollouts[e].achieved.filter(|j| *j < skills) {
                    hit[j] = true;
                }
            }
            hit.iter().filter(|h| **h).count() as f64 / skills as f64
        })
        .sum();
    total / resets as f64
}

/// I(X; Y) in nats of X uniform over the rows and Y | X = x distributed as row x.
pub fn mutual_information(conditional: &[Vec<f64>]) -> f64 {
    let n = conditional.len();
    if n == 0 {
        return 0.0;
    }
    let width = conditional[0].len();
    let marginal: Vec<f64> = (0..width)
        .map(|y| conditional.iter().map(|r| r[y]).sum::<f64>() / n as f64)
        .collect();
    conditional
        .iter()
        .map(|row| {
            row.iter()
                .zip(&marginal)
                .filter(|(p, _)| **p > 0.0)
                .map(|(p, m)| p * (p / m).ln())
                .sum::<f64>()
        })
        .sum::<f64>()
        / n as f64
}

/// Per intention and skill: (R − baseline) / (expert − baseline) of the mean returns, where
/// `expert[j]` is skill j's expert's mean return under its own reward and `baseline[j]` a
/// reference policy's (e.g. holding still) under the same reward. NaN where the expert
/// does not beat the baseline.
pub fn normalised_returns(
    results: &[IntentionRollouts],
    expert: &[f64],
    baseline: &[f64],
) -> Vec<Vec<f64>> {
    results
        .iter()
        .map(|r| {
            mean_returns(&r.rollouts)
                .iter()
                .enumerate()
                .map(|(j, v)| {
                    let span = expert[j] - baseline[j];
                    if span > 0.0 {
                        (v - baseline[j]) / span
                    } else {
                        f64::NAN
                    }
                })
                .collect()
        })
        .collect()
}

/// How far apart two intentions' paths run: the mean distance between their points at
/// equal steps of the same test resets (Fig. 6.4 right: one target reached in different
/// ways). Refuses rollouts of different resets or lengths.
pub fn path_separation(
    a: &IntentionRollouts,
    b: &IntentionRollouts,
) -> Result<f64, ImitationError> {
    let same = a.rollouts.len() == b.rollouts.len()
        && a.rollouts
            .iter()
            .zip(&b.rollouts)
            .all(|(x, y)| x.seed == y.seed && x.path.len() == y.path.len());
    if !same || a.rollouts.is_empty() {
        return Err(ImitationError::Mismatch(
            "path separation needs rollouts of the same test resets and lengths".into(),
        ));
    }
    let (mut total, mut n) = (0.0, 0usize);
    for (x, y) in a.rollouts.iter().zip(&b.rollouts) {
        for (p, q) in x.path.iter().zip(&y.path) {
            total += p
                .iter()
                .zip(q)
                .map(|(u, v)| (u - v).powi(2))
                .sum::<f64>()
                .sqrt();
            n += 1;
        }
    }
    Ok(total / n.max(1) as f64)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::evaluate::Rollout;

    fn results(outcomes: &[&[Option<usize>]]) -> Vec<IntentionRollouts> {
        outcomes
            .iter()
            .enumerate()
            .map(|(i, o)| IntentionRollouts {
                intention: vec![i as f64],
                rollouts: o
                    .iter()
                    .map(|a| Rollout {
                        seed: 0,
                        skill_returns: vec![-1.0, -3.0],
                        achieved: *a,
                        path: vec![vec![0.0, 0.0]],
                    })
                    .collect(),
            })
            .collect()
    }

    #[test]
    fn separate_intentions_cover_every_skill_and_carry_ln_k() {
        let c = coverage(&results(&[&[Some(0), Some(0)], &[Some(1), Some(1)]]), 2);
        assert_eq!(c.covered, 2);
        assert_eq!(c.majority, vec![Some(0), Some(1)]);
        assert!((c.mutual_information - 2f64.ln()).abs() < 1e-12);
        assert!((c.normalised_mi - 1.0).abs() < 1e-12);
    }

    #[test]
    fn collapse_covers_one_skill_and_carries_nothing() {
        let c = coverage(&results(&[&[Some(1), Some(1)], &[Some(1), None]]), 2);
        assert_eq!(c.covered, 1);
        assert_eq!(c.achieved[1], vec![0.0, 0.5, 0.5]);
        // Outcomes differ only by chance misses: some, but little, information.
        assert!(c.mutual_information > 0.0 && c.normalised_mi < 0.5);
        let same = coverage(&results(&[&[Some(0)], &[Some(0)], &[Some(0)]]), 3);
        assert_eq!((same.covered, same.mutual_information), (1, 0.0));
    }

    #[test]
    fn per_reset_coverage_sees_a_split_the_skill_index_does_not() {
        // On each reset the two intentions take different targets, but which one swaps
        // from reset to reset: both intentions' outcomes are 50/50 (one "majority" target,
        // no information), yet a full split per reset.
        let c = coverage(&results(&[&[Some(0), Some(1)], &[Some(1), Some(0)]]), 2);
        assert_eq!((c.covered, c.mutual_information), (1, 0.0));
        assert!((c.per_reset - 1.0).abs() < 1e-12);
        // The same target on each reset: half of the targets.
        let same = coverage(&results(&[&[Some(0), Some(1)], &[Some(0), Some(1)]]), 2);
        assert!((same.per_reset - 0.5).abs() < 1e-12);
        let none = coverage(&results(&[&[None], &[None]]), 2);
        assert_eq!(none.per_reset, 0.0);
    }

    #[test]
    fn path_separation_is_the_mean_pointwise_distance() {
        let mut r = results(&[&[None], &[None]]);
        r[0].rollouts[0].path = vec![vec![0.0, 0.0], vec![1.0, 0.0]];
        r[1].rollouts[0].path = vec![vec![0.0, 0.0], vec![1.0, 2.0]];
        assert!((path_separation(&r[0], &r[1]).expect("same resets") - 1.0).abs() < 1e-12);
        assert_eq!(path_separation(&r[0], &r[0]).expect("itself"), 0.0);
        r[1].rollouts[0].seed = 9;
        assert!(path_separation(&r[0], &r[1]).is_err(), "other resets");
    }

    #[test]
    fn returns_are_normalised_between_baseline_and_expert() {
        let n = normalised_returns(&results(&[&[None]]), &[0.0, -3.0], &[-2.0, -3.0]);
        assert!((n[0][0] - 0.5).abs() < 1e-12);
        assert!(n[0][1].is_nan(), "an expert no better than the baseline");
    }
}
