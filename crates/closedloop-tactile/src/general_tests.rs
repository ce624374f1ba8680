use super::*;
use closedloop_core::seed::{rng_from_seed, standard_normal};

fn task(n: usize, seed: u64) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let mut rng = rng_from_seed(seed);
    let x: Vec<Vec<f64>> = (0..n)
        .map(|_| (0..3).map(|_| standard_normal(&mut rng)).collect())
        .collect();
    let y = x
        .iter()
        .map(|r| {
            vec![
                r[0].sin() + 0.5 * r[1] + 0.01 * standard_normal(&mut rng),
                (r[0] * r[2]).tanh() - 0.3 + 0.01 * standard_normal(&mut rng),
            ]
        })
        .collect();
    (x, y)
}

#[test]
fn the_thesis_network_has_546_parameters() {
    let (x, _) = task(30, 1);
    let x20: Vec<Vec<f64>> = x
        .iter()
        .map(|r| r.iter().cycle().take(20).copied().collect())
        .collect();
    let y6: Vec<Vec<f64>> = x
        .iter()
        .map(|r| r.iter().cycle().take(6).copied().collect())
        .collect();
    let cfg = GeneralPolicyConfig {
        max_epochs: 1,
        ..GeneralPolicyConfig::default()
    };
    let (net, _) = GeneralPolicy::fit((&x20, &y6), (&x20, &y6), &cfg).expect("fit");
    assert_eq!(net.parameters(), 546);
}

/// The analytic Jacobian behind the LM step matches central differences of the outputs.
#[test]
fn normal_equations_match_a_numerical_jacobian() {
    let (x, y) = task(12, 2);
    let cfg = GeneralPolicyConfig {
        hidden: 4,
        max_epochs: 0,
        ..GeneralPolicyConfig::default()
    };
    let (net, _) = GeneralPolicy::fit((&x, &y), (&x, &y), &cfg).expect("fit");
    let data = net.standardised((&x, &y));
    let (jtj, jte) = net.normal_equations(&data);
    let p = net.parameters();
    let rows = data.len() * 2;
    let mut j = DMatrix::zeros(rows, p);
    let mut e = DVector::zeros(rows);
    for q in 0..p {
        let (mut plus, mut minus) = (net.theta.clone(), net.theta.clone());
        plus[q] += 1e-6;
        minus[q] -= 1e-6;
        for (n, (z, t)) in data.iter().enumerate() {
            let (yp, _) = net.forward(&plus, z);
            let (ym, _) = net.forward(&minus, z);
            let (y0, _) = net.forward(&net.theta, z);
            for k in 0..2 {
                j[(n * 2 + k, q)] = (yp[k] - ym[k]) / 2e-6;
                e[n * 2 + k] = t[k] - y0[k];
            }
        }
    }
    assert!((j.tr_mul(&j) - jtj).amax() < 1e-5);
    assert!((j.tr_mul(&e) - jte).amax() < 1e-5);
}

#[test]
fn learns_a_smooth_map_and_keeps_the_best_validation_epoch() {
    let (x, y) = task(500, 3);
    let (tx, ty) = (&x[..300], &y[..300]);
    let (vx, vy) = (&x[300..400], &y[300..400]);
    let cfg = GeneralPolicyConfig {
        hidden: 10,
        ..GeneralPolicyConfig::default()
    };
    let (net, hist) = GeneralPolicy::fit((tx, ty), (vx, vy), &cfg).expect("fit");
    let best = hist.val_mse.iter().copied().fold(f64::INFINITY, f64::min);
    assert_eq!(hist.val_mse[hist.best_epoch], best);
    // Test-set R² on each output.
    for k in 0..2 {
        let t: Vec<f64> = y[400..].iter().map(|r| r[k]).collect();
        let mean = t.iter().sum::<f64>() / t.len() as f64;
        let ss_tot: f64 = t.iter().map(|v| (v - mean).powi(2)).sum();
        let ss_res: f64 = x[400..]
            .iter()
            .zip(&t)
            .map(|(r, v)| (net.act(r).expect("act")[k] - v).powi(2))
            .sum();
        assert!(
            1.0 - ss_res / ss_tot > 0.95,
            "output {k}: R² {}",
            1.0 - ss_res / ss_tot
        );
    }
}

#[test]
fn refuses_mismatched_splits_and_inputs() {
    let (x, y) = task(20, 4);
    let short: Vec<Vec<f64>> = x.iter().map(|r| r[..2].to_vec()).collect();
    let cfg = GeneralPolicyConfig::default();
    assert!(GeneralPolicy::fit((&x, &y), (&short, &y), &cfg).is_err());
    assert!(GeneralPolicy::fit((&x, &y[..5]), (&x, &y), &cfg).is_err());
    let (net, _) = GeneralPolicy::fit(
        (&x, &y),
        (&x, &y),
        &GeneralPolicyConfig {
            max_epochs: 2,
            ..cfg
        },
    )
    .expect("fit");
    assert!(matches!(net.act(&[0.0; 2]), Err(TactileError::Shape(_))));
}
