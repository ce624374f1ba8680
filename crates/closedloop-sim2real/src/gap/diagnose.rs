//! The diagnosis pipeline: split the episodes, estimate the noise, choose the shooting
//! horizon, screen and fit every candidate of the effect library on the training
//! episodes, rank them on the held-out ones with a penalty per parameter, add effects by
//! greedy forward selection, and give the verdict against the noise floor.
//!
//! Ranking score: held-out discrepancy × (1 + `penalty` × parameters). A further effect is
//! kept only if it removes at least `min_gain` of the remaining held-out discrepancy above
//! the noise floor. The verdict is *explained* when the chosen effects bring the held-out
//! discrepancy within `explained_ratio` of the floor, *no gap* when the nominal model is
//! already there, and *unexplained* otherwise (the localisation is given either way).

use super::effects::{Candidate, catalog, find};
use super::evaluate::Evaluator;
use super::fit::{FitConfig, Job, refine, screen};
use super::locate::{locate, profile};
use super::report::{CandidateResult, Diagnosis, Discrepancies, Profiles, Verdict};
use super::scales::DataScales;
use super::score::noise_levels;
use super::select::{Selected, forward_select, horizon_choice};
use super::shoot::{Commands, ShootConfig};
use crate::Sim2RealError;
use crate::recorded::RealData;
use closedloop_sim::Scene;
use std::time::Instant;

/// Diagnosis settings.
#[derive(Debug, Clone, PartialEq)]
pub struct DiagnoseConfig {
    /// Share of the episodes held out for ranking.
    pub holdout: f64,
    /// Shooting horizons tried (frames); the one where the nominal model stands furthest
    /// above its noise floor is used.
    pub horizons: Vec<usize>,
    /// Fitting settings.
    pub fit: FitConfig,
    /// Most effects combined.
    pub max_effects: usize,
    /// Ranking penalty per fitted parameter (relative).
    pub penalty: f64,
    /// Share of the remaining gap above noise a further effect must remove.
    pub min_gain: f64,
    /// Explained when held-out discrepancy ≤ this × the noise floor.
    pub explained_ratio: f64,
    /// Noise-level floor as a share of each dimension's spread.
    pub noise_floor_share: f64,
    /// Bootstrap draws of the noise floor.
    pub floor_draws: usize,
    /// Candidates whose held-out discrepancy is within this share of the best one's are
    /// reported as indistinguishable alternatives.
    pub tie: f64,
    /// Best singles from which the first addition of forward selection is searched.
    pub beam: usize,
    /// Best singles that forward selection considers as additions.
    pub addition_pool: usize,
    /// Additions per base set refitted jointly with CEM in a forward-selection round.
    pub pair_jobs: usize,
    /// Golden-section evaluations per chosen effect when polishing its magnitude.
    pub polish_steps: usize,
    /// Seed of the split, the bootstrap and CEM.
    pub seed: u64,
}

impl Default for DiagnoseConfig {
    fn default() -> Self {
        Self {
            holdout: 0.3,
            horizons: vec![5, 10, 20],
            fit: FitConfig::default(),
            max_effects: 2,
            penalty: 0.02,
            min_gain: 0.3,
            explained_ratio: 2.0,
            noise_floor_share: 1e-6,
            floor_draws: 2,
            tie: 0.05,
            beam: 3,
            addition_pool: 15,
            pair_jobs: 2,
            polish_steps: 10,
            seed: 0,
        }
    }
}

/// Splits episode positions `0..n` into (train, held-out), held-out ≈ `share` of them,
/// by a seeded shuffle.
pub fn split(n: usize, share: f64, seed: u64) -> Result<(Vec<usize>, Vec<usize>), Sim2RealError> {
    let held = (share * n as f64).round() as usize;
    if held == 0 {
        return Err(Sim2RealError::Config(format!(
            "the held-out split is empty: {n} episode(s) × holdout {share} rounds to 0; record more episodes or raise --holdout"
        )));
    }
    if held >= n {
        return Err(Sim2RealError::Config(format!(
            "no training episodes: holdout {share} of {n} episode(s) leaves none to fit on"
        )));
    }
    let mut order: Vec<usize> = (0..n).collect();
    let mut rng = closedloop_core::seed::rng_from_seed(seed);
    use rand::seq::SliceRandom;
    order.shuffle(&mut rng);
    let mut heldout = order[..held].to_vec();
    let mut train = order[held..].to_vec();
    heldout.sort_unstable();
    train.sort_unstable();
    Ok((train, heldout))
}

