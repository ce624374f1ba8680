//! Two choices of the diagnosis: the multiple-shooting horizon (the one of the tried
//! horizons at which the nominal model stands furthest above its own noise floor — short
//! horizons drown slow effects in anchor noise, long ones let a correct model drift) and
//! greedy forward selection of further effects on top of the best single one, each round
//! refitting all chosen effects jointly with CEM.

use super::diagnose::DiagnoseConfig;
use super::effects::{Candidate, find};
use super::evaluate::Evaluator;
use super::fit::{Job, polish, refine, screen};
use super::report::{CandidateResult, ChosenEffect, HorizonChoice, HorizonTrial, SelectionStep};
use super::shoot::{Commands, ShootConfig};
use crate::Sim2RealError;
use crate::recorded::RealData;
use closedloop_sim::Scene;

/// Tries `cfg.horizons` (those shorter than the shortest episode) on `train`.
#[allow(clippy::too_many_arguments)]
pub fn horizon_choice(
    scene: &Scene,
    data: &RealData,
    sigma: &[f64],
    commands: Commands<'_>,
    cfg: &DiagnoseConfig,
    train: &[usize],
    shortest: usize,
    burn_in: usize,
) -> Result<HorizonChoice, Sim2RealError> {
    let mut tried = Vec::new();
    for &h in cfg
        .horizons
        .iter()
        .filter(|&&h| h >= 2 && burn_in + h < shortest)
    {
        let ev = Evaluator::new(
            scene,
            data,
            sigma.to_vec(),
            ShootConfig {
                horizon: h,
                burn_in,
            },
            commands,
        );
        let nominal = ev.scene_hypothesis(&[]);
        let (Some(baseline), Some(floor)) = (
            ev.batch(std::slice::from_ref(&nominal), train)[0],
            ev.floor(&nominal, train, 1, cfg.seed),
        ) else {
            continue;
        };
        tried.push(HorizonTrial {
            frames: h,
            baseline,
            floor,
        });
    }
    let best = tried
        .iter()
        .max_by(|a, b| (a.baseline / a.floor).total_cmp(&(b.baseline / b.floor)))
        .ok_or_else(|| {
            Sim2RealError::Config(format!(
                "no usable shooting horizon: the tried horizons {:?} frames are not shorter than the shortest episode ({shortest} frames), or the nominal scene diverges",
                cfg.horizons
            ))
        })?
        .clone();
    Ok(HorizonChoice {
        frames: best.frames,
        seconds: best.frames as f64 / data.fps,
        why: format!(
            "of the horizons tried, the nominal model stands furthest above its noise floor at {} frames ({:.2}× the floor): shorter segments drown slow effects in anchor noise, longer ones let even a correct model drift from the noisy anchor",
            best.frames,
            best.baseline / best.floor
        ),
        tried,
    })
}

/// The outcome of forward selection.
#[derive(Debug, Clone)]
pub struct Selected {
    /// Chosen effects with their jointly fitted values.
    pub effects: Vec<ChosenEffect>,
    /// Their held-out discrepancy.
    pub heldout: f64,
    /// Every step tried.
    pub steps: Vec<SelectionStep>,
}

fn chosen(terms: &[&Candidate], values: &[f64]) -> Vec<ChosenEffect> {
    terms
        .iter()
        .zip(values)
        .map(|(c, v)| ChosenEffect {
            effect: c.effect,
            target: c.target.clone(),
            value: *v,
        })
        .collect()
}

