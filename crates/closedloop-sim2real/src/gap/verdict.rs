//! The verdict of a diagnosis from its tests ([`super::bootstrap`]): *no gap* when the
//! nominal model stands its bootstrap test, *explained* when the corrected model does,
//! *unexplained* otherwise; and the single effects the held-out data cannot tell from the
//! first one (a paired per-segment test, [`super::identify`]), with what would separate
//! them. It does not fit or test anything itself.

use super::diagnose::DiagnoseConfig;
use super::effects::{Candidate, find};
use super::evaluate::Evaluator;
use super::identify;
use super::report::{CandidateResult, ChosenEffect, Verdict, VerdictTest};

/// Single effects the held-out data cannot tell from the first one (paired per-segment
/// test), and what would separate them; the verdict then does not single one out.
pub fn alternatives(
    ev: &Evaluator<'_>,
    cands: &[Candidate],
    results: &[CandidateResult],
    held: &[usize],
    cfg: &DiagnoseConfig,
    verdict: &mut Verdict,
) {
    // "No gap" names nothing, so nothing is to be told apart.
    if verdict.kind == "no gap" {
        return;
    }
    let Some(first) = results.first() else { return };
    let segs = |r: &CandidateResult| {
        let c = find(cands, r.effect, &r.target)?;
        ev.segment_means(&ev.scene_hypothesis(&[(c, r.value)]), held)
    };
    let Some(best) = segs(first) else { return };
    let shortlist: Vec<&CandidateResult> = results.iter().skip(1).take(cfg.addition_pool).collect();
    // The best fit's held-out discrepancy varies by its bootstrap spread from one
    // recording to the next; a fit further above it than `tie_z` such spreads (of a
    // difference of two) is told apart in total even where the segments, most of them
    // uninformative under contact, do not tell it.
    let spread = verdict
        .test
        .corrected
        .as_ref()
        .or(verdict.test.nominal.as_ref())
        .map(|t| t.null_sd);
    let best_held = first.heldout.unwrap_or(f64::INFINITY);
    verdict.alternatives = shortlist
        .into_iter()
        .filter(|r| {
            let close = spread.is_none_or(|s| {
                r.heldout
                    .is_some_and(|h| h - best_held < cfg.tie_z * s * std::f64::consts::SQRT_2)
            });
            close
                && segs(r)
                    .and_then(|s| identify::paired_z(&best, &s))
                    .is_some_and(|z| z < cfg.tie_z)
        })
        .map(|r| ChosenEffect {
            effect: r.effect,
            target: r.target.clone(),
            value: r.value,
        })
        .collect();
    let named = !verdict.effects.is_empty();
    if named && let Some(alt) = verdict.alternatives.first() {
        verdict.identified = false;
        let advice = identify::excitation(first.effect, alt.effect);
        let names: Vec<String> = verdict
            .alternatives
            .iter()
            .map(|a| format!("{a:.4}"))
            .collect();
        verdict.summary = format!(
            "{}; the data cannot tell it from {} — to separate them, {advice}",
            verdict.summary,
            names.join(", ")
        );
        verdict.separate_by = Some(advice);
    }
}

/// The verdict from the held-out discrepancies before/after, the corrected model's
/// bootstrap mean `floor`, the chosen effects and the tests.
pub fn verdict(
    before: f64,
    after: f64,
    floor: f64,
    effects: &[ChosenEffect],
    test: VerdictTest,
    cfg: &DiagnoseConfig,
) -> Verdict {
    let ratio = after / floor;
    let stands =
        |t: &Option<super::bootstrap::TestResult>| t.as_ref().is_some_and(|t| t.accepts(cfg.alpha));
    // Clearly better: by the paired segments, and in total by more than `tie_z` bootstrap
    // spreads of a difference of two (a consistent but negligible change — a 30 µm offset
    // of a resting puck — passes the first alone on thousands of frames).
    let spread = test.nominal.as_ref().map_or(0.0, |t| t.null_sd);
    let improves = test.improvement_z.is_some_and(|z| z >= cfg.tie_z)
        && before - after > cfg.tie_z * std::f64::consts::SQRT_2 * spread;
    let no_gap = stands(&test.nominal) && !improves;
    let explained = !no_gap && !effects.is_empty() && stands(&test.corrected);
    let names: Vec<String> = effects
        .iter()
        .map(|e| format!("{} on {} = {:.4}", e.effect.name(), e.target, e.value))
        .collect();
    let p = |t: &Option<super::bootstrap::TestResult>| {
        t.as_ref().map_or("no test".into(), |t| {
            format!("p = {:.3}, z = {:.2}", t.p_value, t.z)
        })
    };
    let summary = if no_gap {
        format!(
            "no gap: the nominal model stands its bootstrap test ({}; α = {})",
            p(&test.nominal),
            cfg.alpha
        )
    } else if explained {
        format!(
            "explained by {} ({}; α = {}): held-out discrepancy {before:.2} → {after:.2} (its bootstrap mean {floor:.2})",
            names.join(" + "),
            p(&test.corrected),
            cfg.alpha
        )
    } else {
        format!(
            "unexplained: the closest effects ({}) fail their bootstrap test ({}; α = {}), {ratio:.2}× its mean",
            if names.is_empty() {
                "none kept".to_string()
            } else {
                names.join(" + ")
            },
            p(&test.corrected),
            cfg.alpha
        )
    };
    Verdict {
        explained: explained || no_gap,
        kind: if no_gap {
            "no gap"
        } else if explained {
            "explained"
        } else {
            "unexplained"
        }
        .into(),
        test,
        identified: explained,
        separate_by: None,
        effects: if explained { effects.to_vec() } else { vec![] },
        closest: effects.to_vec(),
        alternatives: vec![],
        heldout_shrink: 1.0 - after / before,
        excess_shrink: 1.0 - (after - floor) / (before - floor),
        residual_over_noise: ratio,
        summary,
    }
}
