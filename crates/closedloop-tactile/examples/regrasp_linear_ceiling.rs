//! Diagnostic: how good can a *linear* regrasp policy on a given input be? For each input
//! (the whitened principal components of the whole descriptor — the thesis' input — or
//! of its standardised non-tactile part, `InputSource::State`), a ridge map from the input
//! to the oracle
//! correction (nominal pose − grasp pose) is fitted on a dataset's grasps — the best
//! linear policy a learner could find, found with the answers — and random grasps that
//! fail the shake are regrasped once with it. Prints how many failures each input saves.
//!
//! `cargo run -p closedloop-tactile --example regrasp_linear_ceiling -- DATASET [TRIALS]`

mod diagnostics;

use closedloop_sim::Scene;
use closedloop_tactile::dataset::read_trials;
use closedloop_tactile::hand::{GraspObject, HandSim, MountPose, TrialConfig};
use closedloop_tactile::{
    GraspFeatureConfig, GraspFeatures, GraspSequence, InputSource, PolicyInputConfig, PolicyInputs,
    TactileError,
};
use diagnostics::{combined_features, object_grasps, saves_per_correction};
use nalgebra::{DMatrix, DVector};

/// Ridge map (λ = n / 10) of the policies' form Δ = W φ (no intercept) from inputs to the
/// 6 corrections; one row of W per correction.
fn ridge(x: &[Vec<f64>], y: &[MountPose]) -> Vec<Vec<f64>> {
    let (n, d) = (x.len(), x[0].len());
    let a = DMatrix::from_fn(n, d, |i, j| x[i][j]);
    let gram = a.transpose() * &a + DMatrix::identity(d, d) * (n as f64 / 10.0);
    let chol = gram.cholesky().expect("ridge gram is positive definite");
    (0..6)
        .map(|k| {
            let b = DVector::from_fn(n, |i, _| y[i][k]);
            chol.solve(&(a.transpose() * b)).as_slice().to_vec()
        })
        .collect()
}

fn apply(w: &[Vec<f64>], x: &[f64]) -> MountPose {
    std::array::from_fn(|k| w[k].iter().zip(x).map(|(a, b)| a * b).sum::<f64>())
}

fn main() -> Result<(), TactileError> {
    let mut args = std::env::args().skip(1);
    let path = args
        .next()
        .ok_or_else(|| TactileError::Config("usage: DATASET [TRIALS]".into()))?;
    let trials: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(60);
    let data = read_trials(std::path::Path::new(&path))?;
    let cfg = TrialConfig::default();
    let scene = Scene::load("hand3_tactile_v1").map_err(|e| TactileError::Sim(e.to_string()))?;
    for o in [GraspObject::Cylinder, GraspObject::Box] {
        let g = object_grasps(&data, o);
        let seqs = &g.seqs;
        let nominal = cfg.nominal_pose(o);
        let target: Vec<MountPose> = g
            .trials
            .iter()
            .map(|t| std::array::from_fn(|k| nominal[k] - t.pose[k]))
            .collect();
        // One dictionary per feature setting, each grasp described once.
        let extractors = [
            GraspFeatures::learn(seqs, &GraspFeatureConfig::default())?,
            GraspFeatures::learn(seqs, &combined_features())?,
        ];
        let described = extractors
            .iter()
            .map(|f| f.describe_all(seqs))
            .collect::<Result<Vec<_>, _>>()?;
        // (name, extractor, source, components)
        let variants = [
            ("tactile ST-HMP, 5 PCs", 0, InputSource::Descriptor, 5),
            ("tactile + state, 5 PCs", 1, InputSource::Descriptor, 5),
            ("state part, 5 PCs", 1, InputSource::State, 5),
            ("state part, 10 PCs", 1, InputSource::State, 10),
        ];
        let names: Vec<&str> = variants.iter().map(|v| v.0).collect();
        let inputs = variants
            .iter()
            .map(|&(_, f, source, components)| {
                let cfg = PolicyInputConfig { source, components };
                PolicyInputs::fit(&described[f], extractors[f].state_len(), &cfg)
            })
            .collect::<Result<Vec<_>, _>>()?;
        let input = |v: usize, s: &GraspSequence| -> Result<Vec<f64>, TactileError> {
            inputs[v].components(&extractors[variants[v].1].describe(s)?)
        };
        let maps: Vec<Vec<Vec<f64>>> = variants
            .iter()
            .zip(&inputs)
            .map(|(&(_, f, ..), inp)| {
                let x = described[f]
                    .iter()
                    .map(|d| inp.components(d))
                    .collect::<Result<Vec<_>, _>>()?;
                Ok(ridge(&x, &target))
            })
            .collect::<Result<_, TactileError>>()?;
        let mut sim = HandSim::new(&scene, o, cfg.clone())?;
        // The fitted maps, then the oracle.
        let (failed, saved) = saves_per_correction(
            &mut sim,
            &cfg,
            o,
            trials,
            names.len() + 1,
            |v, pose, rec| {
                Ok(if v == names.len() {
                    std::array::from_fn(|k| nominal[k] - pose[k])
                } else {
                    apply(&maps[v], &input(v, &rec.sequence)?)
                })
            },
        )?;
        println!(
            "{}: {failed} of {trials} random grasps failed; one regrasp by the fitted linear map saves:",
            o.name()
        );
        for (v, n) in names
            .iter()
            .chain(["oracle (back to nominal)"].iter())
            .zip(&saved)
        {
            println!("  {v:28} {n}");
        }
        for (name, map) in names.iter().zip(&maps) {
            let rows: Vec<String> = ["z", "roll", "pitch"]
                .iter()
                .zip(&map[2..5])
                .map(|(d, r)| format!("{d} {:.3?}", r))
                .collect();
            println!("  W of {name}: {}", rows.join("; "));
        }
    }
    Ok(())
}
