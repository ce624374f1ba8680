//! The metrics on sequences whose embeddings are built by hand: a phase-aligned embedding
//! aligns perfectly, a reversed one badly, random vectors at chance; embeddings that equal
//! the labels classify perfectly; and the reference position maps key frames onto key
//! frames, monotonically.

use crate::dataset::{Sequence, SequenceSet, ViewFrames};
use crate::generate::KeyFrames;
use crate::metrics::{alignment_error, classification_error, reference_position};
use crate::model::{Embedder, SetEmbeddings};
use proptest::prelude::*;

/// `n` sequences of `len` frames (2 views, 1×1 images) with key frames spread by `shift`.
fn set(n: usize, len: usize) -> SequenceSet {
    let sequences = (0..n)
        .map(|s| {
            let views = ["a", "b"]
                .iter()
                .map(|c| ViewFrames {
                    camera: (*c).into(),
                    fps: 10,
                    frames: vec![vec![0u8; 3]; len + s],
                })
                .collect();
            let mut seq = Sequence::from_views(s, views).expect("views");
            let l = len + s;
            seq.key_frames = Some(KeyFrames {
                first_contact: l / 6 + s,
                first_flow: l / 3,
                last_flow: l / 2 + s,
                last_contact: 5 * l / 6,
            });
            seq.labels = Some(
                (0..l)
                    .map(|t| {
                        let k = seq.key_frames.expect("k").as_array();
                        let c = u8::from(t >= k[0] && t <= k[3]);
                        let f = u8::from(t >= k[1] && t <= k[2]);
                        [c, 0, (t * 4 / l) as u8, f, u8::from(t > k[1])]
                    })
                    .collect(),
            );
            seq
        })
        .collect();
    SequenceSet {
        views: vec!["a".into(), "b".into()],
        fps: 10,
        width: 1,
        height: 1,
        sequences,
    }
}

fn anchors(seq: &Sequence) -> [usize; 6] {
    let k = seq.key_frames.expect("k").as_array();
    [0, k[0], k[1], k[2], k[3], seq.len() - 1]
}

/// The phase of each frame: segment index + fraction, the ideal embedding; `reverse` runs
/// it backwards in every other sequence.
fn phase_embeddings(set: &SequenceSet, reverse: bool) -> SetEmbeddings {
    set.sequences
        .iter()
        .enumerate()
        .map(|(n, seq)| {
            let reverse = reverse && n % 2 == 1;
            let a = anchors(seq);
            let e: Vec<Vec<f32>> = (0..seq.len())
                .map(|i| {
                    let s = (0..5).find(|&s| i >= a[s] && i <= a[s + 1]).unwrap_or(4);
                    let x = s as f64 + (i - a[s]) as f64 / (a[s + 1] - a[s]).max(1) as f64;
                    vec![if reverse { 5.0 - x } else { x } as f32]
                })
                .collect();
            vec![e.clone(), e]
        })
        .collect()
}

#[test]
fn phase_embeddings_align_and_reversed_ones_do_not() {
    let s = set(4, 60);
    let (good, pairs) = alignment_error(&s, &phase_embeddings(&s, false)).expect("align");
    let (bad, _) = alignment_error(&s, &phase_embeddings(&s, true)).expect("align");
    assert_eq!(
        pairs,
        4 * 2 * 3 * 2,
        "ordered pairs of videos of different sequences"
    );
    assert!(good < 0.02, "{good}");
    assert!(bad > 0.25, "half the pairs run backwards: {bad}");
    let random = Embedder::Random(8, 3).embed_set(&s).expect("embed");
    let (chance, _) = alignment_error(&s, &random).expect("align");
    assert!((0.25..0.42).contains(&chance), "random frames: {chance}");
}

#[test]
fn label_embeddings_classify_perfectly_and_random_ones_at_chance() {
    let s = set(4, 60);
    let labels: SetEmbeddings = s
        .sequences
        .iter()
        .map(|seq| {
            let e: Vec<Vec<f32>> = seq
                .labels
                .as_ref()
                .expect("labels")
                .iter()
                .map(|l| l.iter().map(|&v| 10.0 * f32::from(v)).collect())
                .collect();
            vec![e.clone(), e]
        })
        .collect();
    let c = classification_error(&s, &labels).expect("classify");
    assert!(c.mean < 1e-12, "{c:?}");
    let random = Embedder::Random(16, 1).embed_set(&s).expect("embed");
    let r = classification_error(&s, &random).expect("classify");
    assert!((0.35..0.65).contains(&r.per_attribute[0]), "{r:?}");
    assert!(r.per_attribute[2] > 0.6, "four classes: {r:?}");
    assert_eq!(
        r.per_attribute[1], 0.0,
        "a single class present is never wrong"
    );
}

#[test]
fn metrics_refuse_data_they_cannot_use() {
    let mut s = set(2, 30);
    s.sequences[1].labels = None;
    let e = phase_embeddings(&s, false);
    let err = classification_error(&s, &e)
        .expect_err("no labels")
        .to_string();
    assert!(err.contains("no attribute labels"), "{err}");
    s.sequences[1].key_frames = None;
    let err = alignment_error(&s, &e).expect_err("one pour").to_string();
    assert!(
        err.contains("at least two sequences with key frames"),
        "{err}"
    );
}

proptest! {
    #[test]
    fn reference_positions_are_monotone_and_hit_the_key_frames(
        a in proptest::collection::vec(1usize..20, 5),
        b in proptest::collection::vec(1usize..20, 5),
    ) {
        let cum = |d: &[usize]| {
            let mut k = [0usize; 6];
            for i in 0..5 { k[i + 1] = k[i] + d[i]; }
            k
        };
        let (ka, kb) = (cum(&a), cum(&b));
        for s in 0..6 {
            prop_assert!((reference_position(ka[s], &ka, &kb) - kb[s] as f64).abs() < 1e-9);
        }
        let mut last = -1.0;
        for i in 0..=ka[5] {
            let p = reference_position(i, &ka, &kb);
            prop_assert!(p >= last - 1e-9 && p <= kb[5] as f64 + 1e-9);
            last = p;
        }
    }
}
