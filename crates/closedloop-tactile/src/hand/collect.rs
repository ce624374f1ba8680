//! Random grasp trials in parallel (Sec. 4.5.1): trial i of an object grasps at a pose
//! drawn from its own seed (`SeedSeq(seed).child(object).child(i)`), so the set does not
//! depend on the thread count; each trial is a fresh grasp, lifted and shaken.

use super::config::{GraspObject, TrialConfig};
use super::sim::HandSim;
use crate::TactileError;
use crate::dataset::GraspTrial;
use closedloop_core::seed::{SeedSeq, rng_from_seed};
use closedloop_sim::Scene;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc;

/// What to collect.
#[derive(Debug, Clone, PartialEq)]
pub struct CollectSpec {
    /// Objects, each getting `trials` trials.
    pub objects: Vec<GraspObject>,
    /// Trials per object.
    pub trials: usize,
    /// Pose noise scale (1: the thesis' noise).
    pub noise_scale: f64,
    /// Root seed.
    pub seed: u64,
    /// Worker threads.
    pub threads: usize,
}

/// The seed of trial `i` of `object`.
pub fn trial_seed(seed: u64, object: GraspObject, i: usize) -> u64 {
    let o = GraspObject::ALL
        .iter()
        .position(|x| *x == object)
        .unwrap_or(0) as u64;
    SeedSeq::new(SeedSeq::new(seed).child(o)).child(i as u64)
}

/// One trial: a random grasp of `object`, lifted and shaken.
pub fn trial(sim: &mut HandSim, noise_scale: f64, seed: u64) -> Result<GraspTrial, TactileError> {
    let mut rng = rng_from_seed(seed);
    let pose = sim
        .config()
        .random_pose(sim.object(), noise_scale, &mut rng);
    let rec = sim.grasp(pose)?;
    let held = sim.shake()?;
    Ok(GraspTrial {
        object: sim.object(),
        pose,
        held,
        sequence: rec.sequence,
    })
}

/// The trials of `spec`, object-major in trial order; `progress(done, total)` is called
/// on the calling thread after each trial.
pub fn collect(
    scene: &Scene,
    cfg: &TrialConfig,
    spec: &CollectSpec,
    progress: &dyn Fn(usize, usize),
) -> Result<Vec<GraspTrial>, TactileError> {
    let jobs: Vec<(GraspObject, usize)> = spec
        .objects
        .iter()
        .flat_map(|o| (0..spec.trials).map(move |i| (*o, i)))
        .collect();
    let threads = spec.threads.clamp(1, jobs.len().max(1));
    let next = AtomicUsize::new(0);
    let (tx, rx) = mpsc::channel::<()>();
    let work = |tx: mpsc::Sender<()>| -> Result<Vec<(usize, GraspTrial)>, TactileError> {
        let mut sims: Vec<Option<HandSim>> = spec.objects.iter().map(|_| None).collect();
        let mut out = Vec::new();
        loop {
            let j = next.fetch_add(1, Ordering::Relaxed);
            let Some(&(object, i)) = jobs.get(j) else {
                return Ok(out);
            };
            let sim = match &mut sims[j / spec.trials] {
                Some(sim) => sim,
                empty => empty.insert(HandSim::new(scene, object, cfg.clone())?),
            };
            out.push((
                j,
                trial(sim, spec.noise_scale, trial_seed(spec.seed, object, i))?,
            ));
            let _ = tx.send(());
        }
    };
    let results: Vec<Result<Vec<(usize, GraspTrial)>, TactileError>> = std::thread::scope(|s| {
        let workers: Vec<_> = (0..threads)
            .map(|_| {
                let tx = tx.clone();
                s.spawn(|| work(tx))
            })
            .collect();
        drop(tx);
        for (done, ()) in rx.iter().enumerate() {
            progress(done + 1, jobs.len());
        }
        workers
            .into_iter()
            .map(|w| w.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
            .collect()
    });
    let mut all = Vec::with_capacity(jobs.len());
    for r in results {
        all.extend(r?);
    }
    all.sort_by_key(|(j, _)| *j);
    Ok(all.into_iter().map(|(_, t)| t).collect())
}
