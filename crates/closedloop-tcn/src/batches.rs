//! The batches of one training step ([`crate::train`]): `batch` pairs or tuples drawn
//! from `batch_sequences` sequences through the samplers of [`crate::sampling`].

use crate::TcnError;
use crate::dataset::SequenceSet;
use crate::sampling;
use crate::train::{Method, TrainConfig};

/// A batch of one objective, as frames and what the loss needs.
pub(crate) enum Batch {
    /// One pair batch per sequence.
    Pairs(Vec<sampling::PairBatch>),
    /// Explicit tuples from every sequence, in one batch.
    Tuples(sampling::TupleBatch),
}

impl TrainConfig {
    /// One step's batch.
    pub(crate) fn sample(
        &self,
        set: &SequenceSet,
        rng: &mut impl rand::RngExt,
    ) -> Result<Batch, TcnError> {
        let k = self.batch_sequences.max(1);
        if self.batch / k < 2 {
            return Err(TcnError::Config(format!(
                "a batch of {} split between {k} sequences leaves fewer than 2 per sequence",
                self.batch
            )));
        }
        let sizes: Vec<usize> = (0..k)
            .map(|i| self.batch / k + usize::from(i < self.batch % k))
            .collect();
        let frames = |s: f64| (s * f64::from(set.fps)).round() as usize;
        let tuples = |one: &mut dyn FnMut(usize) -> Result<sampling::TupleBatch, TcnError>| {
            let mut all = sampling::TupleBatch {
                rows: Vec::new(),
                classes: Vec::new(),
            };
            for &n in &sizes {
                let b = one(n)?;
                all.rows.extend(b.rows);
                all.classes.extend(b.classes);
            }
            Ok::<_, TcnError>(Batch::Tuples(all))
        };
        match self.method {
            Method::MvTriplet | Method::MvNpairs | Method::MvLifted => Ok(Batch::Pairs(
                sizes
                    .iter()
                    .map(|&n| sampling::multi_view(set, n, rng))
                    .collect::<Result<_, _>>()?,
            )),
            Method::SvTriplet => {
                tuples(&mut |n| sampling::single_view(set, n, frames(self.positive_s), rng))
            }
            Method::ShuffleLearn => tuples(&mut |n| {
                sampling::shuffle_learn(
                    set,
                    n,
                    (frames(self.shuffle_span_s.0), frames(self.shuffle_span_s.1)),
                    self.negative_ratio,
                    rng,
                )
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dataset::{Sequence, ViewFrames};
    use closedloop_core::seed::rng_from_seed;

    fn set(n: usize, len: usize) -> SequenceSet {
        let sequences = (0..n)
            .map(|s| {
                let views = ["a", "b"]
                    .iter()
                    .map(|c| ViewFrames {
                        camera: (*c).into(),
                        fps: 20,
                        frames: vec![vec![0u8; 3]; len],
                    })
                    .collect();
                Sequence::from_views(s, views).expect("views")
            })
            .collect();
        SequenceSet {
            views: vec!["a".into(), "b".into()],
            fps: 20,
            width: 1,
            height: 1,
            sequences,
        }
    }

    #[test]
    fn batches_split_between_sequences_and_keep_each_group_in_one() {
        let data = set(30, 60);
        let mut rng = rng_from_seed(3);
        for method in Method::ALL {
            let config = TrainConfig {
                method,
                batch: 10,
                batch_sequences: 3,
                ..TrainConfig::default()
            };
            match config.sample(&data, &mut rng).expect("batch") {
                Batch::Pairs(groups) => {
                    let sizes: Vec<usize> = groups.iter().map(|g| g.anchors.len()).collect();
                    assert_eq!(sizes, [4, 3, 3]);
                    for g in &groups {
                        let seq = g.anchors[0].seq;
                        assert!(g.anchors.iter().chain(&g.positives).all(|f| f.seq == seq));
                    }
                }
                Batch::Tuples(b) => {
                    assert_eq!(b.rows.len(), 10);
                    assert!(b.rows.iter().all(|r| r.iter().all(|f| f.seq == r[0].seq)));
                    let mut seqs: Vec<usize> = b.rows.iter().map(|r| r[0].seq).collect();
                    seqs.dedup();
                    assert!(seqs.len() <= 3 && seqs.len() > 1, "{method:?}: {seqs:?}");
                }
            }
        }
        let too_many = TrainConfig {
            batch: 4,
            batch_sequences: 3,
            ..TrainConfig::default()
        };
        let e = too_many.sample(&data, &mut rng).err().expect("refused");
        assert!(e.to_string().contains("fewer than 2 per sequence"), "{e}");
    }
}
