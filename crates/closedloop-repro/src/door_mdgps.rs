//! Fig. 3.4's network on the reference scene: MDGPS-PILQR on `door_ref_v1` with the
//! author's experiment (`experiments/mjc_door_opening_pilqr`: `AlgorithmMDGPSPILQR`,
//! `sample_on_policy` with 'replace', 20 rollouts × 20 iterations from the four corners of
//! the base square) and its network (2×100 ReLU on the joint angles and velocities only,
//! 4 000 Adam steps of 25 per fit ≈ 12 passes over the 8 000 samples, precision-weighted),
//! tested noise-free from 100 random base positions in the square. Success: the hinge ends
//! within 0.2 rad of −1.0 rad.
//!
//! Not the reference's: the policy linearisation is our regression under one
//! trajectory-wide prior, not its 20-cluster policy GMM (docs/results/reference_audit.md).

use crate::ReproError;
use crate::run::{GlobalFamily, RunOptions, make_envs, run_traj, task_cost};
use closedloop_core::{Env, SeedSeq};
use closedloop_sim::Scene;
use closedloop_traj::eval::{EvalSummary, evaluate};
use closedloop_traj::policy::NoisyGlobal;
use closedloop_traj::{Algo, Condition, NoisyPolicy, Scheme, TrainConfig};
use serde_json::{Value, json};

const SCENE: &str = "door_ref_v1";

/// One seed's outcome.
pub struct NetworkRun {
    /// The seed.
    pub seed: u64,
    /// The network's noise-free episodes from the random test positions.
    pub test: EvalSummary,
    /// Per iteration: the mean final |hinge − target| of the (on-policy) rollouts.
    pub curve: Vec<f64>,
}

/// State indices of the joint angles and velocities (`qpos:*`, `qvel:*`) in the state.
pub fn joint_inputs(names: &[String]) -> Vec<usize> {
    names
        .iter()
        .enumerate()
        .filter(|(_, n)| n.starts_with("qpos:") || n.starts_with("qvel:"))
        .map(|(i, _)| i)
        .collect()
}

/// Trains and tests the network for each of `seeds` seeds from `seed`.
#[allow(clippy::too_many_arguments)]
pub fn run(
    iterations: usize,
    samples: usize,
    horizon: Option<usize>,
    tests: usize,
    seeds: usize,
    seed: u64,
    threads: usize,
    progress: &dyn Fn(&str),
) -> Result<(Vec<NetworkRun>, Value), ReproError> {
    let scene = Scene::load(SCENE)?;
    let mut envs = make_envs(&scene, threads)?;
    let cost = task_cost(&envs[0])?;
    let inputs = joint_inputs(&envs[0].spec().observation.names);
    let mut runs = Vec::new();
    let mut json_runs = Vec::new();
    for s in 0..seeds {
        progress(&format!("MDGPS-PILQR network, seed {s}"));
        let mut cfg = TrainConfig {
            algo: Algo::Pilqr,
            scheme: Scheme::Mdgps,
            samples,
            sample_on_policy: true,
            seed: seed.wrapping_add(1000 * s as u64),
            ..TrainConfig::default()
        };
        crate::reference::apply_reference(&envs[0], &mut cfg)?;
        let r = run_traj(
            SCENE,
            "thesis",
            cfg.clone(),
            iterations,
            &RunOptions {
                horizon,
                threads,
                policy: GlobalFamily::MlpOn {
                    hidden: vec![100, 100],
                    inputs: inputs.clone(),
                    epochs: 12,
                    batch: 25,
                },
            },
        )?;
        let pi = r
            .policy
            .ok_or_else(|| ReproError::Usage("MDGPS trained no policy".into()))?;
        let test_seeds = SeedSeq::new(cfg.seed ^ 0xD00B_7E57);
        let conds: Vec<Condition> = (0..tests)
            .map(|i| Condition::from_seed(test_seeds.child(i as u64)))
            .collect();
        let noisy = NoisyGlobal::new(pi.as_ref());
        let policies: Vec<&dyn NoisyPolicy> = vec![&noisy as &dyn NoisyPolicy; tests];
        let eps = evaluate(&mut envs, &policies, &conds, r.trainer.horizon, &cost)?;
        let test = EvalSummary::of(&eps);
        let curve: Vec<f64> = r
            .history
            .iter()
            .map(|h| h.final_distance.iter().sum::<f64>() / h.final_distance.len().max(1) as f64)
            .collect();
        json_runs.push(json!({
            "seed": s, "test": test, "test_episodes": eps, "rollout_distance_per_iteration": curve,
            "policy_loss_per_iteration": r.history.iter().map(|h| h.policy_loss).collect::<Vec<_>>(),
        }));
        runs.push(NetworkRun {
            seed: s as u64,
            test,
            curve,
        });
    }
    let json = json!({
        "scheme": "MDGPS-PILQR, on-policy", "hidden": [100, 100], "inputs": inputs.len(),
        "iterations": iterations, "samples": samples, "tests": tests, "runs": json_runs,
    });
    Ok((runs, json))
}

/// The report's section on the network runs.
pub fn section(runs: &[NetworkRun], tests: usize, iterations: usize, samples: usize) -> String {
    let mut s = format!(
        "## MDGPS-PILQR network (Fig. 3.4)\n\n\
         On-policy MDGPS-PILQR (the reference's `sample_on_policy`, 'replace'), {iterations} \
         iterations × {samples} rollouts of the global policy from each of the four corners; \
         a 2×100 ReLU network on the joint angles and velocities, precision-weighted fits. \
         Test: the network's noise-free episodes from {tests} random base positions in the \
         square (target: ≥ 90 % within 0.2 rad).\n\n\
         | seed | test success | mean final \\|hinge − target\\| (rad) | rollouts' mean final distance per iteration |\n|---|---|---|---|\n"
    );
    for r in runs {
        let curve: Vec<String> = r.curve.iter().map(|d| format!("{d:.2}")).collect();
        s.push_str(&format!(
            "| {} | {:.0} % | {:.3} | {} |\n",
            r.seed,
            100.0 * r.test.success_rate,
            r.test.mean_final_distance,
            curve.join(" ")
        ));
    }
    s
}
