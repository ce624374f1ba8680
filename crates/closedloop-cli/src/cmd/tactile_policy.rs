//! `closedloop tactile train-regrasp|train-general|eval`: the regrasp policies on the
//! simulated hand — REPS for one object, the general policy on the individual policies'
//! corrections, and the Table 4.1 evaluation of either.

use super::tactile::{EvalArgs, GeneralArgs, RegraspArgs};
use super::tactile_io::{PolicyFile, load_json, object_trials, parse_objects, save_json};
use crate::Global;
use crate::progress::bar;
use anyhow::{Result, bail};
use closedloop_sim::Scene;
use closedloop_tactile::dataset::read_trials;
use closedloop_tactile::evaluate::{RegraspPolicy, evaluate};
use closedloop_tactile::hand::{HandSim, HandWorld, SCENE, TrialConfig};
use closedloop_tactile::transfer::{TransferSet, transfer_set};
use closedloop_tactile::{
    GeneralPolicyConfig, GraspSequence, RegraspConfig, StabilityPredictor, learn_regrasp,
};
use std::time::Instant;

fn world<'a>(p: &'a StabilityPredictor, object: &str, seed: u64) -> Result<HandWorld<'a>> {
    let o = parse_objects(&[object.to_string()])?[0];
    let sim = HandSim::new(&Scene::load(SCENE)?, o, TrialConfig::default())?;
    Ok(HandWorld::new(sim, p, 1.0, seed))
}

pub fn run_regrasp(g: Global, a: RegraspArgs) -> Result<()> {
    let pred: StabilityPredictor = load_json(&a.predictor)?;
    let cfg = RegraspConfig {
        features: pred.inputs.dims(),
        samples_per_update: a.samples,
        updates: a.updates,
        seed: g.seed,
        ..RegraspConfig::default()
    };
    let mut w = world(&pred, &pred.object, g.seed.wrapping_add(1))?;
    let t0 = Instant::now();
    let run = learn_regrasp(&mut w, &cfg)?;
    let file = PolicyFile::Linear {
        object: pred.object.clone(),
        predictor: a.predictor.clone(),
        policy: run.policy(cfg.features)?,
        mean_reward: run.mean_reward.clone(),
    };
    save_json(&a.out.join("policy.json"), &file)?;
    if !g.quiet {
        let r: Vec<String> = run.mean_reward.iter().map(|r| format!("{r:.2}")).collect();
        println!(
            "{}: mean reward per update [{}] ({} grasps, {} regrasps, {:.0} s) -> {}",
            pred.object,
            r.join(", "),
            w.stats.grasps,
            w.stats.regrasps,
            t0.elapsed().as_secs_f64(),
            a.out.display()
        );
    }
    Ok(())
}

pub fn run_general(g: Global, a: GeneralArgs) -> Result<()> {
    let trials = read_trials(&a.dataset)?;
    let shared: StabilityPredictor = load_json(&a.shared)?;
    let mut set = TransferSet::default();
    for path in &a.policies {
        let PolicyFile::Linear {
            object,
            predictor,
            policy,
            ..
        } = load_json(path)?
        else {
            bail!("{}: not a linear (individual) policy", path.display());
        };
        let own: StabilityPredictor = load_json(&predictor)?;
        let failed: Vec<&GraspSequence> = object_trials(&trials, std::slice::from_ref(&object))?
            .into_iter()
            .filter(|t| !t.held)
            .map(|t| &t.sequence)
            .collect();
        set.extend(transfer_set(&failed, &own, &policy, &shared)?);
    }
    let cfg = GeneralPolicyConfig {
        seed: g.seed,
        ..GeneralPolicyConfig::default()
    };
    let fit = set.fit_general(&cfg)?;
    save_json(&a.out.join("metrics.json"), &fit)?;
    if !g.quiet {
        println!(
            "general policy ({} parameters) on {} transfer pairs, best epoch {}, test MSE {:.3e} -> {}",
            fit.policy.parameters(),
            set.len(),
            fit.history.best_epoch,
            fit.test_mse,
            a.out.display()
        );
    }
    save_json(
        &a.out.join("policy.json"),
        &PolicyFile::General { policy: fit.policy },
    )?;
    Ok(())
}

pub fn run_eval(g: Global, a: EvalArgs) -> Result<()> {
    let pred: StabilityPredictor = load_json(&a.predictor)?;
    let policy: Box<dyn RegraspPolicy> = match load_json(&a.policy)? {
        PolicyFile::Linear { policy, .. } => Box::new(policy),
        PolicyFile::General { policy } => Box::new(policy),
    };
    let mut w = world(&pred, &a.object, g.seed)?;
    let pb = bar(a.trials as u64, "trials", g.quiet);
    let ev = evaluate(&mut w, policy.as_ref(), a.trials, a.regrasps, &|d, _| {
        pb.set_position(d as u64)
    })?;
    pb.finish_and_clear();
    let within: Vec<String> = (1..=a.regrasps)
        .map(|k| format!("{k}: {:.1} %", 100.0 * ev.rate_within(k)))
        .collect();
    println!(
        "{}: no regrasp {:.1} %; within {} ({} trials, {} regrasps)",
        a.object,
        100.0 * ev.base_rate(),
        within.join(", "),
        ev.trials,
        ev.regrasps
    );
    if !g.quiet {
        println!("{}", serde_json::to_string(&ev)?);
    }
    Ok(())
}
