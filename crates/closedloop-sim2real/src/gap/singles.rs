//! The single-effect stage of a diagnosis: every candidate of the library screened on a
//! grid over a few training episodes, the best `refine_top` refined with CEM on all of
//! them, and every fitted one ranked on the held-out episodes by discrepancy ×
//! (1 + `penalty` × parameters). Forward selection ([`super::select`]) builds on this
//! ranking; it does not test or combine effects itself.

use super::diagnose::DiagnoseConfig;
use super::effects::Candidate;
use super::evaluate::Evaluator;
use super::fit::{Job, refine, screen};
use super::report::CandidateResult;
use crate::Sim2RealError;

/// The ranked singles and the nominal model's discrepancies they are measured against.
#[derive(Debug, Clone)]
pub struct Singles {
    /// Fitted candidates, best-ranked first.
    pub results: Vec<CandidateResult>,
    /// Nominal model's discrepancy on the training episodes.
    pub base_train: f64,
    /// Nominal model's discrepancy on the held-out episodes.
    pub base_held: f64,
}

/// Screens, refines and ranks every candidate (see the module doc).
pub fn rank_singles(
    ev: &Evaluator<'_>,
    cands: &[Candidate],
    train: &[usize],
    held: &[usize],
    cfg: &DiagnoseConfig,
    progress: &dyn Fn(&str),
) -> Result<Singles, Sim2RealError> {
    let all: Vec<&Candidate> = cands.iter().collect();
    let screen_eps = &train[..cfg.fit.screen_episodes.clamp(1, train.len())];
    progress(&format!(
        "screening {} candidates on {} episodes",
        cands.len(),
        screen_eps.len()
    ));
    let screened = screen(ev, &all, &[], screen_eps);
    let mut order: Vec<usize> = (0..cands.len())
        .filter(|&i| screened[i].is_some())
        .collect();
    order.sort_by(|&a, &b| {
        let (sa, sb) = (screened[a].map(|s| s.1), screened[b].map(|s| s.1));
        sa.unwrap_or(f64::INFINITY)
            .total_cmp(&sb.unwrap_or(f64::INFINITY))
    });
    let top: Vec<usize> = order.iter().copied().take(cfg.fit.refine_top).collect();
    progress(&format!("refining the best {} with CEM", top.len()));
    let jobs: Vec<Job<'_>> = top
        .iter()
        .map(|&i| Job {
            terms: vec![&cands[i]],
            init: vec![screened[i].map_or(cands[i].nominal, |s| s.0)],
        })
        .collect();
    let refined = refine(ev, &jobs, &[], train, &cfg.fit);
    let mut value: Vec<Option<f64>> = screened.iter().map(|s| s.map(|s| s.0)).collect();
    let mut train_score: Vec<Option<f64>> = vec![None; cands.len()];
    for (&i, r) in top.iter().zip(&refined) {
        if let Some((v, s)) = r {
            value[i] = Some(v[0]);
            train_score[i] = Some(*s);
        }
    }
    progress("ranking on the held-out episodes");
    let nominal = ev.scene_hypothesis(&[]);
    let base_train = ev.batch(std::slice::from_ref(&nominal), train)[0].ok_or_else(|| {
        Sim2RealError::Config("the nominal scene diverges on the recorded episodes".into())
    })?;
    let base_held = ev.batch(std::slice::from_ref(&nominal), held)[0].ok_or_else(|| {
        Sim2RealError::Config("the nominal scene diverges on the held-out episodes".into())
    })?;
    let scored: Vec<usize> = (0..cands.len()).filter(|&i| value[i].is_some()).collect();
    let hyps: Vec<_> = scored
        .iter()
        .map(|&i| ev.scene_hypothesis(&[(&cands[i], value[i].unwrap_or(0.0))]))
        .collect();
    let held_scores = ev.batch(&hyps, held);
    let mut results: Vec<CandidateResult> = scored
        .iter()
        .zip(&held_scores)
        .map(|(&i, h)| CandidateResult {
            effect: cands[i].effect,
            target: cands[i].target.clone(),
            value: value[i].unwrap_or(f64::NAN),
            nominal: cands[i].nominal,
            train: train_score[i].or(screened[i].map(|s| s.1)),
            heldout: *h,
            heldout_shrink: h.map(|h| 1.0 - h / base_held),
            refined: top.contains(&i),
            params: 1,
        })
        .collect();
    let rank = |r: &CandidateResult| {
        r.heldout
            .map_or(f64::INFINITY, |h| h * (1.0 + cfg.penalty * r.params as f64))
    };
    results.sort_by(|a, b| rank(a).total_cmp(&rank(b)));
    Ok(Singles {
        results,
        base_train,
        base_held,
    })
}
