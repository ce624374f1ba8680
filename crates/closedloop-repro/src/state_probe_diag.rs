//! The state probe's two failure diagnostics (see the parent module): where the final
//! policy misses the door handle on the test poses, and how far the policy's noise-free
//! rollouts stray from the local controllers it was fitted to.

use super::ArmOnly;
use closedloop_core::{Env, ResolvedCost};
use closedloop_traj::eval::{EvalSummary, evaluate};
use closedloop_traj::{Condition, NoisyPolicy, Trainer};

/// The noise-free rollout of `policy` from `cond`: observations x_0..x_{T−1}.
fn rollout(
    env: &mut ArmOnly,
    policy: &dyn NoisyPolicy,
    cond: &Condition,
    horizon: usize,
) -> Vec<Vec<f64>> {
    let du = env.spec().action.dim();
    let mut x = cond.reset(env).expect("reset");
    let mut xs = Vec::with_capacity(horizon);
    for t in 0..horizon {
        xs.push(x.clone());
        let mut u = policy.act(t, &x, &vec![0.0; du]);
        env.spec().action.clip(&mut u);
        x = env.step(&u).expect("step").obs;
    }
    xs.push(x);
    xs
}

/// The distance of the three coordinates at `a` and `b` of `x` and `y`.
fn gap(x: &[f64], a: usize, y: &[f64], b: usize) -> f64 {
    (0..3)
        .map(|i| (x[a + i] - y[b + i]).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// Per test pose: the end effector's closest approach to the handle over steps 28–39 (the
/// gripper closes at 32) and the hinge angle at the end.
pub(super) fn misses(
    env: &mut ArmOnly,
    policy: &dyn NoisyPolicy,
    tests: &[Condition],
    horizon: usize,
) {
    let names = env.spec().observation.names.clone();
    let at = |n: &str| names.iter().position(|m| m == n).expect("name");
    let (ee, h, hinge) = (at("site:ee:x"), at("site:handle:x"), at("qpos:hinge"));
    for c in tests {
        let xs = rollout(env, policy, c, horizon);
        let near = xs[28..40.min(xs.len())]
            .iter()
            .map(|x| gap(x, ee, x, h))
            .fold(f64::INFINITY, f64::min);
        eprintln!(
            "  test: ee-handle closest at t 28-39 {:.1} mm, hinge at the end {:.2} rad",
            1000.0 * near,
            xs[xs.len() - 1][hinge]
        );
    }
}

/// The local controllers' noise-free success on their instances, and per instance the end
/// effector's distance between the controller's and the policy's noise-free rollouts.
pub(super) fn tracking(
    envs: &mut [ArmOnly],
    tr: &Trainer,
    policy: &dyn NoisyPolicy,
    conds: &[Condition],
    horizon: usize,
    cost: &ResolvedCost,
) {
    let locals: Vec<&dyn NoisyPolicy> = tr
        .locals
        .iter()
        .map(|l| &l.controller as &dyn NoisyPolicy)
        .collect();
    let ok =
        EvalSummary::of(&evaluate(envs, &locals, conds, horizon, cost).expect("eval")).success_rate;
    eprintln!(
        "  local controllers noise-free on their instances: {:.0} %",
        100.0 * ok
    );
    let env = &mut envs[0];
    let ee = env
        .spec()
        .observation
        .names
        .iter()
        .position(|n| n == "site:ee:x")
        .expect("ee");
    for (m, c) in conds.iter().enumerate() {
        let a = rollout(env, &tr.locals[m].controller, c, horizon);
        let b = rollout(env, policy, c, horizon);
        let mm = |t: usize| 1000.0 * gap(&a[t], ee, &b[t], ee);
        eprintln!(
            "  instance {m}: ee gap mm at t=10 {:.1}, 20 {:.1}, 32 {:.1}, 40 {:.1}, 60 {:.1}, 99 {:.1}",
            mm(10),
            mm(20),
            mm(32),
            mm(40),
            mm(60),
            mm(99)
        );
    }
}
