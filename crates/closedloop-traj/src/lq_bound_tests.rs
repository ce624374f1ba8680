//! The reference implementation's LQR-FLM and MDGPS rules on the linear-quadratic problem
//! of [`crate::lq_tests`]: the trajectory-wide KL bound, MDGPS' shared step size, its
//! precision-weighted policy fit and on-policy sampling.

use crate::forward::{expected_cost, forward, kl_per_step};
use crate::lq_tests::{LinearEnv, T, cost, exact_model};
use crate::lqr::{LqrConfig, lqr_flm, lqr_flm_trajectory};
use crate::policy::{GlobalPolicy, LinearPolicy};
use crate::trainer::{Algo, LqrBound, PolicyWeights, Scheme, TrainConfig, Trainer};
use crate::{Condition, Tvlg};
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]
    #[test]
    fn the_trajectory_bound_spends_its_whole_budget(ln_eps in (0.002f64).ln()..(2.0f64).ln(),
                                                   ln_var in (0.01f64).ln()..(10.0f64).ln()) {
        let (eps, var) = (ln_eps.exp(), ln_var.exp());
        let (d, q) = exact_model();
        let reference = Tvlg::constant(T, 2, &[0.0], var);
        let r = lqr_flm_trajectory(&reference, &d, &q, &[eps; T], &[1.0; T], &LqrConfig::default());
        let m = forward(&r.controller, &d);
        let total: f64 = kl_per_step(&r.controller, &reference, &m.x_mean, &m.x_cov).iter().sum();
        let budget = eps * T as f64;
        prop_assert!(r.converged, "not converged: total {} budget {}", total, budget);
        prop_assert!((total - budget).abs() <= 0.1 * budget + 1e-12,
            "total KL {} vs budget {}", total, budget);
        // One η for the whole trajectory.
        prop_assert!(r.eta.windows(2).all(|w| w[0] == w[1]) || r.eta.iter().any(|e| *e > 1e10));
    }
}

/// The per-step solution is feasible for the trajectory bound with the same total, so the
/// trajectory bound's expected cost is no higher (up to the search's 10 % tolerance on KL).
#[test]
fn the_trajectory_bound_does_at_least_as_well_as_per_step_bounds() {
    let (d, q) = exact_model();
    let reference = Tvlg::constant(T, 2, &[0.0], 1.0);
    let cfg = LqrConfig::default();
    for eps in [0.01, 0.05, 0.2] {
        let per_step = lqr_flm(&reference, &d, &q, &[eps; T], &[1.0; T], &cfg);
        // Match the total KL the per-step result actually spent.
        let m = forward(&per_step.controller, &d);
        let spent: f64 = kl_per_step(&per_step.controller, &reference, &m.x_mean, &m.x_cov)
            .iter()
            .sum();
        let whole = lqr_flm_trajectory(&reference, &d, &q, &[spent / T as f64; T], &[1.0; T], &cfg);
        let laplace = |c: &Tvlg| expected_cost(&forward(c, &d), &q).iter().sum::<f64>();
        let (a, b) = (laplace(&whole.controller), laplace(&per_step.controller));
        assert!(
            a <= b * 1.01,
            "ε {eps}: trajectory bound {a} vs per-step {b}"
        );
    }
}

fn mdgps(edit: impl Fn(&mut TrainConfig)) -> (Trainer, Vec<f64>, LinearPolicy) {
    let mut cfg = TrainConfig {
        algo: Algo::Lqr,
        scheme: Scheme::Mdgps,
        samples: 8,
        init_variance: 1.0,
        seed: 5,
        ..TrainConfig::default()
    };
    cfg.prior.max_rollouts = 40;
    edit(&mut cfg);
    let conds = vec![Condition::from_seed(0), Condition::from_seed(1)];
    let mut tr = Trainer::new(cfg, conds, T, 2, &[0.0]).expect("valid");
    let mut envs = vec![LinearEnv::new(), LinearEnv::new()];
    let mut pi = LinearPolicy::new(2, 1, 1.0);
    let c = cost();
    let costs = (0..12)
        .map(|_| {
            tr.iterate(&mut envs, &c, Some(&mut pi))
                .expect("iteration")
                .mean_cost
        })
        .collect();
    (tr, costs, pi)
}

/// On the LQ problem the optimal controller is linear, so MDGPS' linear policy can match
/// it: both the off-policy and the on-policy variants drive the sampled cost down to near
/// the local optimum, and the shared step rule keeps one step size for all conditions.
#[test]
fn mdgps_variants_learn_the_linear_quadratic_problem() {
    let (_, off, _) = mdgps(|_| {});
    let (tr, on, pi) = mdgps(|c| c.sample_on_policy = true);
    let (_, uniform, _) = mdgps(|c| {
        c.policy_weights = PolicyWeights::Uniform;
        c.lqr_bound = LqrBound::PerStep;
    });
    for (name, costs) in [
        ("off-policy", &off),
        ("on-policy", &on),
        ("uniform", &uniform),
    ] {
        let (first, last) = (costs[0], *costs.last().expect("ran"));
        assert!(last < 0.6 * first, "{name}: {costs:?}");
    }
    // On-policy, the last samples came from π itself.
    assert!(
        on.last().expect("ran") < &(1.5 * off.last().expect("ran")),
        "{on:?} vs {off:?}"
    );
    let mults: Vec<f64> = tr.locals.iter().map(|l| l.step_mult[0]).collect();
    assert!(mults.windows(2).all(|w| w[0] == w[1]), "{mults:?}");
    // Σ_π = 1 / mean precision: under the locals' covariances, not above all of them.
    let largest = tr
        .locals
        .iter()
        .flat_map(|l| l.controller.covs().iter().map(|c| c[(0, 0)]))
        .fold(0.0, f64::max);
    assert!(pi.covariance()[(0, 0)] <= largest * (1.0 + 1e-9));
}

/// The precision-weighted fit of the default trait method: per-sample scalar weights
/// tr(P)/du, so a sample with ten times the precision pulls the fit ten times harder.
#[test]
fn precision_weights_pull_the_fit_towards_the_surer_targets() {
    let mut pi = LinearPolicy::new(1, 1, 1.0);
    let x = vec![nalgebra::DVector::from_element(1, 1.0); 2];
    let y = vec![
        nalgebra::DVector::from_element(1, 0.0),
        nalgebra::DVector::from_element(1, 1.0),
    ];
    let p = vec![
        nalgebra::DMatrix::from_element(1, 1, 10.0),
        nalgebra::DMatrix::from_element(1, 1, 1.0),
    ];
    pi.fit_precision(&x, &y, &p, 0);
    let u = pi.mean(&[1.0])[0];
    assert!((u - 1.0 / 11.0).abs() < 1e-6, "{u}");
}
