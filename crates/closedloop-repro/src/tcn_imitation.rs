//! Fig. 5.6 (thesis Sec. 5.4.2): the robot learns to pour from one third-person video of
//! the demonstrator's hand, by PILQR on the TCN reward, with rewards from different
//! embeddings — multi-view TCN, single-view TCN, shuffle & learn (each trained here as in
//! [`crate::tcn_tables`] and selected by validation loss), an untrained TCN and raw pixels
//! (4×4 RGB, the "pixels" baseline) — compared by the beads the noise-free controller
//! transfers after each iteration. The video is a held-out-palette pour filmed by the
//! moving camera; the robot is filmed by the fixed camera in the scene's own colours.

use crate::frames::{Frame, FrameGrid};
use crate::plot::{LinePlot, Series};
use crate::report::{Figure, Report};
use crate::tcn_tables::{render_split, settings, train_all};
use crate::{Budget, ReproError};
use closedloop_data::Checkpoint;
use closedloop_nets::{Backend, load_named};
use closedloop_sim::task::PourActor;
use closedloop_sim::{OffscreenCamera, Scene};
use closedloop_tcn::TcnError;
use closedloop_tcn::appearance::Palette;
use closedloop_tcn::domain::{self, RewardNorm};
use closedloop_tcn::generate::{RenderConfig, SequenceSpec, render_sequence};
use closedloop_tcn::imitate::{ImitationConfig, ImitationOutcome, imitate};
use closedloop_tcn::model::{Embedder, load_tcn};
use closedloop_tcn::motion::SequenceKind;
use closedloop_tcn::reward_check::{RewardCheck, Script, check_reward};
use closedloop_tcn::train::{Method, TrainConfig};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

/// Options of the experiment beyond budget and seed.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PouringOptions {
    /// Load the learned rewards' TCNs from `<dir>/<method>/best_loss` instead of training.
    pub checkpoints: Option<PathBuf>,
    /// The TCN rewards' normalisation (default: [`RewardNorm`]'s).
    pub reward_norm: Option<RewardNorm>,
}

impl PouringOptions {
    /// The command-line flag of the first option given, if any.
    pub fn flag_given(&self) -> Option<&'static str> {
        if self.checkpoints.is_some() {
            Some("--checkpoints")
        } else if self.reward_norm.is_some() {
            Some("--reward-norm")
        } else {
            None
        }
    }

    /// The flags as they are typed (` --checkpoints DIR --reward-norm frame`).
    fn command_line(&self) -> String {
        let mut out = String::new();
        if let Some(d) = &self.checkpoints {
            let _ = write!(out, " --checkpoints {}", d.display());
        }
        if let Some(n) = self.reward_norm {
            let _ = write!(out, " --reward-norm {}", n.label());
        }
        out
    }
}

/// Where the learned rewards' TCNs come from: trained here, or loaded.
struct LearnedRewards {
    rewards: Vec<(String, Embedder)>,
    /// One sentence for the report.
    provenance: String,
    /// Per checkpoint: method, training config and selection metadata (for results.json).
    sources: serde_json::Value,
}

/// Trains the three TCNs as [`crate::tcn_tables`] does (selected by validation loss).
fn train_rewards(
    scene: &Scene,
    budget: Budget,
    seed: u64,
    threads: usize,
    progress: &dyn Fn(&str),
) -> Result<LearnedRewards, ReproError> {
    let (plan, render, base) = settings(budget, seed);
    progress("rendering the TCN training sequences");
    let (train_set, _) = render_split(scene, "train", &plan, &render, seed)?;
    let (val_set, _) = render_split(scene, "val", &plan, &render, seed)?;
    let methods = [Method::MvTriplet, Method::SvTriplet, Method::ShuffleLearn];
    let trained = train_all(&train_set, &val_set, &methods, &base, threads, progress)?;
    let device = Backend::Flex.device().map_err(TcnError::from)?;
    let mut rewards: Vec<(String, Embedder)> = Vec::new();
    for (method, out) in &trained {
        let cfg = TrainConfig {
            method: *method,
            ..base.clone()
        }
        .net_config(96, 96);
        let net = load_named(cfg.init(&device).map_err(TcnError::from)?, &out.best_loss.1)
            .map_err(TcnError::from)?;
        rewards.push((
            method.label().into(),
            Embedder::Net(Box::new(net), device.clone()),
        ));
    }
    Ok(LearnedRewards {
        rewards,
        provenance: format!(
            "TCNs: {} steps of {} on {} training sequences, selected by validation loss.",
            base.steps,
            base.batch,
            train_set.sequences.len()
        ),
        sources: serde_json::to_value(&base)?,
    })
}

