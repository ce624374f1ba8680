//! Fig. 6.4 (right): one target reached in different ways (thesis Sec. 6.6.2). On the
//! 1-target reacher one PPO expert's demonstrations — subsampled, as the thesis does "to
//! ease the intention learning" — train a generator with a two-valued categorical
//! intention, with the intention cost (λ_I = 1) and without it (λ_I = 0). Computed for
//! each: the share of test resets each intention reaches the target from, how far apart
//! the two intentions' fingertip paths run on the same resets, and each intention's
//! expert-normalised return; drawn: heat maps of the fingertip positions each intention
//! visits over stochastic rollouts from the first test reset. Training is
//! `imitation_reacher`'s (same budgets).

use crate::imitation_reacher::{experts, generator, reacher};
use crate::imitation_runs::{Experts, Protocol, TEST_SEED, Variant, VariantResult, imitation_err};
use crate::report::Report;
use crate::visits::VisitMaps;
use crate::workers::map_in_threads;
use crate::{Budget, ReproError};
use closedloop_core::seed::{rng_from_seed, standard_normal};
use closedloop_imitation::ImitationError;
use closedloop_imitation::demos::Demonstrations;
use closedloop_imitation::evaluate::roll_out;
use closedloop_rl::Policy;
use closedloop_sim::Scene;
use serde::Serialize;
use serde_json::json;
use std::fmt::Write;

/// The share of the expert's pairs kept (the thesis does not give its own).
const DEMO_FRACTION: f64 = 0.5;
/// Stochastic rollouts per intention for the heat maps.
const VISIT_EPISODES: usize = 20;

/// One variant's measures.
#[derive(Debug, Clone, Serialize)]
struct SingleResult {
    result: VariantResult,
    /// Per intention: the share of test resets it reaches the target from.
    reached: Vec<f64>,
    /// Mean distance between the two intentions' fingertips at equal steps (m).
    separation: f64,
    /// Per intention: the fingertip positions of its stochastic rollouts from test reset 0.
    visits: Vec<Vec<[f64; 2]>>,
}

/// The first `fraction` of the (already shuffled) demonstrations.
fn subsample(d: &Demonstrations, fraction: f64) -> Demonstrations {
    let n = ((d.len() as f64 * fraction).ceil() as usize).clamp(1, d.len());
    Demonstrations {
        pairs: closedloop_imitation::batch::Pairs {
            obs: d.pairs.obs[..n].to_vec(),
            actions: d.pairs.actions[..n].to_vec(),
        },
        skill: d.skill[..n].to_vec(),
        episode: d.episode[..n].to_vec(),
        step: d.step[..n].to_vec(),
    }
}

/// Fingertip positions of `episodes` rollouts from test reset 0 with intention `i`, the
/// policy's actions perturbed by its own exploration noise.
fn visits(
    scene: &Scene,
    policy: &Policy,
    i: &[f64],
    episodes: usize,
    seed: u64,
) -> Result<Vec<[f64; 2]>, ImitationError> {
    let mut env = reacher(scene, 1, None)?;
    let std = policy.std()?;
    let mut rng = rng_from_seed(seed);
    let mut act = |obs: &[f64]| -> Result<Vec<f64>, ImitationError> {
        let x: Vec<f64> = obs.iter().chain(i).copied().collect();
        let mut a = policy.act(&x)?;
        for (v, s) in a.iter_mut().zip(&std) {
            *v += s * standard_normal(&mut rng);
        }
        Ok(a)
    };
    let mut out = Vec::new();
    for _ in 0..episodes {
        for r in roll_out(&mut env, &mut act, 1, TEST_SEED)? {
            out.extend(r.path.iter().map(|p| [p[0], p[1]]));
        }
    }
    Ok(out)
}

fn measure(
    scene: &Scene,
    result: VariantResult,
    policy: &Policy,
    seed: u64,
) -> Result<SingleResult, ImitationError> {
    let reached = result.coverage.achieved.iter().map(|a| a[0]).collect();
    let separation = result.separation.ok_or_else(|| {
        ImitationError::Config("path separation needs exactly two intentions".into())
    })?;
    let visits = result
        .intentions
        .iter()
        .enumerate()
        .map(|(n, i)| visits(scene, policy, i, VISIT_EPISODES, seed ^ (77 + n as u64)))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(SingleResult {
        result,
        reached,
        separation,
        visits,
    })
}

