//! Training tuples of the three self-supervised objectives, as frame references into a
//! [`crate::dataset::SequenceSet`]:
//! - **multi-view** (thesis Sec. 5.3.1, Fig. 5.1): `n` distinct time steps of one sequence;
//!   each anchor from one view and its positive, the same instant, from another; the other
//!   instants of the batch are the negatives (mined by the batch losses). Labels are the
//!   time steps.
//! - **single-view**: anchor at t, positive within `positive_frames` of it (0.2 s in the
//!   thesis), negative at least `2 × positive_frames` away (the "negative multiplier" of 2),
//!   all from one view.
//! - **shuffle & learn** (Misra et al. 2016): frames a < b < c with c − a between `t_min`
//!   and `t_max`; in order with probability 1 − `negative_ratio`, otherwise the middle
//!   frame is replaced by one outside [a, c] (label 0). Misra's 30 fps windows (τ_max 60,
//!   τ_min 15 frames) are scaled to the data's frame rate by the caller. Misra's
//!   optical-flow selection of high-motion windows is not done.

use crate::TcnError;
use crate::dataset::SequenceSet;
use rand::RngExt;
use rand::seq::SliceRandom;

/// One frame: sequence, view, time step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FrameRef {
    /// Sequence index in the set.
    pub seq: usize,
    /// View index.
    pub view: usize,
    /// Frame index.
    pub t: usize,
}

/// A multi-view batch: `anchors[i]` and `positives[i]` show the same instant `labels[i]`.
#[derive(Debug, Clone, PartialEq)]
pub struct PairBatch {
    /// Anchor frames.
    pub anchors: Vec<FrameRef>,
    /// Positive frames (another view, same instant).
    pub positives: Vec<FrameRef>,
    /// Time step of each pair.
    pub labels: Vec<i64>,
}

/// Explicit tuples: three frames per row (anchor/positive/negative, or a/b/c for shuffle &
/// learn), with a class per row for shuffle & learn (1 = in order).
#[derive(Debug, Clone, PartialEq)]
pub struct TupleBatch {
    /// Rows of three frames.
    pub rows: Vec<[FrameRef; 3]>,
    /// Shuffle & learn classes (empty for single-view triplets).
    pub classes: Vec<i64>,
}

fn pick_sequence(
    set: &SequenceSet,
    min_len: usize,
    rng: &mut impl RngExt,
) -> Result<usize, TcnError> {
    let ok: Vec<usize> = (0..set.sequences.len())
        .filter(|&s| set.sequences[s].len() >= min_len)
        .collect();
    if ok.is_empty() {
        return Err(TcnError::Config(format!(
            "no sequence has the {min_len} frames a batch needs"
        )));
    }
    Ok(ok[rng.random_range(0..ok.len())])
}

/// A multi-view batch of `n` pairs from one sequence.
pub fn multi_view(
    set: &SequenceSet,
    n: usize,
    rng: &mut impl RngExt,
) -> Result<PairBatch, TcnError> {
    let views = set.views.len();
    if views < 2 {
        return Err(TcnError::Config(format!(
            "multi-view training needs at least two views; the data have {views} ({:?})",
            set.views
        )));
    }
    let seq = pick_sequence(set, n, rng)?;
    let mut times: Vec<usize> = (0..set.sequences[seq].len()).collect();
    times.shuffle(rng);
    times.truncate(n);
    let mut batch = PairBatch {
        anchors: Vec::with_capacity(n),
        positives: Vec::with_capacity(n),
        labels: Vec::with_capacity(n),
    };
    for t in times {
        let a = rng.random_range(0..views);
        let p = (a + rng.random_range(1..views)) % views;
        batch.anchors.push(FrameRef { seq, view: a, t });
        batch.positives.push(FrameRef { seq, view: p, t });
        batch.labels.push(t as i64);
    }
    Ok(batch)
}

/// `n` single-view triplets from one sequence and view.
pub fn single_view(
    set: &SequenceSet,
    n: usize,
    positive_frames: usize,
    rng: &mut impl RngExt,
) -> Result<TupleBatch, TcnError> {
    let pos = positive_frames.max(1);
    let neg = 2 * pos;
    let seq = pick_sequence(set, 2 * neg + 2, rng)?;
    let view = rng.random_range(0..set.views.len());
    let len = set.sequences[seq].len();
    let f = |t| FrameRef { seq, view, t };
    let mut rows = Vec::with_capacity(n);
    for _ in 0..n {
        let t = rng.random_range(0..len);
        let p = loop {
            let d = rng.random_range(1..=pos) as isize * if rng.random_bool(0.5) { 1 } else { -1 };
            let p = t as isize + d;
            if (0..len as isize).contains(&p) {
                break p as usize;
            }
        };
        let far: Vec<usize> = (0..len).filter(|&u| u.abs_diff(t) > neg).collect();
        let m = far[rng.random_range(0..far.len())];
        rows.push([f(t), f(p), f(m)]);
    }
    Ok(TupleBatch {
        rows,
        classes: Vec::new(),
    })
}

/// `n` shuffle & learn tuples from one sequence and view.
pub fn shuffle_learn(
    set: &SequenceSet,
    n: usize,
    (t_min, t_max): (usize, usize),
    negative_ratio: f64,
    rng: &mut impl RngExt,
) -> Result<TupleBatch, TcnError> {
    let t_min = t_min.max(2);
    if t_max < t_min {
        return Err(TcnError::Config(format!(
            "shuffle & learn: t_max {t_max} < t_min {t_min}"
        )));
    }
    let seq = pick_sequence(set, t_max + 3, rng)?;
    let view = rng.random_range(0..set.views.len());
    let len = set.sequences[seq].len();
    let f = |t| FrameRef { seq, view, t };
    let mut batch = TupleBatch {
        rows: Vec::with_capacity(n),
        classes: Vec::with_capacity(n),
    };
    while batch.rows.len() < n {
        let span = rng.random_range(t_min..=t_max);
        let a = rng.random_range(0..len - span);
        let c = a + span;
        let b = rng.random_range(a + 1..c);
        if rng.random_bool(negative_ratio.clamp(0.0, 1.0)) {
            let outside: Vec<usize> = (0..len).filter(|&u| u < a || u > c).collect();
            let Some(&d) = outside.get(rng.random_range(0..outside.len().max(1))) else {
                continue;
            };
            batch.rows.push([f(a), f(d), f(c)]);
            batch.classes.push(0);
        } else {
            batch.rows.push([f(a), f(b), f(c)]);
            batch.classes.push(1);
        }
    }
    Ok(batch)
}
