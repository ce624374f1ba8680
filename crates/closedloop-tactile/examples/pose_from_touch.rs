//! Diagnostic: how much of a random grasp's pose error (its offset from the nominal top
//! grasp, which a perfect regrasp would undo) can a linear map read from what the regrasp
//! policies see — the k whitened principal components of the combined descriptor, or of its
//! standardised non-tactile part (`InputSource::State`) — and, for
//! comparison, from the raw window means of the 57 electrodes and 13 state values? Ridge
//! regression (standardised inputs clipped to ±3, λ = n) fitted on the first half of an object's grasps,
//! R² on the second half, per pose dimension.
//!
//! `cargo run -p closedloop-tactile --example pose_from_touch -- DATASET` (a dataset of
//! `closedloop tactile collect` with at least 40 grasps of the cylinder and of the box).

mod diagnostics;

use closedloop_tactile::dataset::{GraspTrial, read_trials};
use closedloop_tactile::hand::{GraspObject, MountPose, TrialConfig};
use closedloop_tactile::{
    GraspFeatures, InputSource, PolicyInputConfig, PolicyInputs, TactileError,
};
use diagnostics::{combined_features, object_grasps};
use nalgebra::{DMatrix, DVector};

/// Held-out R² of each pose dimension's error from `rows` (ridge on the first `half`).
fn report(label: &str, rows: &[Vec<f64>], ts: &[&GraspTrial], nominal: &MountPose, half: usize) {
    let d = rows[0].len();
    let mean: Vec<f64> = (0..d)
        .map(|j| rows[..half].iter().map(|r| r[j]).sum::<f64>() / half as f64)
        .collect();
    let sd: Vec<f64> = (0..d)
        .map(|j| {
            let v = rows[..half]
                .iter()
                .map(|r| (r[j] - mean[j]).powi(2))
                .sum::<f64>()
                / half as f64;
            v.sqrt()
        })
        .collect();
    // A value constant over the training half (an electrode never touched) is left out.
    // Standardised values are clipped to ±3 (rarely touched electrodes have outliers).
    let z = |r: &[f64], j: usize| {
        if sd[j] > 1e-6 {
            ((r[j] - mean[j]) / sd[j]).clamp(-3.0, 3.0)
        } else {
            0.0
        }
    };
    let design = |from: usize, to: usize| {
        DMatrix::from_fn(to - from, d + 1, |i, j| {
            if j == d { 1.0 } else { z(&rows[from + i], j) }
        })
    };
    let (a, test) = (design(0, half), design(half, ts.len()));
    let mut line = format!("{label}: held-out R² of x y z roll pitch yaw:");
    for (k, nominal_k) in nominal.iter().enumerate() {
        let err = |i: usize| ts[i].pose[k] - nominal_k;
        let b = DVector::from_fn(half, |i, _| err(i));
        let gram = a.transpose() * &a + DMatrix::identity(d + 1, d + 1) * half as f64;
        let Some(chol) = gram.cholesky() else {
            line += " –";
            continue;
        };
        let w = chol.solve(&(a.transpose() * &b));
        let truth = DVector::from_fn(ts.len() - half, |i, _| err(half + i));
        let m = truth.mean();
        let total: f64 = truth.iter().map(|v| (v - m).powi(2)).sum();
        line += &format!(" {:.2}", 1.0 - (&truth - &test * &w).norm_squared() / total);
    }
    println!("{line}");
}

fn main() -> Result<(), TactileError> {
    let path = std::env::args()
        .nth(1)
        .ok_or_else(|| TactileError::Config("usage: pose_from_touch DATASET".into()))?;
    let trials = read_trials(std::path::Path::new(&path))?;
    let cfg = TrialConfig::default();
    for o in [GraspObject::Cylinder, GraspObject::Box] {
        let g = object_grasps(&trials, o);
        let (ts, seqs) = (&g.trials, &g.seqs);
        let half = ts.len() / 2;
        let nominal = cfg.nominal_pose(o);
        let raw: Vec<Vec<f64>> = seqs.iter().map(|s| s.window_means()).collect();
        report(
            &format!("{} raw means (70)", o.name()),
            &raw,
            ts,
            &nominal,
            half,
        );
        // One dictionary, learned on the first half; every grasp described once.
        let features = GraspFeatures::learn(&seqs[..half], &combined_features())?;
        let described = features.describe_all(seqs)?;
        for (source, k) in [5usize, 20]
            .into_iter()
            .flat_map(|k| [(InputSource::Descriptor, k), (InputSource::State, k)])
        {
            let cfg = PolicyInputConfig {
                source,
                components: k,
            };
            let p = PolicyInputs::fit(&described[..half], features.state_len(), &cfg)?;
            let rows = described
                .iter()
                .map(|d| p.components(d))
                .collect::<Result<Vec<_>, _>>()?;
            report(
                &format!("{} {k} components of the {source:?}", o.name()),
                &rows,
                ts,
                &nominal,
                half,
            );
        }
    }
    Ok(())
}
