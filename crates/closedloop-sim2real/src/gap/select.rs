//! Two choices of the diagnosis: the multiple-shooting horizon (the one of the tried
//! horizons at which the nominal model stands furthest above its own noise floor — short
//! horizons drown slow effects in anchor noise, long ones let a correct model drift) and
//! greedy forward selection of further effects on top of the best single one, each round
//! refitting all chosen effects jointly with CEM.

use super::diagnose::DiagnoseConfig;
use super::effects::Candidate;
use super::evaluate::Evaluator;
use super::fit::{Job, refine, screen};
use super::report::{CandidateResult, ChosenEffect, HorizonChoice, HorizonTrial, SelectionStep};
use super::shoot::{Commands, ShootConfig};
use crate::Sim2RealError;
use crate::recorded::RealData;
use closedloop_sim::Scene;

/// Tries `cfg.horizons` (those shorter than the shortest episode) on `train`.
pub fn horizon_choice(
    scene: &Scene,
    data: &RealData,
    sigma: &[f64],
    commands: Commands<'_>,
    cfg: &DiagnoseConfig,
    train: &[usize],
    shortest: usize,
) -> Result<HorizonChoice, Sim2RealError> {
    let mut tried = Vec::new();
    for &h in cfg.horizons.iter().filter(|&&h| h >= 2 && h < shortest) {
        let ev = Evaluator::new(
            scene,
            data,
            sigma.to_vec(),
            ShootConfig { horizon: h },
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

/// Starts from the best-ranked candidate and adds effects while each removes at least
/// `cfg.min_gain` of the held-out gap above `floor` (including the first, against the
/// nominal model's `base_held`).
#[allow(clippy::too_many_arguments)]
pub fn forward_select(
    ev: &Evaluator<'_>,
    cands: &[Candidate],
    ranked: &[CandidateResult],
    base_held: f64,
    floor: f64,
    train: &[usize],
    held: &[usize],
    cfg: &DiagnoseConfig,
) -> Selected {
    let mut steps = Vec::new();
    let find = |e: &CandidateResult| {
        cands
            .iter()
            .find(|c| c.effect == e.effect && c.target == e.target)
    };
    let gain_ok = |before: f64, after: f64| after < before - cfg.min_gain * (before - floor);
    let Some((first, Some(h1))) = ranked.first().map(|r| (r, r.heldout)) else {
        return Selected {
            effects: vec![],
            heldout: base_held,
            steps,
        };
    };
    let Some(c1) = find(first) else {
        return Selected {
            effects: vec![],
            heldout: base_held,
            steps,
        };
    };
    let mut terms: Vec<&Candidate> = vec![c1];
    let mut values = vec![first.value];
    let accepted = gain_ok(base_held, h1);
    steps.push(SelectionStep {
        effects: chosen(&terms, &values),
        heldout: Some(h1),
        accepted,
    });
    if !accepted {
        return Selected {
            effects: vec![],
            heldout: base_held,
            steps,
        };
    }
    let mut current = h1;
    let screen_eps = &train[..cfg.fit.screen_episodes.clamp(1, train.len())];
    while terms.len() < cfg.max_effects {
        let fixed: Vec<(&Candidate, f64)> =
            terms.iter().copied().zip(values.iter().copied()).collect();
        let others: Vec<&Candidate> = cands
            .iter()
            .filter(|c| {
                !terms
                    .iter()
                    .any(|t| t.effect == c.effect && t.target == c.target)
            })
            .collect();
        let scr = screen(ev, &others, &fixed, screen_eps);
        let mut order: Vec<usize> = (0..others.len()).filter(|&i| scr[i].is_some()).collect();
        order.sort_by(|&a, &b| {
            let s = |i: usize| scr[i].map_or(f64::INFINITY, |s| s.1);
            s(a).total_cmp(&s(b))
        });
        let jobs: Vec<Job<'_>> = order
            .iter()
            .take(3)
            .map(|&i| {
                let mut t = terms.clone();
                t.push(others[i]);
                let mut init = values.clone();
                init.push(scr[i].map_or(others[i].nominal, |s| s.0));
                Job { terms: t, init }
            })
            .collect();
        let fits = refine(ev, &jobs, &[], train, &cfg.fit);
        let hyps: Vec<_> = jobs
            .iter()
            .zip(&fits)
            .filter_map(|(j, f)| f.as_ref().map(|(v, _)| (j, v.clone())))
            .collect();
        let realized: Vec<_> = hyps
            .iter()
            .map(|(j, v)| {
                let h: Vec<(&Candidate, f64)> =
                    j.terms.iter().copied().zip(v.iter().copied()).collect();
                ev.scene_hypothesis(&h)
            })
            .collect();
        let scores = ev.batch(&realized, held);
        let best = hyps
            .iter()
            .zip(&scores)
            .filter_map(|(h, s)| s.map(|s| (h, s)))
            .min_by(|a, b| a.1.total_cmp(&b.1));
        let Some(((job, vals), score)) = best else {
            break;
        };
        let penalised = |h: f64, k: usize| h * (1.0 + cfg.penalty * k as f64);
        let keep = gain_ok(current, score)
            && penalised(score, job.terms.len()) < penalised(current, terms.len());
        steps.push(SelectionStep {
            effects: chosen(&job.terms, vals),
            heldout: Some(score),
            accepted: keep,
        });
        if !keep {
            break;
        }
        terms = job.terms.clone();
        values = vals.clone();
        current = score;
    }
    Selected {
        effects: chosen(&terms, &values),
        heldout: current,
        steps,
    }
}
