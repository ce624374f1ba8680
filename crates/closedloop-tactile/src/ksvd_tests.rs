use super::*;
use closedloop_core::seed::{rng_from_seed, standard_normal};
use rand::RngExt;

/// Signals made of `k` codewords of a random unit-norm dictionary `h × m`.
fn synthetic(h: usize, m: usize, n: usize, k: usize, seed: u64) -> (DMatrix<f64>, DMatrix<f64>) {
    let mut rng = rng_from_seed(seed);
    let mut d = DMatrix::from_fn(h, m, |_, _| standard_normal(&mut rng));
    normalise_columns(&mut d);
    let mut y = DMatrix::zeros(h, n);
    for i in 0..n {
        let mut used = Vec::new();
        while used.len() < k {
            let a = rng.random_range(0..m);
            if !used.contains(&a) {
                used.push(a);
            }
        }
        for a in used {
            let v = standard_normal(&mut rng);
            let col = y.column(i) + d.column(a) * v;
            y.set_column(i, &col);
        }
    }
    (d, y)
}

/// Aharon et al.'s synthetic experiment in small: K-SVD finds the codewords that generated
/// the signals (up to sign and order).
#[test]
fn recovers_the_generating_dictionary() {
    let (truth, y) = synthetic(16, 24, 1200, 3, 7);
    let cfg = KsvdConfig {
        atoms: 24,
        sparsity: 3,
        iterations: 30,
        seed: 1,
    };
    let learned = learn(&y, &cfg).expect("K-SVD");
    let d = learned.coder.dictionary();
    let found = (0..24)
        .filter(|&t| (0..24).any(|j| truth.column(t).dot(&d.column(j)).abs() > 0.99))
        .count();
    assert!(found >= 20, "recovered {found} of 24 codewords");
    let (first, last) = (learned.rmse[0], *learned.rmse.last().expect("history"));
    // 22 of 24 here (seed 7); the two left are mixtures, a local minimum K-SVD is known
    // for, which keeps the error from reaching zero.
    assert!(last < 0.3 * first, "rmse {first:.4} -> {last:.4}");
}

#[test]
fn codewords_stay_unit_norm_and_the_error_falls() {
    let (_, y) = synthetic(9, 30, 400, 4, 8);
    let cfg = KsvdConfig {
        atoms: 16,
        sparsity: 2,
        iterations: 8,
        seed: 2,
    };
    let learned = learn(&y, &cfg).expect("K-SVD");
    for col in learned.coder.dictionary().column_iter() {
        assert!((col.norm() - 1.0).abs() < 1e-9);
    }
    // Each update is exact for the support it keeps, so up to the re-coding by greedy OMP
    // the error does not grow; over the run it must fall.
    assert!(learned.rmse.last() < learned.rmse.first());
    assert_eq!(learned.rmse.len(), 9);
}

#[test]
fn refuses_too_few_patches_and_empty_settings() {
    let (_, y) = synthetic(9, 30, 10, 2, 9);
    let cfg = KsvdConfig {
        atoms: 16,
        ..KsvdConfig::default()
    };
    assert!(matches!(learn(&y, &cfg), Err(TactileError::Config(_))));
    let zero = KsvdConfig {
        sparsity: 0,
        ..KsvdConfig::default()
    };
    assert!(learn(&y, &zero).is_err());
    let blank = DMatrix::zeros(9, 100);
    assert!(learn(&blank, &KsvdConfig::default()).is_err());
}