/// Additions screened for one base set: the candidates of `pool` not already in it, as
/// joint-fit jobs (starting from the base's values and the addition's best grid value)
/// with their screening discrepancy.
fn additions<'c>(
    ev: &Evaluator<'_>,
    pool: &[&'c Candidate],
    terms: &[&'c Candidate],
    values: &[f64],
    screen_eps: &[usize],
) -> Vec<(f64, Job<'c>)> {
    let fixed: Vec<(&Candidate, f64)> = terms.iter().copied().zip(values.iter().copied()).collect();
    let others: Vec<&Candidate> = pool
        .iter()
        .copied()
        .filter(|c| !terms.iter().any(|t| std::ptr::eq(*t, *c)))
        .collect();
    let scr = screen(ev, &others, &fixed, screen_eps);
    others
        .iter()
        .zip(scr)
        .filter_map(|(c, s)| {
            let (v, score) = s?;
            let mut t = terms.to_vec();
            t.push(c);
            let mut init = values.to_vec();
            init.push(v);
            Some((score, Job { terms: t, init }))
        })
        .collect()
}

/// Whether effects at values, with this held-out discrepancy, stand the cheap test.
pub type Explained<'a> = dyn Fn(&[&Candidate], &[f64], f64) -> bool + 'a;

/// Starts from the best-ranked candidate and adds effects while `explained` (the
/// verdict's test, cheaply) rejects the current set and each addition removes at least
/// `cfg.min_gain` of the gap above `floor` (the first effect must do so against the
/// nominal model's `base_held`). The first addition is searched from the `cfg.beam` best
/// singles (additions to the runners-up among the `cfg.addition_pool` best singles: a
/// pair's best single is often a compromise that neither of its effects is);
/// later ones from the current set. Every kept set is refitted jointly (CEM) and polished.
#[allow(clippy::too_many_arguments)]
pub fn forward_select<'c>(
    ev: &Evaluator<'_>,
    cands: &'c [Candidate],
    ranked: &[CandidateResult],
    base_held: f64,
    floor: f64,
    train: &[usize],
    held: &[usize],
    cfg: &DiagnoseConfig,
    explained: &Explained<'_>,
) -> Selected {
    let mut steps = Vec::new();
    let none = |steps| Selected {
        effects: vec![],
        heldout: base_held,
        steps,
    };
    let lookup = |e: &CandidateResult| find(cands, e.effect, &e.target);
    let gain_ok = |before: f64, after: f64| after < before - cfg.min_gain * (before - floor);
    let heldout = |terms: &[&Candidate], values: &[f64]| {
        let h: Vec<(&Candidate, f64)> = terms.iter().copied().zip(values.iter().copied()).collect();
        ev.batch(&[ev.scene_hypothesis(&h)], held)[0]
    };
    let Some((first, Some(h1))) = ranked.first().map(|r| (r, r.heldout)) else {
        return none(steps);
    };
    let Some(c1) = lookup(first) else {
        return none(steps);
    };
    let mut terms: Vec<&Candidate> = vec![c1];
    // CEM finds the basin; polish to its bottom before judging the effect or adding more.
    let (polished, _) = polish(ev, &terms, &[first.value], train, cfg.polish_steps);
    let (mut values, h1) = match heldout(&terms, &polished) {
        Some(h) => (polished, h),
        None => (vec![first.value], h1),
    };
    let accepted = gain_ok(base_held, h1);
    steps.push(SelectionStep {
        effects: chosen(&terms, &values),
        heldout: Some(h1),
        accepted,
    });
    if !accepted {
        return none(steps);
    }
    let mut current = h1;
    let screen_eps = &train[..cfg.fit.screen_episodes.clamp(1, train.len())];
    // Additions to the best set are searched among all candidates; to the other beam
    // bases among the candidates that helped most on their own (cheaper; an effect that
    // does nothing alone rarely completes a pair with a runner-up).
    let everything: Vec<&Candidate> = cands.iter().collect();
    let pool: Vec<&Candidate> = ranked
        .iter()
        .take(cfg.addition_pool)
        .filter_map(lookup)
        .collect();
    while terms.len() < cfg.max_effects && !explained(&terms, &values, current) {
        // Per base set, its `cfg.pair_jobs` best additions by screening.
        let best_of = |mut s: Vec<(f64, Job<'c>)>| -> Vec<Job<'c>> {
            s.sort_by(|a, b| a.0.total_cmp(&b.0));
            s.into_iter().take(cfg.pair_jobs).map(|(_, j)| j).collect()
        };
        let mut jobs: Vec<Job<'_>> = Vec::new();
        if terms.len() == 1 {
            for r in ranked.iter().take(cfg.beam.max(1)) {
                let Some(c) = lookup(r) else { continue };
                let (v, from) = if std::ptr::eq(c, c1) {
                    (values[0], &everything)
                } else {
                    (r.value, &pool)
                };
                jobs.extend(best_of(additions(ev, from, &[c], &[v], screen_eps)));
            }
            // The best singles also in pairs, both fitted from their single values at
            // once: two effects on one joint (a gain and a friction) compensate each other,
            // so neither shows as an addition with the other held at its single fit.
            let singles: Vec<(&Candidate, f64)> = ranked
                .iter()
                .take(cfg.beam.max(2))
                .filter_map(|r| Some((lookup(r)?, r.value)))
                .collect();
            for (i, a) in singles.iter().enumerate() {
                for b in &singles[i + 1..] {
                    let dup = jobs.iter().any(|j| {
                        j.terms.len() == 2
                            && j.terms.iter().any(|t| std::ptr::eq(*t, a.0))
                            && j.terms.iter().any(|t| std::ptr::eq(*t, b.0))
                    });
                    if !dup {
                        let first = if std::ptr::eq(a.0, c1) {
                            values[0]
                        } else {
                            a.1
                        };
                        jobs.push(Job {
                            terms: vec![a.0, b.0],
                            init: vec![first, b.1],
                        });
                    }
                }
            }
        } else {
            jobs = best_of(additions(ev, &everything, &terms, &values, screen_eps));
        }
        let fits = refine(ev, &jobs, &[], train, &cfg.fit);
        let tried: Vec<(&Job<'_>, Vec<f64>)> = jobs
            .iter()
            .zip(fits)
            .filter_map(|(j, f)| f.map(|(v, _)| (j, v)))
            .collect();
        let realized: Vec<_> = tried
            .iter()
            .map(|(j, v)| {
                let h: Vec<(&Candidate, f64)> =
                    j.terms.iter().copied().zip(v.iter().copied()).collect();
                ev.scene_hypothesis(&h)
            })
            .collect();
        let scores = ev.batch(&realized, held);
        let best = tried
            .iter()
            .zip(&scores)
            .filter_map(|(t, s)| s.map(|s| (t, s)))
            .min_by(|a, b| a.1.total_cmp(&b.1));
        let Some(((job, vals), score)) = best else {
            break;
        };
        // Polish before judging: a joint CEM fit of coupled effects stops short.
        let (polished, _) = polish(ev, &job.terms, vals, train, cfg.polish_steps);
        let (vals, score) = match heldout(&job.terms, &polished) {
            Some(h) if h < score => (polished, h),
            _ => (vals.clone(), score),
        };
        let penalised = |h: f64, k: usize| h * (1.0 + cfg.penalty * k as f64);
        let keep = gain_ok(current, score)
            && penalised(score, job.terms.len()) < penalised(current, terms.len());
        steps.push(SelectionStep {
            effects: chosen(&job.terms, &vals),
            heldout: Some(score),
            accepted: keep,
        });
        if !keep {
            break;
        }
        terms = job.terms.clone();
        values = vals;
        current = score;
    }
    // Name the effects in the order of what each does alone (the ranking), largest first.
    let rank = |c: &Candidate| {
        ranked
            .iter()
            .position(|r| r.effect == c.effect && r.target == c.target)
            .unwrap_or(usize::MAX)
    };
    let mut order: Vec<usize> = (0..terms.len()).collect();
    order.sort_by_key(|&i| rank(terms[i]));
    let terms: Vec<&Candidate> = order.iter().map(|&i| terms[i]).collect();
    let values: Vec<f64> = order.iter().map(|&i| values[i]).collect();
    Selected {
        effects: chosen(&terms, &values),
        heldout: current,
        steps,
    }
}