/// Loads `dir/<method>/best_loss` for every method that has one (the layout of
/// `tcn-tables`' `checkpoints/` and of `closedloop train tcn --run <method>`).
fn load_rewards(dir: &Path) -> Result<LearnedRewards, ReproError> {
    let device = Backend::Flex.device().map_err(TcnError::from)?;
    let mut rewards = Vec::new();
    let mut sources = Vec::new();
    let mut described = Vec::new();
    for method in Method::ALL.iter().rev() {
        let ck_dir = dir.join(method.label()).join("best_loss");
        if !ck_dir.is_dir() {
            continue;
        }
        let (net, cfg) = load_tcn(&ck_dir, &device, None)?;
        if (cfg.height, cfg.width) != (96, 96) {
            return Err(ReproError::Usage(format!(
                "{}: the TCN takes {}x{} images; this experiment renders 96x96",
                ck_dir.display(),
                cfg.width,
                cfg.height
            )));
        }
        let meta = Checkpoint::load(&ck_dir).map_err(TcnError::from)?;
        let training = meta.config.get("training").cloned().unwrap_or_default();
        let step = meta
            .metrics
            .get("step")
            .and_then(|s| s.as_u64())
            .unwrap_or(0);
        described.push(format!(
            "{} ({} steps of {}, step {step} selected)",
            method.label(),
            training.get("steps").and_then(|s| s.as_u64()).unwrap_or(0),
            training.get("batch").and_then(|s| s.as_u64()).unwrap_or(0),
        ));
        sources.push(serde_json::json!({
            "method": method.label(), "checkpoint": ck_dir, "training": training,
            "selection": meta.metrics,
        }));
        rewards.push((
            method.label().into(),
            Embedder::Net(Box::new(net), device.clone()),
        ));
    }
    if rewards.is_empty() {
        return Err(ReproError::Usage(format!(
            "{}: no <method>/best_loss TCN checkpoint (methods: {})",
            dir.display(),
            Method::ALL.map(Method::label).join(", ")
        )));
    }
    Ok(LearnedRewards {
        rewards,
        provenance: format!(
            "TCNs loaded from `{}`, selected by validation loss: {}.",
            dir.display(),
            described.join(", ")
        ),
        sources: serde_json::Value::Array(sources),
    })
}

