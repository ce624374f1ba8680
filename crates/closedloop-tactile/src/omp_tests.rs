use super::*;
use closedloop_core::seed::{rng_from_seed, standard_normal};
use proptest::prelude::*;

fn random_dictionary(h: usize, m: usize, seed: u64) -> DMatrix<f64> {
    let mut rng = rng_from_seed(seed);
    let mut d = DMatrix::from_fn(h, m, |_, _| standard_normal(&mut rng));
    normalise_columns(&mut d);
    d
}

fn residual(d: &DMatrix<f64>, y: &DVector<f64>, code: &SparseCode) -> DVector<f64> {
    y - d * code.dense(d.ncols())
}

#[test]
fn recovers_a_sparse_signal_exactly() {
    let d = random_dictionary(30, 60, 1);
    let coder = OmpCoder::new(&d).expect("unit columns");
    let truth = [(7, 1.5), (22, -0.8), (41, 2.0)];
    let mut y = DVector::zeros(30);
    for (a, v) in truth {
        y += d.column(a) * v;
    }
    let code = coder.encode(y.as_slice(), 3).expect("code");
    let mut got: Vec<(usize, f64)> = code
        .atoms
        .iter()
        .copied()
        .zip(code.values.clone())
        .collect();
    got.sort_by_key(|(a, _)| *a);
    for ((a, v), (ta, tv)) in got.iter().zip(truth) {
        assert_eq!(*a, ta);
        assert!((v - tv).abs() < 1e-9, "{v} vs {tv}");
    }
    assert!(residual(&d, &y, &code).norm() < 1e-9);
}

#[test]
fn batch_codes_equal_single_codes() {
    let d = random_dictionary(9, 24, 2);
    let coder = OmpCoder::new(&d).expect("unit columns");
    let mut rng = rng_from_seed(3);
    let y = DMatrix::from_fn(9, 12, |_, _| standard_normal(&mut rng));
    let x = coder.encode_all(&y, 4).expect("codes");
    for i in 0..12 {
        let col: Vec<f64> = y.column(i).iter().copied().collect();
        let single = coder.encode(&col, 4).expect("code").dense(24);
        assert!((x.column(i) - single).norm() < 1e-12);
    }
}

#[test]
fn refuses_patches_of_another_length_and_unnormalised_codewords() {
    let d = random_dictionary(9, 16, 4);
    let coder = OmpCoder::new(&d).expect("unit columns");
    assert_eq!(
        coder.encode(&[0.0; 4], 2),
        Err(TactileError::PatchSize {
            dictionary: 9,
            patches: 4
        })
    );
    assert!(coder.encode_all(&DMatrix::zeros(8, 3), 2).is_err());
    let mut bad = d.clone();
    bad.column_mut(3).scale_mut(2.0);
    assert!(matches!(OmpCoder::new(&bad), Err(TactileError::Config(_))));
}

#[test]
fn a_zero_signal_has_an_empty_code() {
    let coder = OmpCoder::new(&random_dictionary(9, 16, 5)).expect("unit columns");
    let code = coder.encode(&[0.0; 9], 3).expect("code");
    assert!(code.atoms.is_empty());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// OMP's residual is orthogonal to every picked codeword (the projection step), it
    /// never grows with the sparsity, and the code has at most K distinct non-zeros.
    #[test]
    fn residual_is_orthogonal_to_the_picked_codewords(seed in 0u64..10_000, k in 1usize..6) {
        let d = random_dictionary(12, 30, seed);
        let coder = OmpCoder::new(&d).expect("unit columns");
        let mut rng = rng_from_seed(seed ^ 0xABC);
        let y = DVector::from_fn(12, |_, _| standard_normal(&mut rng));
        let code = coder.encode(y.as_slice(), k).expect("code");
        prop_assert!(code.atoms.len() <= k);
        let mut sorted = code.atoms.clone();
        sorted.sort_unstable();
        sorted.dedup();
        prop_assert_eq!(sorted.len(), code.atoms.len());
        let r = residual(&d, &y, &code);
        for &a in &code.atoms {
            prop_assert!(d.column(a).dot(&r).abs() < 1e-8 * y.norm().max(1.0));
        }
        let fewer = coder.encode(y.as_slice(), k - 1).expect("code");
        prop_assert!(r.norm() <= residual(&d, &y, &fewer).norm() + 1e-10);
    }
}
