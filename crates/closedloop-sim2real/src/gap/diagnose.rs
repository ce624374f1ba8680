//! The diagnosis pipeline: check the data ([`super::contract`]), split the episodes,
//! estimate the noise, choose the shooting horizon, fit and rank every single candidate
//! of the effect library ([`super::singles`]), add effects by greedy forward selection
//! while the current model fails a cheap bootstrap test, and give the verdict from the
//! final parametric-bootstrap tests ([`super::bootstrap`], [`super::verdict`]).
//!
//! A further effect is kept only if it removes at least `min_gain` of the remaining
//! held-out discrepancy above the floor. The verdict is *no gap* when the nominal model
//! passes its test at level `alpha`, *explained* when the corrected model does, and
//! *unexplained* otherwise (the localisation is given either way). It does not write
//! files (the CLI's `gap` command does).

use super::bootstrap;
use super::contract::{burn_in, check_length, check_observed, split};
use super::effects::{Candidate, catalog, find};
use super::evaluate::Evaluator;
use super::fit::FitConfig;
use super::identify;
use super::locate::{locate, profile};
use super::noise_bounds;
use super::noise_model::{self, NoiseModel};
use super::report::{Diagnosis, Discrepancies, History, Profiles, VerdictTest};
use super::scales::DataScales;
use super::score::noise_levels;
use super::select::{Selected, forward_select, horizon_choice};
use super::shoot::{Commands, ShootConfig};
use super::singles::{Singles, rank_singles};
use super::velocity::position_only;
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
    /// Level of the verdict's test ([`super::bootstrap`]): a model stands while its
    /// held-out discrepancy's one-sided p-value under its own bootstrap is at least this.
    pub alpha: f64,
    /// Bootstrap draws of the verdict's tests.
    pub test_draws: usize,
    /// Bootstrap draws of the cheap tests that decide whether forward selection goes on.
    pub selection_draws: usize,
    /// Golden-section evaluations per effect when a bootstrap draw re-fits the magnitudes.
    pub test_polish: usize,
    /// Noise-level floor as a share of each dimension's spread.
    pub noise_floor_share: f64,
    /// Bootstrap draws of the noise floor.
    pub floor_draws: usize,
    /// Candidates whose held-out discrepancy is not above the best one's by this many
    /// standard errors of the paired per-segment difference are reported as
    /// indistinguishable alternatives.
    pub tie_z: f64,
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
            alpha: 0.01,
            test_draws: 10,
            selection_draws: 4,
            test_polish: 6,
            noise_floor_share: 1e-6,
            floor_draws: 2,
            tie_z: 2.0,
            beam: 3,
            addition_pool: 15,
            pair_jobs: 2,
            polish_steps: 10,
            seed: 0,
        }
    }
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
    check_observed(scene, data)?;
    let (train, held) = split(data.episodes.len(), cfg.holdout, cfg.seed)?;
    let sigma = noise_levels(data, cfg.noise_floor_share);
    let scales = DataScales::measure(scene, data);
    let cands = catalog(scene, &data.names, &scales);
    let burn = burn_in(&cands, data);
    let min_h = cfg
        .horizons
        .iter()
        .copied()
        .filter(|&h| h >= 2)
        .min()
        .unwrap_or(2);
    let shortest = check_length(data, burn, min_h)?;
    progress("choosing the shooting horizon");
    let horizon = horizon_choice(scene, data, &sigma, commands, cfg, &train, shortest, burn)?;
    let shoot = ShootConfig {
        horizon: horizon.frames,
        burn_in: burn,
    };
    let ev = Evaluator::new(scene, data, sigma.clone(), shoot, commands);
    let Singles {
        results,
        base_train: base,
        base_held,
    } = rank_singles(&ev, &cands, &train, &held, cfg, progress)?;
    let nominal = ev.scene_hypothesis(&[]);
    let everyone: Vec<usize> = (0..data.episodes.len()).collect();
    let nv = scene.model.ffi().nv as usize;
    // The selection's noise model: under the best single effect (the nominal model's
    // errors would count the gap itself as noise).
    progress("fitting the noise model; greedy forward selection");
    let best_single: Vec<(&Candidate, f64)> = results
        .first()
        .filter(|r| r.heldout.is_some_and(|h| h < base_held))
        .and_then(|r| Some((find(&cands, r.effect, &r.target)?, r.value)))
        .into_iter()
        .collect();
    let best_hyp = ev.scene_hypothesis(&best_single);
    let sigma_sel = ev
        .one_step_sigma(&best_hyp, &everyone, &sigma)
        .unwrap_or_else(|| sigma.clone());
    let noise_sel = noise_bounds::bounds(&ev, &sigma, &sigma_sel)
        .and_then(|b| noise_model::fit(&ev, &best_hyp, &everyone, &b, cfg.seed))
        .unwrap_or_else(|| NoiseModel::measurement_only(&sigma, nv, data));
    let null0 = bootstrap::test(
        &ev,
        &[],
        &[],
        base_held,
        &noise_sel,
        &train,
        &held,
        cfg.selection_draws,
        0,
        cfg.seed,
    );
    let floor0 = null0.as_ref().map_or(0.0, |t| t.null_mean);
    let explained = |terms: &[&Candidate], values: &[f64], heldout: f64| -> bool {
        bootstrap::test(
            &ev,
            terms,
            values,
            heldout,
            &noise_sel,
            &train,
            &held,
            cfg.selection_draws,
            0,
            cfg.seed,
        )
        .is_some_and(|t| t.accepts(cfg.alpha))
    };
    let base_held_fit = base_held;
    let Selected {
        effects,
        heldout: _,
        steps,
    } = forward_select(
        &ev, &cands, &results, base_held, floor0, &train, &held, cfg, &explained,
    );
    let chosen: Vec<(&Candidate, f64)> = effects
        .iter()
        .filter_map(|e| find(&cands, e.effect, &e.target).map(|c| (c, e.value)))
        .collect();
    progress("the verdict's bootstrap tests and localisation");
    let (diverged0, evaluated0) = ev.counts();
    let corrected = ev.scene_hypothesis(&chosen);
    // Refine the noise levels with the corrected model's one-frame predictions: the
    // model-free estimate also counts the commands' frame-to-frame jitter (the feedback
    // acting on noisy readings), which the replayed commands reproduce.
    let sigma1 = ev
        .one_step_sigma(&corrected, &everyone, &sigma)
        .unwrap_or_else(|| sigma.clone());
    let ev = Evaluator::new(scene, data, sigma1.clone(), shoot, commands);
    let base_held = ev.batch(std::slice::from_ref(&nominal), &held)[0].unwrap_or(base_held);
    let after = ev.batch(std::slice::from_ref(&corrected), &held)[0].unwrap_or(f64::NAN);
    let noise = noise_bounds::bounds(&ev, &sigma, &sigma1)
        .and_then(|b| noise_model::fit(&ev, &corrected, &everyone, &b, cfg.seed))
        .unwrap_or_else(|| NoiseModel::measurement_only(&sigma1, nv, data));
    let terms: Vec<&Candidate> = chosen.iter().map(|c| c.0).collect();
    let values: Vec<f64> = chosen.iter().map(|c| c.1).collect();
    let draws = cfg.test_draws;
    let nominal_test = bootstrap::test(
        &ev,
        &[],
        &[],
        base_held,
        &noise,
        &train,
        &held,
        draws,
        0,
        cfg.seed,
    );
    let corrected_test = (!terms.is_empty())
        .then(|| {
            bootstrap::test(
                &ev,
                &terms,
                &values,
                after,
                &noise,
                &train,
                &held,
                draws,
                cfg.test_polish,
                cfg.seed ^ 0xC0,
            )
        })
        .flatten();
    let floor = corrected_test
        .as_ref()
        .or(nominal_test.as_ref())
        .map_or(f64::NAN, |t| t.null_mean);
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
    let estimated = position_only(&data.names);
    location.joints = if estimated.is_empty() {
        super::forces::force_shares(scene, data, &sigma1, &everyone)
    } else {
        let aug = super::velocity::with_differenced_velocities(data);
        let s = noise_levels(&aug, cfg.noise_floor_share);
        super::forces::force_shares(scene, &aug, &s, &everyone)
    };
    let before_held: Vec<_> = held.iter().map(|&e| tables[e].clone()).collect();
    let (after_tables, _) = ev.tables(&corrected, &held)?;
    let profiles = Profiles {
        time_s: (0..shortest.max(1)).map(|f| f as f64 / data.fps).collect(),
        names: data.names.clone(),
        before: profile(&before_held),
        after: profile(&after_tables),
    };
    let improvement_z = (!terms.is_empty())
        .then(|| {
            let segs = |h| ev.segment_means(h, &held);
            identify::paired_z(&segs(&corrected)?, &segs(&nominal)?)
        })
        .flatten();
    let test = VerdictTest {
        method: format!(
            "parametric bootstrap under the model judged: {draws} synthetic recordings from the recorded anchors and commands with the fitted noise (measurement per dimension, process per dof), the effect magnitudes re-fitted on each (golden section, {} evaluations per effect), scored on the held-out episodes; one-sided p-value of the real held-out discrepancy from Student's t with draws − 1 degrees of freedom (the predictive distribution of one more draw)",
            cfg.test_polish
        ),
        alpha: cfg.alpha,
        corrected: corrected_test,
        nominal: nominal_test,
        improvement_z,
    };
    let mut verdict = super::verdict::verdict(base_held, after, floor, &effects, test, cfg);
    super::verdict::alternatives(&ev, &cands, &results, &held, cfg, &mut verdict);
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
        noise_model: noise,
        history: History {
            burn_in_frames: burn,
            burn_in_s: burn as f64 / data.fps,
            method: format!(
                "burn-in: the first {burn} frames of every episode are simulated from frame 0 but neither anchored nor scored, as long as the longest candidate delay ({:.3} s){} — what the actuators received or the sensors read before the recording began is not assumed",
                burn as f64 / data.fps,
                if estimated.is_empty() {
                    ""
                } else {
                    " and the velocity window of the position-only joints"
                }
            ),
        },
        estimated_velocities: estimated,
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
