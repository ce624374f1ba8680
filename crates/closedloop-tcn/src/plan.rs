//! What a multi-view dataset holds, split by split: how many pouring demonstrations and
//! how many other interactions (moving, spilling, tipping, in turn) each embodiment
//! performs. Training sequences use the training palette, validation and test sequences the
//! held-out one (thesis Sec. 5.4.1 trains on ~1 h of pouring-related multi-view video: human
//! pours, human non-pouring interactions, robot pouring-like motions). Seeds are derived
//! from one root seed and the split, so splits never share a sequence.

use crate::TcnError;
use crate::appearance::Palette;
use crate::generate::{RenderConfig, SequenceSpec, render_all};
use crate::motion::SequenceKind;
use crate::store::write_split;
use closedloop_core::SeedSeq;
use closedloop_sim::Scene;
use closedloop_sim::task::PourActor;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Sequence counts of one split.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Composition {
    /// Pours by the demonstrator's hand.
    pub pour_human: usize,
    /// Pours by the robot.
    pub pour_robot: usize,
    /// Other interactions by the hand.
    pub other_human: usize,
    /// Other interactions by the robot.
    pub other_robot: usize,
}

impl Composition {
    /// All sequences.
    pub fn total(&self) -> usize {
        self.pour_human + self.pour_robot + self.other_human + self.other_robot
    }
}

/// The three splits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct SplitPlan {
    /// Training sequences.
    pub train: Composition,
    /// Validation sequences (model selection).
    pub val: Composition,
    /// Test sequences (reported metrics).
    pub test: Composition,
}

impl SplitPlan {
    /// 8 + 4 + 4 sequences: enough to exercise every path (CI).
    pub fn tiny() -> Self {
        let c = |a, b, c, d| Composition {
            pour_human: a,
            pour_robot: b,
            other_human: c,
            other_robot: d,
        };
        Self {
            train: c(2, 2, 2, 2),
            val: c(1, 1, 1, 1),
            test: c(1, 1, 1, 1),
        }
    }

    /// 36 + 8 + 10 sequences of 5 s (3 min of training video; the thesis had ~60 min).
    pub fn full() -> Self {
        let c = |a, b, c, d| Composition {
            pour_human: a,
            pour_robot: b,
            other_human: c,
            other_robot: d,
        };
        Self {
            train: c(10, 8, 10, 8),
            val: c(2, 2, 2, 2),
            test: c(3, 3, 2, 2),
        }
    }

    /// [`SplitPlan::full`] with five times the training video (180 sequences, 15 min); the
    /// validation and test splits are the full plan's own (same seeds, same sequences), so
    /// metrics on them compare directly.
    pub fn large() -> Self {
        let full = Self::full();
        let t = full.train;
        Self {
            train: Composition {
                pour_human: 5 * t.pour_human,
                pour_robot: 5 * t.pour_robot,
                other_human: 5 * t.other_human,
                other_robot: 5 * t.other_robot,
            },
            ..full
        }
    }

    /// A plan by name: `tiny`, `full` or `large`.
    pub fn by_name(name: &str) -> Result<Self, TcnError> {
        match name {
            "tiny" => Ok(Self::tiny()),
            "full" => Ok(Self::full()),
            "large" => Ok(Self::large()),
            other => Err(TcnError::Config(format!(
                "unknown plan '{other}' (tiny, full or large)"
            ))),
        }
    }

    /// The split names with their compositions.
    pub fn splits(&self) -> [(&'static str, Composition); 3] {
        [
            ("train", self.train),
            ("val", self.val),
            ("test", self.test),
        ]
    }
}

/// The specs of one split.
pub fn specs(split: &str, composition: Composition, seed: u64) -> Vec<SequenceSpec> {
    let palette = if split == "train" {
        Palette::Train
    } else {
        Palette::HeldOut
    };
    let split_id = match split {
        "train" => 0,
        "val" => 1,
        _ => 2,
    };
    let seeds = SeedSeq::new(seed).child(split_id);
    let others = [SequenceKind::Move, SequenceKind::Spill, SequenceKind::Tip];
    let mut out = Vec::new();
    let mut push = |kind, actor| {
        let i = out.len() as u64;
        out.push(SequenceSpec {
            kind,
            actor,
            palette,
            seed: SeedSeq::new(seeds).child(i),
            held: false,
        });
    };
    for _ in 0..composition.pour_human {
        push(SequenceKind::Pour, PourActor::Human);
    }
    for _ in 0..composition.pour_robot {
        push(SequenceKind::Pour, PourActor::Robot);
    }
    for k in 0..composition.other_human {
        push(others[k % 3], PourActor::Human);
    }
    for k in 0..composition.other_robot {
        push(others[(k + 1) % 3], PourActor::Robot);
    }
    out
}

/// Renders and writes every split under `out` (`out/train`, `out/val`, `out/test`);
/// `progress(split, done, total)`.
pub fn generate(
    scene: &Scene,
    plan: &SplitPlan,
    config: &RenderConfig,
    seed: u64,
    out: &Path,
    overwrite: bool,
    progress: &(dyn Fn(&str, usize, usize) + Sync),
) -> Result<Vec<PathBuf>, TcnError> {
    let mut roots = Vec::new();
    for (split, comp) in plan.splits() {
        if comp.total() == 0 {
            return Err(TcnError::Config(format!(
                "the {split} split has no sequences"
            )));
        }
        let seqs = render_all(scene, &specs(split, comp, seed), config, &|d, t| {
            progress(split, d, t)
        })?;
        roots.push(write_split(&out.join(split), &seqs, config, overwrite)?);
    }
    Ok(roots)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn large_shares_full_held_out_splits_and_adds_training_video() {
        let (full, large) = (SplitPlan::full(), SplitPlan::large());
        assert_eq!(large.train.total(), 5 * full.train.total());
        for split in ["val", "test"] {
            let comp = |p: &SplitPlan| {
                p.splits()
                    .into_iter()
                    .find(|s| s.0 == split)
                    .expect("split")
                    .1
            };
            assert_eq!(specs(split, comp(&full), 7), specs(split, comp(&large), 7));
        }
        let (a, b) = (
            specs("train", full.train, 7),
            specs("train", large.train, 7),
        );
        assert!(b.iter().all(|s| s.palette == Palette::Train));
        assert_ne!(a, b[..a.len()].to_vec());
        assert!(SplitPlan::by_name("huge").is_err());
        assert_eq!(SplitPlan::by_name("large").expect("large"), large);
    }
}