/// Runs the reproduction, its two generators `threads` at a time.
pub fn run(
    budget: Budget,
    seed: u64,
    threads: usize,
    progress: &dyn Fn(&str),
) -> Result<Report, ReproError> {
    let p = Protocol::of(budget);
    let scene = Scene::load("reacher_v1")?;
    let t0 = std::time::Instant::now();
    let Experts {
        results: expert,
        demos,
        expert_returns,
        baseline,
        ..
    } = experts(&scene, 1, &p, seed, progress).map_err(imitation_err)?;
    let demos = subsample(&demos, DEMO_FRACTION);
    let out = map_in_threads(&[1.0, 0.0], threads, progress, |&lambda, say| {
        let variant = Variant {
            name: format!(
                "categorical, {} intention cost",
                if lambda > 0.0 { "with" } else { "without" }
            ),
            latent: "categorical:2".into(),
            lambda_intention: lambda,
        };
        let ends = (expert_returns.as_slice(), baseline.as_slice());
        let (result, policy) = generator(&scene, 1, &variant, &demos, ends, &p, seed, say)?;
        let m = measure(&scene, result, &policy, seed)?;
        say(&format!(
            "1 target, {}: reached {:.0?} %, paths {:.1} cm apart",
            variant.name,
            m.reached.iter().map(|r| 100.0 * r).collect::<Vec<_>>(),
            100.0 * m.separation
        ));
        Ok(m)
    })
    .map_err(imitation_err)?;
    report(
        budget,
        seed,
        &p,
        &expert,
        demos.len(),
        &out,
        t0.elapsed().as_secs_f64(),
    )
}

fn report(
    budget: Budget,
    seed: u64,
    p: &Protocol,
    expert: &[crate::imitation_runs::ExpertResult],
    demo_pairs: usize,
    all: &[SingleResult],
    seconds: f64,
) -> Result<Report, ReproError> {
    let w = |e: std::fmt::Error| ReproError::Usage(e.to_string());
    let mut md = String::new();
    writeln!(
        md,
        "# Fig. 6.4 (right): one target, two intentions\n\nBudget `{budget:?}`, seed {seed}: {} agents × {} steps per iteration, expert {} PPO iterations (reaches its target on {:.0} % of test resets), {demo_pairs} demonstration pairs ({:.0} % of {} episodes' pairs), {} generator iterations, {} test resets per intention. Wall time {seconds:.0} s.\n",
        p.agents,
        p.steps,
        p.expert_iterations,
        100.0 * expert.first().map_or(f64::NAN, |e| e.reached),
        100.0 * DEMO_FRACTION,
        p.demo_episodes,
        p.gan_iterations,
        p.test_episodes
    )
    .map_err(w)?;
    writeln!(md, "| generator | reaches the target (i = 0 / i = 1) | paths apart (mean, cm) | normalised return (i = 0 / i = 1) |\n|---|---|---|---|").map_err(w)?;
    let (mut plots, mut pictures) = (Vec::new(), String::new());
    for m in all {
        let v = &m.result;
        let pair = |x: &[f64], scale: f64, digits: usize| {
            x.iter()
                .map(|r| format!("{:.*}", digits, scale * r))
                .collect::<Vec<_>>()
                .join(" / ")
        };
        let norm: Vec<f64> = v.normalised.iter().map(|row| row[0]).collect();
        writeln!(
            md,
            "| {} | {} % | {:.1} | {} |",
            v.variant.name,
            pair(&m.reached, 100.0, 0),
            100.0 * m.separation,
            pair(&norm, 1.0, 2)
        )
        .map_err(w)?;
        let slug = if v.variant.lambda_intention > 0.0 {
            "with"
        } else {
            "without"
        };
        let name = format!("fig6_4_heatmaps_{slug}_intention_cost.png");
        writeln!(pictures, "![{}]({name})", v.variant.name).map_err(w)?;
        plots.push((
            name,
            VisitMaps {
                title: format!(
                    "1 target, {}: fingertip visits, test reset 0",
                    v.variant.name
                ),
                axes: ["fingertip x (m)".into(), "fingertip y (m)".into()],
                range: [[-0.22, 0.22], [-0.22, 0.22]],
                bins: 44,
                panels: m
                    .visits
                    .iter()
                    .enumerate()
                    .map(|(n, pts)| (format!("i = {n}"), pts.clone()))
                    .collect(),
                marks: v.targets.clone(),
            }
            .into(),
        ));
    }
    writeln!(md, "\n{pictures}").map_err(w)?;
    Ok(Report {
        markdown: md,
        json: json!({
            "experiment": "fig6.4-one-target",
            "budget": budget,
            "seed": seed,
            "seconds": seconds,
            "demo_fraction": DEMO_FRACTION,
            "expert": expert,
            "results": all,
        }),
        plots,
    })
}