/// Diagnoses the gap between `scene` and `data`. `progress` receives one line per stage.
pub fn diagnose(
    scene: &Scene,
    data: &RealData,
    commands: Commands<'_>,
    cfg: &DiagnoseConfig,
    progress: &dyn Fn(&str),
) -> Result<Diagnosis, Sim2RealError> {
    let started = Instant::now();
    let (train, held) = split(data.episodes.len(), cfg.holdout, cfg.seed)?;
    let sigma = noise_levels(data, cfg.noise_floor_share);
    let shortest = data.episodes.iter().map(|e| e.obs.len()).min().unwrap_or(0);
    progress("choosing the shooting horizon");
    let horizon = horizon_choice(scene, data, &sigma, commands, cfg, &train, shortest)?;
    let ev = Evaluator::new(
        scene,
        data,
        sigma.clone(),
        ShootConfig {
            horizon: horizon.frames,
        },
        commands,
    );
    let scales = DataScales::measure(scene, data);
    let cands = catalog(scene, &data.names, &scales);
    let all: Vec<&Candidate> = cands.iter().collect();
    let screen_eps = &train[..cfg.fit.screen_episodes.clamp(1, train.len())];
    progress(&format!(
        "screening {} candidates on {} episodes",
        cands.len(),
        screen_eps.len()
    ));
    let screened = screen(&ev, &all, &[], screen_eps);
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
    let refined = refine(&ev, &jobs, &[], &train, &cfg.fit);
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
    let base = ev.batch(std::slice::from_ref(&nominal), &train)[0].ok_or_else(|| {
        Sim2RealError::Config("the nominal scene diverges on the recorded episodes".into())
    })?;
    let base_held = ev.batch(std::slice::from_ref(&nominal), &held)[0].ok_or_else(|| {
        Sim2RealError::Config("the nominal scene diverges on the held-out episodes".into())
    })?;
    let scored: Vec<usize> = (0..cands.len()).filter(|&i| value[i].is_some()).collect();
    let hyps: Vec<_> = scored
        .iter()
        .map(|&i| ev.scene_hypothesis(&[(&cands[i], value[i].unwrap_or(0.0))]))
        .collect();
    let held_scores = ev.batch(&hyps, &held);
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
    progress("greedy forward selection");
    let floor0 = ev
        .floor(&nominal, &held, cfg.floor_draws, cfg.seed)
        .unwrap_or(0.0);
    let base_held_fit = base_held;
    let Selected {
        effects,
        heldout: _,
        steps,
    } = forward_select(&ev, &cands, &results, base_held, floor0, &train, &held, cfg);
    let chosen: Vec<(&Candidate, f64)> = effects
        .iter()
        .filter_map(|e| find(&cands, e.effect, &e.target).map(|c| (c, e.value)))
        .collect();
    progress("noise floor and localisation");
    let (diverged0, evaluated0) = ev.counts();
    let corrected = ev.scene_hypothesis(&chosen);
    let everyone: Vec<usize> = (0..data.episodes.len()).collect();
    // Refine the noise levels with the corrected model's one-frame predictions: the
    // model-free estimate also counts the commands' frame-to-frame jitter (the feedback
    // acting on noisy readings), which the replayed commands reproduce.
    let sigma1 = ev
        .one_step_sigma(&corrected, &everyone, &sigma)
        .unwrap_or_else(|| sigma.clone());
    let ev = Evaluator::new(
        scene,
        data,
        sigma1.clone(),
        ShootConfig {
            horizon: horizon.frames,
        },
        commands,
    );
    let base_held = ev.batch(std::slice::from_ref(&nominal), &held)[0].unwrap_or(base_held);
    let after = ev.batch(std::slice::from_ref(&corrected), &held)[0].unwrap_or(f64::NAN);
    let floor = ev
        .floor(&corrected, &held, cfg.floor_draws, cfg.seed)
        .unwrap_or(f64::NAN);
    let (tables, contact) = ev.tables(&nominal, &everyone)?;
    let floor_all = ev
        .floor(&nominal, &everyone, 1, cfg.seed + 1)
        .unwrap_or(floor);
    let mut location = locate(
        data,
        &everyone,
        &tables,
        &contact,
        floor_all,
        horizon.frames,
    );
    location.joints = super::forces::force_shares(scene, data, &sigma1, &everyone);
    let before_held: Vec<_> = held.iter().map(|&e| tables[e].clone()).collect();
    let (after_tables, _) = ev.tables(&corrected, &held)?;
    let profiles = Profiles {
        time_s: (0..shortest.max(1)).map(|f| f as f64 / data.fps).collect(),
        names: data.names.clone(),
        before: profile(&before_held),
        after: profile(&after_tables),
    };
    let mut verdict = verdict(base_held, after, floor, &effects, cfg);
    if let Some(best) = results.first().and_then(|r| r.heldout) {
        verdict.alternatives = results
            .iter()
            .skip(1)
            .filter(|r| r.heldout.is_some_and(|h| h <= best * (1.0 + cfg.tie)))
            .map(|r| super::report::ChosenEffect {
                effect: r.effect,
                target: r.target.clone(),
                value: r.value,
            })
            .collect();
    }
    let (d1, e1) = ev.counts();
    let (diverged, evaluated) = (diverged0 + d1, evaluated0 + e1);
    let mut warnings = Vec::new();
    if diverged > 0 {
        warnings.push(format!(
            "{diverged} of {evaluated} hypotheses made the scene diverge and were discarded"
        ));
    }
    Ok(Diagnosis {
        scene: scene.name.clone(),
        dataset: data.label.clone(),
        commands: match commands {
            Commands::Replay => "replay".into(),
            Commands::Policy(_) => "policy".into(),
        },
        train_episodes: train.iter().map(|&e| data.episodes[e].index).collect(),
        heldout_episodes: held.iter().map(|&e| data.episodes[e].index).collect(),
        noise: data.names.iter().cloned().zip(sigma1).collect(),
        noise_model_free: data.names.iter().cloned().zip(sigma).collect(),
        horizon,
        discrepancy: Discrepancies {
            baseline_train: base,
            baseline_heldout_fit: base_held_fit,
            baseline_heldout: base_held,
            corrected_heldout: after,
            noise_floor: floor,
        },
        location,
        candidates: results,
        selection: steps,
        overrides: if verdict.effects.is_empty() {
            vec![]
        } else {
            corrected.0
        },
        verdict,
        profiles,
        diverged,
        evaluated,
        warnings,
        elapsed_s: started.elapsed().as_secs_f64(),
    })
}

