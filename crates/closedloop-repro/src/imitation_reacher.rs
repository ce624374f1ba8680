//! Figs. 6.3–6.4: multi-modal imitation on the reacher with 2 and 4 targets (thesis
//! Sec. 6.6). Per target count: one PPO expert per target; their rollouts pooled and
//! shuffled into one unlabelled demonstration set (the skill is kept for evaluation
//! only); then four generators trained adversarially on it — categorical and continuous
//! latents, each with the intention cost (the intention GAN, λ_I = 1) and without it
//! (λ_I = 0: GAIL with an ignored latent input). Each is evaluated with every intention of
//! its grid held fixed, on the same test resets, for the computed measures: targets
//! covered, mutual information between intention and reached target, and each
//! intention's return under every target's reward normalised between holding still (0)
//! and that target's expert (1). Per-intention evaluations during training give Fig.
//! 6.4's curves. The report is written by `imitation_report`.
//!
//! Not here: the 1-target reacher heat maps of Fig. 6.4 (right, `imitation_single`), the
//! walker (Fig. 6.5) and the gripper-pusher (Fig. 6.6).

use crate::imitation_runs::{
    Experts, Make, Protocol, TEST_SEED, Variant, VariantResult, imitation_err, train_variant,
};
use crate::imitation_split::split_rule;
use crate::workers::map_in_threads;
use crate::{Budget, ReproError};
use closedloop_core::Env;
use closedloop_imitation::ImitationError;
use closedloop_imitation::demos::Demonstrations;
use closedloop_imitation::expert::short_horizon_ppo;
use closedloop_imitation::tasks::{MultiReacher, MultiReacherConfig};
use closedloop_rl::Policy;
use closedloop_sim::Scene;
use serde::Serialize;

use crate::imitation_runs::ExpertResult;

impl Protocol {
    pub(crate) fn of(budget: Budget) -> Self {
        Self {
            targets: budget.pick(vec![2], vec![2], vec![2, 4]),
            agents: budget.pick(2, 8, 16),
            steps: budget.pick(50, 250, 250),
            expert_iterations: budget.pick(2, 150, 250),
            demo_episodes: budget.pick(2, 10, 100),
            // Full: 6 M generator steps, where a 2-target generator first reaches targets
            // from 85 % of test resets (100 iterations, 200 k steps: none).
            gan_iterations: budget.pick(2, 100, 1500),
            evaluations: budget.pick(1, 5, 10),
            test_episodes: budget.pick(2, 10, 20),
            base: short_horizon_ppo(),
        }
    }
}

fn variants(k: usize) -> Vec<Variant> {
    let mut out = Vec::new();
    for latent in [format!("categorical:{k}"), "continuous:1".to_string()] {
        for lambda in [1.0, 0.0] {
            let kind = latent.split(':').next().unwrap_or_default();
            let cost = if lambda > 0.0 { "with" } else { "without" };
            out.push(Variant {
                name: format!("{kind}, {cost} intention cost"),
                latent: latent.clone(),
                lambda_intention: lambda,
            });
        }
    }
    out
}

/// All results of one target count.
#[derive(Debug, Clone, Serialize)]
pub(crate) struct TargetsResult {
    pub targets: usize,
    pub experts: Vec<ExpertResult>,
    pub demo_pairs: usize,
    pub baseline_returns: Vec<f64>,
    pub expert_returns: Vec<f64>,
    pub variants: Vec<VariantResult>,
}

pub(crate) fn reacher(
    scene: &Scene,
    k: usize,
    skill: Option<usize>,
) -> Result<MultiReacher, ImitationError> {
    MultiReacher::new(
        scene,
        MultiReacherConfig {
            targets: k,
            skill,
            ..MultiReacherConfig::default()
        },
    )
}

/// Experts, demonstrations and the normalisation's two ends for `k` targets.
pub(crate) fn experts(
    scene: &Scene,
    k: usize,
    p: &Protocol,
    seed: u64,
    progress: &dyn Fn(&str),
) -> Result<Experts, ImitationError> {
    let make: Make<'_, MultiReacher> = &|skill| reacher(scene, k, skill);
    crate::imitation_runs::experts(make, &format!("{k} targets"), p, seed, progress)
}

/// Trains and evaluates one generator variant on `k` targets, with the first test reset's
/// targets and the two intentions' split rule.
#[allow(clippy::too_many_arguments)]
pub(crate) fn generator(
    scene: &Scene,
    k: usize,
    variant: &Variant,
    demos: &Demonstrations,
    ends: (&[f64], &[f64]),
    p: &Protocol,
    seed: u64,
    progress: &dyn Fn(&str),
) -> Result<(VariantResult, Policy), ImitationError> {
    let make: Make<'_, MultiReacher> = &|skill| reacher(scene, k, skill);
    let label = format!("{k} targets");
    let (mut result, rollouts, policy) =
        train_variant(make, &label, variant, demos, ends, p, seed, progress)?;
    let mut test = reacher(scene, k, None)?;
    test.reset(TEST_SEED)
        .map_err(|e| ImitationError::Config(e.to_string()))?;
    result.targets = test.targets().to_vec();
    result.split = split_rule(&rollouts);
    Ok((result, policy))
}

/// Runs the reproduction, `threads` generators at a time.
pub fn run(
    budget: Budget,
    seed: u64,
    threads: usize,
    progress: &dyn Fn(&str),
) -> Result<crate::Report, ReproError> {
    let p = Protocol::of(budget);
    let scene = Scene::load("reacher_v1")?;
    let t0 = std::time::Instant::now();
    let mut all = Vec::new();
    for &k in &p.targets {
        let Experts {
            results: experts,
            demos,
            expert_returns,
            baseline,
            ..
        } = experts(&scene, k, &p, seed, progress).map_err(imitation_err)?;
        let variants = map_in_threads(&variants(k), threads, progress, |v, say| {
            let ends = (expert_returns.as_slice(), baseline.as_slice());
            generator(&scene, k, v, &demos, ends, &p, seed, say).map(|(result, _)| result)
        })
        .map_err(imitation_err)?;
        all.push(TargetsResult {
            targets: k,
            experts,
            demo_pairs: demos.len(),
            baseline_returns: baseline,
            expert_returns,
            variants,
        });
    }
    let threads = threads.clamp(1, variants(2).len());
    crate::imitation_report::report(
        budget,
        seed,
        &p,
        &all,
        (t0.elapsed().as_secs_f64(), threads),
    )
}
