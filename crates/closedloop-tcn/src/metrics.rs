//! The two metrics of thesis Sec. 5.4.1, both by nearest neighbours in embedding space
//! (squared Euclidean distance):
//! - **alignment error**: for every ordered pair of videos (sequence, view) of different
//!   sequences that both have the four key frames, each frame of the first is matched to
//!   its nearest neighbour among all frames of the second; the key frames (with the first
//!   and last frame) give a piecewise-linear reference position in the second, and the
//!   error is the frame distance to it divided by the second video's length − 1. Mean over
//!   frames and pairs.
//! - **attribute classification error**: every frame of every labelled video takes the
//!   labels of its nearest neighbour among the frames of all *other* sequences; per
//!   attribute the error is balanced (1 − mean per-class recall over the classes present),
//!   "normalised by class distribution", so chance is 50 % for a binary attribute and 75 %
//!   for the four angle classes. The summary is the mean over the five attributes.
//!
//! Same-sequence matches are excluded from both: the other view of the same instant would
//! make them trivial for a multi-view model.

use crate::TcnError;
use crate::dataset::SequenceSet;
use crate::model::SetEmbeddings;
use crate::store::ATTRIBUTES;
use serde::{Deserialize, Serialize};

fn sq(a: &[f32], b: &[f32]) -> f32 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}

fn nearest(q: &[f32], frames: &[Vec<f32>]) -> usize {
    let mut best = (f32::INFINITY, 0);
    for (j, f) in frames.iter().enumerate() {
        let d = sq(q, f);
        if d < best.0 {
            best = (d, j);
        }
    }
    best.1
}

/// The reference position in a video with anchors `kb` of frame `i` of a video with
/// anchors `ka` (both: first frame, the four events, last frame).
pub fn reference_position(i: usize, ka: &[usize; 6], kb: &[usize; 6]) -> f64 {
    let s = (0..5).find(|&s| i >= ka[s] && i <= ka[s + 1]).unwrap_or(4);
    let span = ka[s + 1].saturating_sub(ka[s]);
    let frac = if span == 0 {
        0.0
    } else {
        (i - ka[s]) as f64 / span as f64
    };
    kb[s] as f64 + frac * (kb[s + 1] as f64 - kb[s] as f64)
}

/// Alignment error (fraction of a video's length) and the number of video pairs.
pub fn alignment_error(set: &SequenceSet, emb: &SetEmbeddings) -> Result<(f64, usize), TcnError> {
    let videos: Vec<(usize, usize, [usize; 6])> = set
        .sequences
        .iter()
        .enumerate()
        .filter_map(|(s, seq)| {
            let k = seq.key_frames?.as_array();
            Some((s, [0, k[0], k[1], k[2], k[3], seq.len() - 1]))
        })
        .flat_map(|(s, k)| (0..set.views.len()).map(move |v| (s, v, k)))
        .collect();
    let (mut total, mut count, mut pairs) = (0.0, 0usize, 0usize);
    for &(sa, va, ka) in &videos {
        for &(sb, vb, kb) in &videos {
            if sa == sb {
                continue;
            }
            pairs += 1;
            let (a, b) = (&emb[sa][va], &emb[sb][vb]);
            let norm = (b.len().max(2) - 1) as f64;
            for (i, q) in a.iter().enumerate() {
                let j = nearest(q, b);
                total += (j as f64 - reference_position(i, &ka, &kb)).abs() / norm;
                count += 1;
            }
        }
    }
    if pairs == 0 {
        return Err(TcnError::Mismatch(
            "the alignment error needs at least two sequences with key frames \
             (first/last hand contact, first/last flow); these data have fewer"
                .into(),
        ));
    }
    Ok((total / count as f64, pairs))
}

/// Per-attribute balanced 1-NN classification errors.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ClassificationError {
    /// Attribute names, in Table 5.3's order.
    pub attributes: Vec<String>,
    /// Balanced error per attribute.
    pub per_attribute: Vec<f64>,
    /// Their mean.
    pub mean: f64,
}

/// The classification metric; an error when a sequence has no labels.
pub fn classification_error(
    set: &SequenceSet,
    emb: &SetEmbeddings,
) -> Result<ClassificationError, TcnError> {
    set.require_labels()?;
    if set.sequences.len() < 2 {
        return Err(TcnError::Mismatch(
            "the classification error needs at least two labelled sequences".into(),
        ));
    }
    // confusion[a][truth] = (hits, count)
    let mut hits: Vec<Vec<(usize, usize)>> =
        ATTRIBUTES.iter().map(|(_, k)| vec![(0, 0); *k]).collect();
    let label = |s: usize, t: usize| set.sequences[s].labels.as_ref().map(|l| l[t]);
    for (sa, per_view) in emb.iter().enumerate() {
        for frames in per_view {
            for (t, q) in frames.iter().enumerate() {
                let mut best = (f32::INFINITY, 0, 0);
                for (sb, other) in emb.iter().enumerate() {
                    if sb == sa {
                        continue;
                    }
                    for fb in other {
                        let j = nearest(q, fb);
                        let d = sq(q, &fb[j]);
                        if d < best.0 {
                            best = (d, sb, j);
                        }
                    }
                }
                let (truth, pred) = (label(sa, t), label(best.1, best.2));
                let (Some(truth), Some(pred)) = (truth, pred) else {
                    continue;
                };
                for a in 0..ATTRIBUTES.len() {
                    let c = (truth[a] as usize).min(hits[a].len() - 1);
                    hits[a][c].1 += 1;
                    hits[a][c].0 += usize::from(truth[a] == pred[a]);
                }
            }
        }
    }
    let per_attribute: Vec<f64> = hits
        .iter()
        .map(|classes| {
            let present: Vec<f64> = classes
                .iter()
                .filter(|(_, n)| *n > 0)
                .map(|(h, n)| *h as f64 / *n as f64)
                .collect();
            1.0 - present.iter().sum::<f64>() / present.len().max(1) as f64
        })
        .collect();
    Ok(ClassificationError {
        attributes: ATTRIBUTES
            .iter()
            .map(|(n, _)| n.trim_start_matches("label.").to_string())
            .collect(),
        mean: per_attribute.iter().sum::<f64>() / per_attribute.len() as f64,
        per_attribute,
    })
}