/// Runs the reproduction; with `options.checkpoints`, the learned rewards' TCNs are loaded
/// from it instead of trained (see [`load_rewards`]).
pub fn run(
    budget: Budget,
    seed: u64,
    threads: usize,
    options: &PouringOptions,
    progress: &dyn Fn(&str),
) -> Result<Report, ReproError> {
    let started = Instant::now();
    let scene = Scene::load("pour_v1")?;
    let learned = match &options.checkpoints {
        Some(dir) => load_rewards(dir)?,
        None => train_rewards(&scene, budget, seed, threads, progress)?,
    };
    let (_, _, base) = settings(budget, seed);
    let device = Backend::Flex.device().map_err(TcnError::from)?;
    let mut rewards = learned.rewards;
    let cfg = base.net_config(96, 96);
    let untrained = closedloop_nets::device::try_seeded(&device, seed, || cfg.init(&device))
        .map_err(TcnError::from)?;
    rewards.push((
        "untrained TCN".into(),
        Embedder::Net(Box::new(untrained), device.clone()),
    ));
    rewards.push(("raw pixels (4×4)".into(), Embedder::Pixels(4)));
    progress("rendering the demonstration");
    let demo_cfg = RenderConfig {
        views: vec!["moving".into()],
        width: 96,
        height: 96,
        stride: 1,
    };
    let mut cam = OffscreenCamera::new(&scene.model, 96, 96, false)?;
    let demo_spec = SequenceSpec {
        kind: SequenceKind::Pour,
        actor: PourActor::Human,
        palette: Palette::HeldOut,
        seed: seed ^ 0xDE30,
        held: true,
    };
    let demo = render_sequence(&scene, demo_spec, &demo_cfg, &mut cam)?;
    let demo_beads = demo.labels.last().map_or(0, |l| l.in_recipient);
    let frames: Vec<&[u8]> = demo.views[0].iter().map(Vec::as_slice).collect();
    let config = ImitationConfig {
        iterations: budget.pick(1, 5, 10),
        samples: budget.pick(4, 8, 10),
        seed,
        normalisation: options.reward_norm.unwrap_or_default(),
        ..ImitationConfig::default()
    };
    let mut results: Vec<(String, ImitationOutcome)> = Vec::new();
    let mut checks: Vec<(String, RewardCheck)> = Vec::new();
    for (name, embedder) in rewards {
        let (target, embedder) = domain::reward_sides(embedder, &frames, &scene, &config)?;
        let embedder = Arc::new(embedder);
        progress(&format!("{name}: reward check"));
        let check = check_reward(
            &scene,
            Arc::clone(&embedder),
            target.clone(),
            &config,
            budget.pick(1, 2, 3),
            seed,
        )?;
        checks.push((name.clone(), check));
        let out = imitate(&scene, embedder, target, &config, threads, &mut |p| {
            progress(&format!(
                "{name}: iteration {}, {} beads",
                p.iteration, p.beads
            ));
        })?;
        results.push((name, out));
    }
    let frame = |rgb: &[u8]| Frame {
        width: 96,
        height: 96,
        rgb: rgb.to_vec(),
    };
    let mut strip: Vec<Frame> = demo.views[0].iter().step_by(10).map(|f| frame(f)).collect();
    let columns = strip.len();
    if let Some((_, best)) = results
        .iter()
        .max_by_key(|(_, o)| o.curve.last().map_or(0, |p| p.beads))
    {
        strip.extend(best.final_frames.iter().map(|f| frame(f)));
    }
    let curve = LinePlot {
        title: "Fig. 5.6 analogue: beads poured by the noise-free controller".into(),
        x_label: "PILQR iteration".into(),
        y_label: format!(
            "beads in the recipient (of {})",
            results.first().map_or(0, |r| r.1.beads_total)
        ),
        series: results
            .iter()
            .map(|(name, o)| Series {
                name: name.clone(),
                x: o.curve.iter().map(|p| p.iteration as f64).collect(),
                mean: o.curve.iter().map(|p| p.beads as f64).collect(),
                std: None,
            })
            .collect(),
        log_x: false,
    };
    let mut md = format!(
        "# Fig. 5.6 analogue: pouring from one video with the TCN reward (budget {budget:?})\n\n\
         Command: `closedloop experiment fig5.6-pouring --budget {}` (seed {seed}, {threads} threads, {:.0} s).\n\n\
         The demonstration (a held-out-palette hand pour seen by the moving camera) put {demo_beads} of 35 beads into the recipient. \
         {} \
         The TCN rewards' batch norm: `{}` (closedloop_tcn::domain). \
         PILQR: {} iterations of {} rollouts from a controller holding the source still \
         (exploration std {:?} on the x, y, z, roll servo targets).\n\n\
         | reward | beads, initial | beads, final | best | iteration of best |\n|---|---|---|---|---|\n",
        format!("{budget:?}").to_lowercase() + &options.command_line(),
        started.elapsed().as_secs_f64(),
        learned.provenance,
        config.normalisation.label(),
        config.iterations,
        config.samples,
        config.init_std
    );
    for (name, o) in &results {
        let best = o.curve.iter().max_by_key(|p| p.beads);
        let _ = writeln!(
            md,
            "| {name} | {} | {} | {} | {} |",
            o.curve.first().map_or(0, |p| p.beads),
            o.curve.last().map_or(0, |p| p.beads),
            best.map_or(0, |p| p.beads),
            best.map_or(0, |p| p.iteration)
        );
    }
    md.push_str(&check_table(&checks));
    md.push_str("\n![beads per iteration](fig5_6.png)\n\nTop: the demonstration, every 10th frame; bottom: the final noise-free rollout of the reward with the most beads.\n\n![frames](frames.png)\n");
    let json = serde_json::json!({
        "budget": budget, "seed": seed, "demo_beads": demo_beads, "imitation": config,
        "tcn_training": learned.sources,
        "results": results.iter().map(|(n, o)| serde_json::json!({"method": n, "curve": o.curve, "wall_s": o.wall_s})).collect::<Vec<_>>(),
        "reward_checks": checks.iter().map(|(n, c)| serde_json::json!({"method": n, "check": c})).collect::<Vec<_>>(),
        "wall_s": started.elapsed().as_secs_f64(),
    });
    let plots: Vec<(String, Figure)> = vec![
        ("fig5_6.png".into(), curve.into()),
        (
            "frames.png".into(),
            FrameGrid {
                frames: strip,
                columns,
                scale: 2,
            }
            .into(),
        ),
    ];
    Ok(Report {
        markdown: md,
        json,
        plots,
    })
}

