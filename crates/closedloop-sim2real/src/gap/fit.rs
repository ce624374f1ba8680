//! Fitting effect magnitudes to the recording: a coarse screening of every candidate on its
//! grid (on a subset of the training episodes), then the cross-entropy method (CEM) over a
//! diagonal Gaussian in each candidate's search coordinate for the most promising ones,
//! with all candidates' samples of an iteration scored in one parallel batch. Several
//! effects can be fitted jointly (greedy forward selection refits the pair).
//!
//! It minimises the training discrepancy only; ranking on held-out episodes is
//! [`super::diagnose`]'s.

use super::effects::{Candidate, Coord};
use super::evaluate::{Evaluator, Realized};
use super::hypothesis::{Hypothesis, realize};
use closedloop_core::seed::{Rng, rng_from_seed, standard_normal};

/// Fitting settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitConfig {
    /// Training episodes used for screening (the first ones of the split).
    pub screen_episodes: usize,
    /// Candidates refined with CEM after screening.
    pub refine_top: usize,
    /// CEM samples per iteration (the incumbent best is kept on top of these).
    pub population: usize,
    /// CEM iterations.
    pub iterations: usize,
    /// CEM elite size.
    pub elite: usize,
    /// Seed of the CEM samples.
    pub seed: u64,
}

impl Default for FitConfig {
    /// Screening on 6 episodes, 6 candidates refined with 4 CEM iterations of 8 samples and
    /// 3 elites: enough for 1-2 parameters, inside the 60 s budget on 2 cores.
    fn default() -> Self {
        Self {
            screen_episodes: 6,
            refine_top: 6,
            population: 8,
            iterations: 4,
            elite: 3,
            seed: 0,
        }
    }
}

/// Builds the simulator hypothesis of `fixed` plus `terms` at `values`.
fn hypothesis(
    ev: &Evaluator<'_>,
    fixed: &Hypothesis<'_>,
    terms: &[&Candidate],
    values: &[f64],
) -> Realized {
    let mut h: Vec<(&Candidate, f64)> = fixed.to_vec();
    h.extend(terms.iter().copied().zip(values.iter().copied()));
    realize(ev.scene, ev.data.names.len(), &h)
}

/// Each candidate's best grid value and its discrepancy on `episodes` with `fixed` held;
/// `None` where every grid value diverged.
pub fn screen(
    ev: &Evaluator<'_>,
    cands: &[&Candidate],
    fixed: &Hypothesis<'_>,
    episodes: &[usize],
) -> Vec<Option<(f64, f64)>> {
    let mut hyps = Vec::new();
    let mut owner = Vec::new();
    for (i, c) in cands.iter().enumerate() {
        for &v in &c.grid {
            hyps.push(hypothesis(ev, fixed, &[c], &[v]));
            owner.push((i, v));
        }
    }
    let scores = ev.batch(&hyps, episodes);
    let mut best: Vec<Option<(f64, f64)>> = vec![None; cands.len()];
    for ((i, v), s) in owner.into_iter().zip(scores) {
        if let Some(s) = s
            && best[i].is_none_or(|(_, b)| s < b)
        {
            best[i] = Some((v, s));
        }
    }
    best
}

/// A joint fit of some candidates on top of fixed ones.
#[derive(Debug, Clone)]
pub struct Job<'c> {
    /// The candidates fitted together.
    pub terms: Vec<&'c Candidate>,
    /// Starting values.
    pub init: Vec<f64>,
}

/// The initial CEM standard deviation of a candidate's search coordinate.
fn initial_std(c: &Candidate) -> f64 {
    match c.coord {
        Coord::Log => 0.4,
        Coord::Linear => {
            let lo = c.grid.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = c.grid.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            ((hi - lo) / 6.0).max((c.bounds.1 - c.bounds.0) / 100.0)
        }
    }
}

fn sample(rng: &mut Rng, job: &Job<'_>, mean: &[f64], std: &[f64]) -> Vec<f64> {
    job.terms
        .iter()
        .enumerate()
        .map(|(k, c)| c.clamp(c.coord.to_v(mean[k] + std[k] * standard_normal(rng))))
        .collect()
}

