//! One evaluation of an embedder on a labelled set: both metrics of [`crate::metrics`],
//! the embedding throughput, and a 2-D PCA projection of every frame's embedding with its
//! view and embodiment (the thesis' Figs. A.8 / A.9 use t-SNE; PCA is deterministic and
//! needs no tuning).

use crate::TcnError;
use crate::dataset::SequenceSet;
use crate::metrics::{ClassificationError, alignment_error, classification_error};
use crate::model::{Embedder, SetEmbeddings};
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// Metrics of one embedder on one set.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EvalReport {
    /// Alignment error (fraction of a video), over `alignment_pairs` video pairs.
    pub alignment_error: Option<f64>,
    /// Video pairs behind the alignment error.
    pub alignment_pairs: usize,
    /// Classification errors, when the set is labelled.
    pub classification: Option<ClassificationError>,
    /// Frames embedded per second.
    pub frames_per_s: f64,
}

/// Embeds `set` and computes the metrics; a metric the data cannot support (no key
/// frames, no labels) is `None` unless `require` asks for it, then it is an error.
pub fn evaluate(
    set: &SequenceSet,
    embedder: &Embedder,
    require: bool,
) -> Result<(EvalReport, SetEmbeddings), TcnError> {
    let t0 = Instant::now();
    let emb = embedder.embed_set(set)?;
    let frames: usize = emb.iter().flatten().map(Vec::len).sum();
    let frames_per_s = frames as f64 / t0.elapsed().as_secs_f64().max(1e-9);
    let (alignment_error, alignment_pairs) = match alignment_error(set, &emb) {
        Ok((e, p)) => (Some(e), p),
        Err(e) if require => return Err(e),
        Err(_) => (None, 0),
    };
    let classification = match classification_error(set, &emb) {
        Ok(c) => Some(c),
        Err(e) if require => return Err(e),
        Err(_) => None,
    };
    Ok((
        EvalReport {
            alignment_error,
            alignment_pairs,
            classification,
            frames_per_s,
        },
        emb,
    ))
}

/// A frame's 2-D projection with what it shows.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ProjectedFrame {
    /// First two principal components.
    pub xy: [f64; 2],
    /// Sequence index.
    pub seq: usize,
    /// View index.
    pub view: usize,
    /// Frame index.
    pub t: usize,
}

/// Projects every embedding onto its first two principal components (power iteration
/// with deflation on the covariance).
pub fn pca2(emb: &SetEmbeddings) -> Vec<ProjectedFrame> {
    let mut rows = Vec::new();
    for (s, views) in emb.iter().enumerate() {
        for (v, frames) in views.iter().enumerate() {
            for (t, e) in frames.iter().enumerate() {
                rows.push((
                    s,
                    v,
                    t,
                    e.iter().map(|&x| f64::from(x)).collect::<Vec<f64>>(),
                ));
            }
        }
    }
    let Some(d) = rows.first().map(|r| r.3.len()) else {
        return Vec::new();
    };
    let n = rows.len() as f64;
    let mean: Vec<f64> = (0..d)
        .map(|j| rows.iter().map(|r| r.3[j]).sum::<f64>() / n)
        .collect();
    let mut cov = vec![0.0; d * d];
    for r in &rows {
        for i in 0..d {
            for j in 0..d {
                cov[i * d + j] += (r.3[i] - mean[i]) * (r.3[j] - mean[j]) / n;
            }
        }
    }
    let mut axes: Vec<Vec<f64>> = Vec::new();
    for k in 0..2 {
        let mut v: Vec<f64> = (0..d).map(|i| if i % 2 == k { 1.0 } else { 0.5 }).collect();
        for _ in 0..200 {
            let mut w: Vec<f64> = (0..d)
                .map(|i| (0..d).map(|j| cov[i * d + j] * v[j]).sum())
                .collect();
            for a in &axes {
                let p: f64 = w.iter().zip(a).map(|(x, y)| x * y).sum();
                w.iter_mut().zip(a).for_each(|(x, y)| *x -= p * y);
            }
            let norm = w.iter().map(|x| x * x).sum::<f64>().sqrt();
            if norm < 1e-15 {
                break;
            }
            v = w.into_iter().map(|x| x / norm).collect();
        }
        axes.push(v);
    }
    rows.into_iter()
        .map(|(seq, view, t, e)| {
            let c = |a: &[f64]| {
                e.iter()
                    .zip(&mean)
                    .zip(a)
                    .map(|((x, m), y)| (x - m) * y)
                    .sum()
            };
            ProjectedFrame {
                xy: [c(&axes[0]), c(&axes[1])],
                seq,
                view,
                t,
            }
        })
        .collect()
}
