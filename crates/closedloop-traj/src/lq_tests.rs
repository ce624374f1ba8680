//! Linear-quadratic checks of the optimisers against the Riccati solution: a 2-D double
//! integrator x' = A x + B u with cost ½‖x‖² per step and r‖u‖² (the stage layout of
//! [`crate::samples`]), driven from x_0 = (1, 0).

use crate::cost::QuadraticCost;
use crate::dynamics::LinearDynamics;
use crate::forward::{forward, kl_per_step};
use crate::lqr::{LqrConfig, lqr_flm};
use crate::trainer::{Algo, TrainConfig, Trainer};
use crate::{Condition, Tvlg};
use closedloop_core::{
    BoxSpace, Component, CoreError, CostSpec, CostTerm, Env, EnvSpec, EnvState, LossTerm, Outcome,
    ResolvedCost, Schedule, Step, StepInfo, TermKind,
};
use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;

pub(crate) const T: usize = 20;
const R: f64 = 0.05;

fn a() -> DMatrix<f64> {
    DMatrix::from_row_slice(2, 2, &[1.0, 0.1, 0.0, 1.0])
}
fn b() -> DMatrix<f64> {
    DMatrix::from_row_slice(2, 1, &[0.005, 0.1])
}

pub(crate) struct LinearEnv {
    spec: EnvSpec,
    x: DVector<f64>,
    t: usize,
}

impl LinearEnv {
    pub(crate) fn new() -> Self {
        Self {
            spec: EnvSpec {
                name: "double_integrator".into(),
                observation: BoxSpace::unbounded(vec!["p".into(), "v".into()]),
                action: BoxSpace::unbounded(vec!["a".into()]),
                dt_s: 0.1,
                max_episode_steps: T,
            },
            x: DVector::zeros(2),
            t: 0,
        }
    }
}

impl Env for LinearEnv {
    fn spec(&self) -> &EnvSpec {
        &self.spec
    }
    fn reset(&mut self, _seed: u64) -> Result<Vec<f64>, CoreError> {
        self.x = DVector::from_column_slice(&[1.0, 0.0]);
        self.t = 0;
        Ok(self.observe())
    }
    fn step(&mut self, action: &[f64]) -> Result<Step, CoreError> {
        self.x = a() * &self.x + b() * DVector::from_column_slice(action);
        self.t += 1;
        Ok(Step {
            obs: self.observe(),
            reward: 0.0,
            outcome: if self.t >= T {
                Outcome::Truncated
            } else {
                Outcome::Running
            },
            info: StepInfo::default(),
        })
    }
    fn get_state(&self) -> EnvState {
        EnvState {
            values: self.x.as_slice().to_vec(),
            step_index: self.t,
        }
    }
    fn set_state(&mut self, s: &EnvState) -> Result<(), CoreError> {
        self.x = DVector::from_column_slice(&s.values);
        self.t = s.step_index;
        Ok(())
    }
    fn observe(&self) -> Vec<f64> {
        self.x.as_slice().to_vec()
    }
}

pub(crate) fn cost() -> ResolvedCost {
    let spec = CostSpec {
        terms: vec![
            CostTerm {
                name: "state".into(),
                kind: TermKind::State {
                    loss: LossTerm {
                        alpha: 1.0,
                        beta: 0.0,
                        gamma: 0.0,
                        shape: closedloop_core::LossShape::Sqrt,
                    },
                    z: vec![
                        Component::minus_const("p", 0.0),
                        Component::minus_const("v", 0.0),
                    ],
                },
                weight: Schedule::Constant(1.0),
            },
            CostTerm {
                name: "u".into(),
                kind: TermKind::Action,
                weight: Schedule::Constant(R),
            },
        ],
    };
    ResolvedCost::resolve(&spec, &["p".to_string(), "v".to_string()]).expect("names exist")
}

/// Riccati gains K_t and the optimal cost from x_0.
fn riccati() -> (Vec<DMatrix<f64>>, f64) {
    let (a, b) = (a(), b());
    let mut v = DMatrix::identity(2, 2);
    let mut gains = vec![DMatrix::zeros(1, 2); T];
    for t in (0..T).rev() {
        let q = if t == 0 {
            DMatrix::zeros(2, 2)
        } else {
            DMatrix::identity(2, 2)
        };
        let quu = DMatrix::identity(1, 1) * (2.0 * R) + b.transpose() * &v * &b;
        let qux = b.transpose() * &v * &a;
        let k = -quu.clone().try_inverse().expect("PD") * &qux;
        v = q + a.transpose() * &v * &a + qux.transpose() * &k;
        gains[t] = k;
    }
    let x0 = DVector::from_column_slice(&[1.0, 0.0]);
    (gains, 0.5 * (x0.transpose() * v * x0)[(0, 0)])
}