/// Refines every job with CEM on `episodes`; returns each job's best values and training
/// discrepancy (`None` if nothing it tried was finite).
pub fn refine(
    ev: &Evaluator<'_>,
    jobs: &[Job<'_>],
    fixed: &Hypothesis<'_>,
    episodes: &[usize],
    cfg: &FitConfig,
) -> Vec<Option<(Vec<f64>, f64)>> {
    let mut rng = rng_from_seed(cfg.seed);
    let mut mean: Vec<Vec<f64>> = jobs
        .iter()
        .map(|j| {
            j.terms
                .iter()
                .zip(&j.init)
                .map(|(c, v)| c.coord.to_x(c.clamp(*v)))
                .collect()
        })
        .collect();
    let mut std: Vec<Vec<f64>> = jobs
        .iter()
        .map(|j| j.terms.iter().map(|c| initial_std(c)).collect())
        .collect();
    let mut best: Vec<Option<(Vec<f64>, f64)>> = vec![None; jobs.len()];
    for it in 0..cfg.iterations.max(1) {
        let mut hyps = Vec::new();
        let mut owner: Vec<(usize, Vec<f64>)> = Vec::new();
        for (j, job) in jobs.iter().enumerate() {
            let mut vals: Vec<Vec<f64>> = (0..cfg.population)
                .map(|_| sample(&mut rng, job, &mean[j], &std[j]))
                .collect();
            if it == 0 {
                vals.push(
                    job.init
                        .iter()
                        .zip(&job.terms)
                        .map(|(v, c)| c.clamp(*v))
                        .collect(),
                );
            }
            for v in vals {
                hyps.push(hypothesis(ev, fixed, &job.terms, &v));
                owner.push((j, v));
            }
        }
        let scores = ev.batch(&hyps, episodes);
        let mut scored: Vec<Vec<(Vec<f64>, f64)>> = vec![Vec::new(); jobs.len()];
        for ((j, v), s) in owner.into_iter().zip(scores) {
            if let Some(s) = s {
                scored[j].push((v, s));
            }
        }
        for (j, job) in jobs.iter().enumerate() {
            let pool = &mut scored[j];
            if let Some(b) = &best[j] {
                pool.push(b.clone());
            }
            pool.sort_by(|a, b| a.1.total_cmp(&b.1));
            let Some(top) = pool.first() else { continue };
            best[j] = Some(top.clone());
            let elite = &pool[..cfg.elite.clamp(1, pool.len())];
            for (k, c) in job.terms.iter().enumerate() {
                let xs: Vec<f64> = elite.iter().map(|(v, _)| c.coord.to_x(v[k])).collect();
                let m = xs.iter().sum::<f64>() / xs.len() as f64;
                let var = xs.iter().map(|x| (x - m).powi(2)).sum::<f64>() / xs.len() as f64;
                mean[j][k] = m;
                // Keep a quarter of the previous spread so that CEM does not collapse on
                // three near-identical elites before it has looked around.
                std[j][k] = var.sqrt().max(0.25 * std[j][k]);
            }
        }
    }
    best
}

/// Polishes jointly fitted `values` of `terms` on `episodes` by golden-section search on
/// each coordinate in turn (±20 % in log coordinates, ±20 % or 2 % of the range in linear
/// ones), `steps` evaluations per coordinate: CEM finds the basin, this its bottom — a
/// strong effect such as a large dry friction leaves a residual far above noise when
/// its magnitude is 5 % off. Returns the values and their training discrepancy.
pub fn polish(
    ev: &Evaluator<'_>,
    terms: &[&Candidate],
    values: &[f64],
    episodes: &[usize],
    steps: usize,
) -> (Vec<f64>, Option<f64>) {
    let mut v = values.to_vec();
    let score = |v: &[f64]| -> f64 {
        ev.batch(&[hypothesis(ev, &[], terms, v)], episodes)[0].unwrap_or(f64::INFINITY)
    };
    let mut best = score(&v);
    let g = (5f64.sqrt() - 1.0) / 2.0;
    for (k, c) in terms.iter().enumerate() {
        let x0 = c.coord.to_x(v[k]);
        let w = match c.coord {
            Coord::Log => 0.2,
            Coord::Linear => (0.2 * v[k].abs()).max((c.bounds.1 - c.bounds.0) / 50.0),
        };
        let lo = c.coord.to_x(c.bounds.0.max(c.coord.to_v(x0 - w)));
        let hi = c.coord.to_x(c.bounds.1.min(c.coord.to_v(x0 + w)));
        let at = |x: f64, v: &mut Vec<f64>| {
            v[k] = c.clamp(c.coord.to_v(x));
            score(v)
        };
        let (mut a, mut b) = (lo, hi);
        let mut trial = v.clone();
        let (mut x1, mut x2) = (b - g * (b - a), a + g * (b - a));
        let (mut f1, mut f2) = (at(x1, &mut trial), at(x2, &mut trial));
        for _ in 0..steps.saturating_sub(2) {
            if f1 < f2 {
                b = x2;
                (x2, f2) = (x1, f1);
                x1 = b - g * (b - a);
                f1 = at(x1, &mut trial);
            } else {
                a = x1;
                (x1, f1) = (x2, f2);
                x2 = a + g * (b - a);
                f2 = at(x2, &mut trial);
            }
        }
        let (x, f) = if f1 < f2 { (x1, f1) } else { (x2, f2) };
        if f < best {
            best = f;
            v[k] = c.clamp(c.coord.to_v(x));
        }
    }
    (v, best.is_finite().then_some(best))
}