fn verdict(
    before: f64,
    after: f64,
    floor: f64,
    effects: &[super::report::ChosenEffect],
    cfg: &DiagnoseConfig,
) -> Verdict {
    let ratio = after / floor;
    let no_gap = before <= cfg.explained_ratio * floor;
    let explained = ratio <= cfg.explained_ratio && !no_gap;
    let names: Vec<String> = effects
        .iter()
        .map(|e| format!("{} on {} = {:.4}", e.effect.name(), e.target, e.value))
        .collect();
    let summary = if no_gap {
        format!(
            "no gap: the nominal model is within {:.2}× the noise floor",
            before / floor
        )
    } else if explained {
        format!(
            "explained by {}: held-out discrepancy {before:.2} → {after:.2} (noise floor {floor:.2})",
            names.join(" + ")
        )
    } else {
        format!(
            "unexplained: the closest effects ({}) leave {ratio:.2}× the noise floor",
            names.join(" + ")
        )
    };
    Verdict {
        explained: explained || no_gap,
        effects: if explained { effects.to_vec() } else { vec![] },
        closest: effects.to_vec(),
        alternatives: vec![],
        heldout_shrink: 1.0 - after / before,
        excess_shrink: 1.0 - (after - floor) / (before - floor),
        residual_over_noise: ratio,
        summary,
    }
}