pub(crate) fn exact_model() -> (LinearDynamics, QuadraticCost) {
    let mut fm = DMatrix::zeros(2, 3);
    fm.view_mut((0, 0), (2, 2)).copy_from(&a());
    fm.view_mut((0, 2), (2, 1)).copy_from(&b());
    let d = LinearDynamics {
        fm: vec![fm; T],
        fv: vec![DVector::zeros(2); T],
        noise: vec![DMatrix::identity(2, 2) * 1e-10; T],
        x0_mean: DVector::from_column_slice(&[1.0, 0.0]),
        x0_cov: DMatrix::identity(2, 2) * 1e-10,
    };
    let mut cm = vec![DMatrix::zeros(3, 3); T + 1];
    for (t, c) in cm.iter_mut().enumerate() {
        if t > 0 {
            c.view_mut((0, 0), (2, 2)).fill_with_identity();
        }
        if t < T {
            c[(2, 2)] = 2.0 * R;
        }
    }
    let q = QuadraticCost {
        cm,
        cv: vec![DVector::zeros(3); T + 1],
        cc: vec![0.0; T + 1],
    };
    (d, q)
}

#[test]
fn unconstrained_lqr_flm_is_the_riccati_solution() {
    let (d, q) = exact_model();
    let reference = Tvlg::constant(T, 2, &[0.0], 1.0);
    let cfg = LqrConfig::default();
    let r = lqr_flm(&reference, &d, &q, &[1e6; T], &[1e-8; T], &cfg);
    let (gains, _) = riccati();
    for t in 0..T {
        assert!(
            (&r.controller.gains[t] - &gains[t]).norm() < 1e-4,
            "step {t}"
        );
        assert!(r.controller.offsets[t].norm() < 1e-6);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    #[test]
    fn lqr_flm_meets_every_per_step_kl_bound(ln_eps in (0.002f64).ln()..(5.0f64).ln(),
                                             ln_var in (0.01f64).ln()..(10.0f64).ln()) {
        // Log-uniform: ε over 3.4 decades, the reference variance over three.
        let (eps, var) = (ln_eps.exp(), ln_var.exp());
        let (d, q) = exact_model();
        let reference = Tvlg::constant(T, 2, &[0.0], var);
        let r = lqr_flm(&reference, &d, &q, &[eps; T], &[1.0; T], &LqrConfig::default());
        let m = forward(&r.controller, &d);
        let kl = kl_per_step(&r.controller, &reference, &m.x_mean, &m.x_cov);
        for t in 0..T {
            prop_assert!(kl[t].is_finite());
            prop_assert!(kl[t] <= 1.1 * eps, "step {} KL {} > {}", t, kl[t], eps);
            prop_assert!(kl[t] >= 0.9 * eps || r.eta[t] <= 1e-8 * 1.0001,
                "step {} KL {} well under {} with η {}", t, kl[t], eps, r.eta[t]);
        }
    }
}

fn train(algo: Algo, iterations: usize) -> (Trainer, Vec<f64>) {
    train_with(algo, iterations, |_| {})
}

/// [`train`] with `edit` applied to its configuration.
fn train_with(
    algo: Algo,
    iterations: usize,
    edit: impl Fn(&mut TrainConfig),
) -> (Trainer, Vec<f64>) {
    let cfg = TrainConfig {
        algo,
        samples: 8,
        init_variance: 1.0,
        seed: 11,
        ..TrainConfig::default()
    };
    let mut cfg = cfg;
    // On this exactly linear system the prior only adds information: keep 5 iterations of
    // 8 rollouts in it (the reference's 20 leaves the noise-free controller 0.28 % above
    // the optimum after 15 iterations instead of < 0.2 %).
    cfg.prior.max_rollouts = 40;
    edit(&mut cfg);
    let mut tr = Trainer::new(cfg, vec![Condition::from_seed(0)], T, 2, &[0.0]).expect("valid");
    let mut envs = vec![LinearEnv::new(), LinearEnv::new()];
    let c = cost();
    let costs = (0..iterations)
        .map(|_| {
            tr.iterate(&mut envs, &c, None)
                .expect("iteration")
                .mean_cost
        })
        .collect();
    (tr, costs)
}

#[test]
fn lqr_flm_converges_to_the_optimal_cost() {
    use crate::trainer::LqrBound;
    // The trajectory bound reaches the optimum's sampled cost by iteration 3 (per step: ~8)
    // and then drifts up slowly (5.888 → 5.911 by iteration 40): like the reference's, the
    // search spends the whole KL budget even when nothing is left to gain, and the step
    // rule shrinks it only gradually (multiplier 0.05 by then).
    for (bound, iterations) in [(LqrBound::PerStep, 15), (LqrBound::Trajectory, 6)] {
        lqr_flm_converges_with(bound, iterations);
    }
}

fn lqr_flm_converges_with(bound: crate::trainer::LqrBound, iterations: usize) {
    let (_, opt) = riccati();
    let (tr, costs) = train_with(Algo::Lqr, iterations, |c| c.lqr_bound = bound);
    let last = *costs.last().expect("ran");
    // The sampled cost includes the exploration noise, which shrinks as C_t does.
    assert!(
        last < opt * 1.05,
        "LQR-FLM ({bound:?}) {last} vs optimum {opt}: {costs:?}"
    );
    // The noise-free rollout of the mean controller is optimal: the Riccati controller's
    // cost from x_0 (the direction of the optimum the cost is flat in is left loose).
    let c = &tr.locals[0].controller;
    let mut x = DVector::from_column_slice(&[1.0, 0.0]);
    let mut total = 0.0;
    for t in 0..T {
        let u = c.mean_action(t, x.as_slice());
        total += R * u.norm_squared();
        x = a() * &x + b() * u;
        total += 0.5 * x.norm_squared();
    }
    assert!(
        total < opt * 1.002,
        "mean controller ({bound:?}) {total} vs optimum {opt}; sampled {costs:?}; mult {:?}",
        tr.locals[0].step_mult[0]
    );
}

#[test]
fn pilqr_on_a_linear_quadratic_problem_has_no_residual_and_matches_lqr_flm() {
    let (_, opt) = riccati();
    let (tr, costs) = train(Algo::Pilqr, 15);
    let last = *costs.last().expect("ran");
    assert!(
        last < opt * 1.05,
        "PILQR {last} vs optimum {opt}: {costs:?}"
    );
    for s in &tr.history[1..] {
        let rho = s.local[0].residual_ratio.expect("PILQR reports it");
        assert!(
            rho < 1e-2, // not exactly 0: the GMM prior biases the fit a little (reacher: 0.1-0.3)
            "residual ratio {rho} on an exactly linear-quadratic problem"
        );
    }
}

/// The residual rule grows the LQR step where the model explains the costs (here: exactly);
/// the reference door experiment's `const` rule keeps every multiplier at 1.
#[test]
fn pilqr_step_rules() {
    use crate::pilqr::StepRule;
    let mults = |rule: StepRule| {
        let (tr, _) = train_with(Algo::Pilqr, 4, |c| c.pilqr.step_rule = rule);
        tr.history
            .iter()
            .map(|s| s.local[0].step_mult)
            .collect::<Vec<f64>>()
    };
    let adaptive = mults(StepRule::ResPercent);
    assert!(adaptive[3] > 1.5, "{adaptive:?}");
    let constant = mults(StepRule::Const);
    assert!(constant.iter().all(|m| *m == 1.0), "{constant:?}");
}

#[test]
fn pi2_improves_on_the_initial_controller() {
    let (_, costs) = train(Algo::Pi2, 15);
    assert!(costs[14] < 0.5 * costs[0], "{costs:?}");
}

#[test]
fn an_unusable_model_step_keeps_the_reference_downstream_and_ends_the_search() {
    let (mut d, q) = exact_model();
    d.fm[10][(0, 0)] = f64::NAN;
    let reference = Tvlg::constant(T, 2, &[0.0], 0.5);
    let eps = 0.5;
    let r = lqr_flm(
        &reference,
        &d,
        &q,
        &[eps; T],
        &[1.0; T],
        &LqrConfig::default(),
    );
    let c = &r.controller;
    assert!(
        c.gains.iter().all(|m| m.iter().all(|v| v.is_finite()))
            && c.offsets.iter().all(|m| m.iter().all(|v| v.is_finite()))
            && c.covs().iter().all(|m| m.iter().all(|v| v.is_finite())),
        "non-finite controller"
    );
    // Upstream steps still meet their bound; from the broken step on, the KL cannot be
    // measured, so the controller is the reference there (η_t at its largest), and the
    // search says it did not converge instead of spending all its passes.
    for t in 0..10 {
        assert!(
            (0.9 * eps..=1.1 * eps).contains(&r.kl[t]),
            "step {t}: {}",
            r.kl[t]
        );
    }
    for t in 10..T {
        assert!(r.eta[t] >= 1e15, "step {t}: η {}", r.eta[t]);
        assert!(
            (&c.gains[t] - &reference.gains[t]).norm() < 1e-9,
            "step {t}"
        );
    }
    assert!(!r.converged);
    assert!(r.iterations < 40, "{} passes", r.iterations);
}
