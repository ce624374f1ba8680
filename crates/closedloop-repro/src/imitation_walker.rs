//! Fig. 6.5 (top): multi-task imitation on the Walker-2D (thesis Sec. 6.6.3). One PPO
//! expert per skill — run forward, run backward, jump — on the walker's own rewards; their
//! rollouts pooled and shuffled into one unlabelled demonstration set; then a generator
//! with a three-valued categorical intention trained on it with the intention cost
//! (λ_I = 1, the intention GAN) and without it (λ_I = 0, GAIL with an ignored latent
//! input). Computed for each intention value: its return under every skill's reward,
//! normalised between a zero action (0) and that skill's expert (1), over training (the
//! figure's curves) and at the end; which skill its episodes achieve; the skills covered
//! and the mutual information between intention and skill. The thesis' finding to test:
//! with the cost the intentions take the three skills, without it they collapse to one.
//! Training and evaluation are `imitation_runs`'; the report is written here.

use crate::imitation_report::{
    curve_plot, diagnostics_plot, intention_label, performance_table, slug,
};
use crate::imitation_runs::{
    ExpertResult, Experts, Make, Protocol, Variant, VariantResult, experts, imitation_err,
    train_variant,
};
use crate::report::{Figure, Report};
use crate::{Budget, ReproError};
use closedloop_imitation::ImitationError;
use closedloop_imitation::expert::locomotion_ppo;
use closedloop_imitation::tasks::{WALKER_SKILLS, Walker, WalkerConfig};
use closedloop_sim::Scene;
use serde::Serialize;
use serde_json::json;
use std::fmt::Write;

impl Protocol {
    pub(crate) fn walker(budget: Budget) -> Self {
        Self {
            targets: Vec::new(),
            agents: budget.pick(2, 8, 16),
            steps: budget.pick(32, 256, 256),
            // Full: 1.2 M steps per expert (16 × 256 × 300), where the CLI's run-forward
            // expert reached a return of 4 041 and the jumping one 2 154 (seed 0).
            expert_iterations: budget.pick(2, 60, 300),
            demo_episodes: budget.pick(1, 4, 20),
            // Full: 4 M generator steps.
            gan_iterations: budget.pick(2, 60, 1000),
            evaluations: budget.pick(1, 3, 10),
            test_episodes: budget.pick(1, 3, 5),
            base: locomotion_ppo(),
        }
    }
}

/// All results.
#[derive(Debug, Clone, Serialize)]
struct WalkerResult {
    experts: Vec<ExpertResult>,
    demo_pairs: usize,
    baseline_returns: Vec<f64>,
    expert_returns: Vec<f64>,
    variants: Vec<VariantResult>,
}

fn walker(scene: &Scene, skill: Option<usize>) -> Result<Walker, ImitationError> {
    Walker::new(
        scene,
        WalkerConfig {
            skill,
            ..WalkerConfig::default()
        },
    )
}

/// Runs the reproduction.
pub fn run(budget: Budget, seed: u64, progress: &dyn Fn(&str)) -> Result<Report, ReproError> {
    let p = Protocol::walker(budget);
    let scene = Scene::load("walker2d_v1")?;
    let make: Make<'_, Walker> = &|skill| walker(&scene, skill);
    let t0 = std::time::Instant::now();
    let Experts {
        results: expert,
        demos,
        expert_returns,
        baseline,
        ..
    } = experts(make, "walker", &p, seed, progress).map_err(imitation_err)?;
    let mut variants = Vec::new();
    for lambda in [1.0, 0.0] {
        let variant = Variant {
            name: format!(
                "categorical, {} intention cost",
                if lambda > 0.0 { "with" } else { "without" }
            ),
            latent: format!("categorical:{}", WALKER_SKILLS.len()),
            lambda_intention: lambda,
        };
        let ends = (expert_returns.as_slice(), baseline.as_slice());
        let (result, _, _) =
            train_variant(make, "walker", &variant, &demos, ends, &p, seed, progress)
                .map_err(imitation_err)?;
        variants.push(result);
    }
    let all = WalkerResult {
        experts: expert,
        demo_pairs: demos.len(),
        baseline_returns: baseline,
        expert_returns,
        variants,
    };
    report(budget, seed, &p, &all, t0.elapsed().as_secs_f64())
}

fn report(
    budget: Budget,
    seed: u64,
    p: &Protocol,
    all: &WalkerResult,
    seconds: f64,
) -> Result<Report, ReproError> {
    let w = |e: std::fmt::Error| ReproError::Usage(e.to_string());
    let mut md = String::new();
    writeln!(
        md,
        "# Fig. 6.5: multi-task imitation on the Walker-2D\n\nBudget `{budget:?}`, seed {seed}: {} agents × {} steps per iteration, experts {} PPO iterations, {} demonstration episodes (of up to 1000 steps) per skill — {} shuffled, unlabelled pairs — {} generator iterations (PPO), {} test resets per intention. Wall time {seconds:.0} s.\n",
        p.agents, p.steps, p.expert_iterations, p.demo_episodes, all.demo_pairs, p.gan_iterations, p.test_episodes
    )
    .map_err(w)?;
    writeln!(
        md,
        "| expert | achieves its skill | own return | a zero action's return | training (s) |\n|---|---|---|---|---|"
    )
    .map_err(w)?;
    for e in &all.experts {
        writeln!(
            md,
            "| {} | {:.0} % | {:.1} | {:.1} | {:.0} |",
            WALKER_SKILLS[e.skill],
            100.0 * e.reached,
            e.own_return,
            all.baseline_returns[e.skill],
            e.training_seconds
        )
        .map_err(w)?;
    }
    let mut plots: Vec<(String, Figure)> = Vec::new();
    for v in &all.variants {
        writeln!(
            md,
            "\n## {}\n\nSkills covered {} of 3, MI {:.2} of ln 3.\n\n| intention | achieves run forward / run backward / jump / none | normalised return under run forward / run backward / jump |\n|---|---|---|",
            v.variant.name, v.coverage.covered, v.coverage.normalised_mi
        )
        .map_err(w)?;
        for ((i, shares), row) in v
            .intentions
            .iter()
            .zip(&v.coverage.achieved)
            .zip(&v.normalised)
        {
            let shares: Vec<String> = shares
                .iter()
                .map(|s| format!("{:.0} %", 100.0 * s))
                .collect();
            let row: Vec<String> = row.iter().map(|r| format!("{r:.2}")).collect();
            writeln!(
                md,
                "| {} | {} | {} |",
                intention_label(i),
                shares.join(" / "),
                row.join(" / ")
            )
            .map_err(w)?;
        }
        let drawable = v
            .curve
            .iter()
            .flat_map(|c| &c.best_normalised)
            .any(|r| r.is_finite());
        if drawable {
            let curve = format!("fig6_5_walker_{}.png", slug(v));
            writeln!(md, "\n![{}]({curve})", v.variant.name).map_err(w)?;
            plots.push((curve, curve_plot("walker", v).into()));
        } else {
            writeln!(
                md,
                "\nNo curve: no expert beat a zero action, so no return normalises."
            )
            .map_err(w)?;
        }
    }
    performance_table(&mut md, &all.variants).map_err(w)?;
    let diag = "diagnostics_walker.png".to_string();
    writeln!(md, "\n![diagnostics]({diag})").map_err(w)?;
    plots.push((diag, diagnostics_plot("walker", &all.variants).into()));
    Ok(Report {
        markdown: md,
        json: json!({
            "experiment": "fig6.5-walker",
            "budget": budget,
            "seed": seed,
            "seconds": seconds,
            "results": all,
        }),
        plots,
    })
}