/// The reward check as a Markdown section: mean total reward per script and the
/// pour-rank accuracy, per reward.
fn check_table(checks: &[(String, RewardCheck)]) -> String {
    let mut md = String::from(
        "\n**Reward check, before learning** (`closedloop_tcn::reward_check`). On the \
         imitation's instance and camera, the robot plays scripted paths: pours, spills, tips, moves, and holding still. \
         The table gives each script's mean total reward against the demonstration and the pour-rank accuracy. \
         That accuracy is the share of (pour, non-pour) pairs in which the pour is rewarded higher: \
         1 for a reward that prefers pouring, ½ for one blind to it.\n\n| reward |",
    );
    for s in Script::ALL {
        let _ = write!(md, " {} |", s.label());
    }
    md.push_str(" pour-rank accuracy |\n|---|");
    md.push_str(&"---|".repeat(Script::ALL.len() + 1));
    md.push('\n');
    for (name, c) in checks {
        let _ = write!(md, "| {name} |");
        for s in Script::ALL {
            let _ = write!(md, " {} |", significant(c.mean_reward(s)));
        }
        let _ = writeln!(md, " {:.2} |", c.pour_rank_accuracy);
    }
    if let Some((_, c)) = checks.first() {
        let beads: Vec<String> = Script::ALL
            .iter()
            .map(|s| {
                let b: Vec<usize> = c
                    .rollouts
                    .iter()
                    .filter(|r| r.script == *s)
                    .map(|r| r.beads)
                    .collect();
                format!("{} {:?}", s.label(), b)
            })
            .collect();
        let _ = writeln!(md, "\nBeads the scripts transferred: {}.", beads.join(", "));
    }
    md
}

/// `v` to four significant digits (TCN rewards of near-constant embeddings sit within
/// 1e-3 of each other; pixel rewards are hundreds).
fn significant(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let decimals = (3 - v.abs().log10().floor() as i32).max(0) as usize;
    format!("{v:.decimals$}")
}
