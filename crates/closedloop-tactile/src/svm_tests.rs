use super::*;
use crate::crossval::{cross_validate, stratified_folds};
use crate::moments::standardise;
use closedloop_core::seed::{Rng, rng_from_seed, standard_normal};

/// `n` examples per class of two Gaussians in `dim` dimensions whose means differ by
/// `gap` along the first axis (unit variance).
fn blobs(n: usize, dim: usize, gap: f64, rng: &mut Rng) -> (Vec<Vec<f64>>, Vec<bool>) {
    let (mut x, mut y) = (Vec::new(), Vec::new());
    for i in 0..2 * n {
        let label = i % 2 == 0;
        let mut row: Vec<f64> = (0..dim).map(|_| standard_normal(rng)).collect();
        row[0] += if label { gap / 2.0 } else { -gap / 2.0 };
        x.push(row);
        y.push(label);
    }
    (x, y)
}

fn primal(svm: &LinearSvm, w: &[f64], b: f64, x: &[Vec<f64>], y: &[bool], c: f64) -> f64 {
    let reg = 0.5 * (dot(w, w) + b * b);
    let loss: f64 = x
        .iter()
        .zip(y)
        .map(|(r, &l)| {
            let z = standardise(r, &svm.mean, &svm.scale);
            let s = if l { 1.0 } else { -1.0 };
            (1.0 - s * (dot(w, &z) + b)).max(0.0)
        })
        .sum();
    reg + c * loss
}

#[test]
fn separates_separable_data() {
    let mut rng = rng_from_seed(1);
    let (x, y) = blobs(100, 5, 8.0, &mut rng);
    let svm = LinearSvm::fit(&x, &y, &SvmConfig::default()).expect("fit");
    assert_eq!(svm.accuracy(&x, &y).expect("acc"), 1.0);
    let (tx, ty) = blobs(200, 5, 8.0, &mut rng);
    assert!(svm.accuracy(&tx, &ty).expect("acc") > 0.99);
}

/// The dual solution is the primal optimum: no small perturbation of (w, b) lowers the
/// primal objective ½‖(w, b)‖² + C Σ hinge.
#[test]
fn the_solution_minimises_the_primal_objective() {
    let mut rng = rng_from_seed(2);
    let (x, y) = blobs(60, 4, 1.5, &mut rng);
    let cfg = SvmConfig {
        c: 0.5,
        tolerance: 1e-6,
        max_epochs: 20_000,
        ..SvmConfig::default()
    };
    let svm = LinearSvm::fit(&x, &y, &cfg).expect("fit");
    let best = primal(&svm, &svm.w, svm.b, &x, &y, cfg.c);
    for _ in 0..200 {
        let w: Vec<f64> = svm
            .w
            .iter()
            .map(|v| v + 0.02 * standard_normal(&mut rng))
            .collect();
        let b = svm.b + 0.02 * standard_normal(&mut rng);
        let other = primal(&svm, &w, b, &x, &y, cfg.c);
        assert!(
            other >= best - 1e-4 * best.abs().max(1.0),
            "{other} < {best}"
        );
    }
}

/// On overlapping classes cross-validated accuracy approaches the Bayes rate, Φ(gap / 2).
#[test]
fn cross_validated_accuracy_approaches_the_bayes_rate() {
    let mut rng = rng_from_seed(3);
    let (x, y) = blobs(400, 3, 2.0, &mut rng);
    let cv = cross_validate(&x, &y, 5, &SvmConfig::default()).expect("cv");
    // Φ(1) = 0.841.
    assert!(
        (cv.accuracy - 0.841).abs() < 0.04,
        "accuracy {}",
        cv.accuracy
    );
    assert_eq!(cv.fold_accuracy.len(), 5);
    assert!((cv.stable_fraction - 0.5).abs() < 1e-12);
}

#[test]
fn folds_keep_the_class_balance() {
    let y: Vec<bool> = (0..50).map(|i| i % 5 == 0).collect();
    let f = stratified_folds(&y, 5, 7).expect("folds");
    for k in 0..5 {
        let stable = (0..50).filter(|&i| f[i] == k && y[i]).count();
        let all = (0..50).filter(|&i| f[i] == k).count();
        assert_eq!((stable, all), (2, 10));
    }
}

#[test]
fn refuses_one_class_folds_and_malformed_input() {
    let mut rng = rng_from_seed(4);
    let (x, _) = blobs(10, 2, 1.0, &mut rng);
    let all_stable = vec![true; x.len()];
    assert!(matches!(
        LinearSvm::fit(&x, &all_stable, &SvmConfig::default()),
        Err(TactileError::DegenerateFold(_))
    ));
    // One failed grasp among 20: the fold that tests it trains on stable grasps only.
    let mut one_failed = vec![true; x.len()];
    one_failed[3] = false;
    assert!(matches!(
        cross_validate(&x, &one_failed, 5, &SvmConfig::default()),
        Err(TactileError::DegenerateFold(_))
    ));
    assert!(cross_validate(&x, &one_failed, 1, &SvmConfig::default()).is_err());
    let y: Vec<bool> = (0..x.len()).map(|i| i % 2 == 0).collect();
    assert!(LinearSvm::fit(&x, &y[..5], &SvmConfig::default()).is_err());
    let svm = LinearSvm::fit(&x, &y, &SvmConfig::default()).expect("fit");
    assert!(matches!(svm.decision(&[1.0]), Err(TactileError::Shape(_))));
    let mut ragged = x.clone();
    ragged[2].push(0.0);
    assert!(LinearSvm::fit(&ragged, &y, &SvmConfig::default()).is_err());
}

/// With one stable grasp per nine failed ones on overlapping classes, the plain SVM finds
/// few of the stable ones; the balanced one finds more of them (at some cost in failed
/// grasps called stable).
#[test]
fn balancing_the_classes_recalls_the_rare_one() {
    let mut rng = rng_from_seed(8);
    let (mut x, mut y) = (Vec::new(), Vec::new());
    for i in 0..400 {
        let stable = i % 10 == 0;
        let mut row: Vec<f64> = (0..3).map(|_| standard_normal(&mut rng)).collect();
        row[0] += if stable { 1.0 } else { -0.25 };
        x.push(row);
        y.push(stable);
    }
    let recall = |svm: &LinearSvm| {
        let hits = (0..x.len())
            .filter(|&i| y[i] && svm.predict(&x[i]).expect("predict"))
            .count();
        hits as f64 / 40.0
    };
    let plain = LinearSvm::fit(&x, &y, &SvmConfig::default()).expect("fit");
    let balanced = LinearSvm::fit(
        &x,
        &y,
        &SvmConfig {
            balanced: true,
            ..SvmConfig::default()
        },
    )
    .expect("fit");
    let (p, b) = (recall(&plain), recall(&balanced));
    assert!(
        p < 0.3 && b > 0.6,
        "recall of the stable grasps: plain {p}, balanced {b}"
    );
}
