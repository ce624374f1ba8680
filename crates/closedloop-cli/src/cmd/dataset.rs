//! `closedloop dataset record|info|validate`: LeRobot v3.0 datasets from scripted or random
//! rollouts, their summary, and a full validation.

use crate::Global;
use anyhow::{Context, Result};
use clap::{Args, Subcommand};
use closedloop_core::{Env, SeedSeq, rng_from_seed};
use closedloop_data::lerobot::{
    Dataset, DatasetWriter, Dtype, Feature, FeatureValue, ValidationReport,
};
use closedloop_sim::render::CameraSel;
use closedloop_sim::{MujocoEnv, OffscreenCamera, Override, Scene};
use std::collections::BTreeMap;
use std::path::PathBuf;

/// Dataset subcommands.
#[derive(Subcommand, Debug)]
pub enum DatasetCmd {
    /// Record episodes of a controller in a scene into a new dataset.
    Record(RecordArgs),
    /// Print a dataset's summary (features with their MJCF names, episodes, tasks).
    Info {
        /// Dataset root.
        dir: PathBuf,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Check a dataset's files, schema and content; exit code 1 on the first problem.
    Validate {
        /// Dataset root.
        dir: PathBuf,
    },
    /// Render multi-view pouring sequences for TCN training (train/val/test datasets).
    Multiview(super::tcn::MultiviewArgs),
}

/// Arguments of `dataset record`.
#[derive(Args, Debug)]
pub struct RecordArgs {
    /// Scene name or MJCF path.
    #[arg(long)]
    pub scene: String,
    /// Number of episodes.
    #[arg(long, default_value_t = 5)]
    pub episodes: usize,
    /// Controller: the task's scripted (privileged, full-state) controller or uniform random controls.
    #[arg(long, value_enum, default_value_t = RecordPolicy::Scripted)]
    pub policy: RecordPolicy,
    /// Also record camera images (observation.images.<camera>).
    #[arg(long)]
    pub camera: Option<String>,
    /// Image size WIDTHxHEIGHT.
    #[arg(long, default_value = "64x64", value_parser = super::render::parse_size)]
    pub size: (usize, usize),
    /// Parameter overrides, e.g. joint.damping:joint0=0.5 (repeatable).
    #[arg(long = "override", value_name = "PARAM:OBJECT=VALUE")]
    pub overrides: Vec<Override>,
    /// Replace an existing dataset at --out.
    #[arg(long)]
    pub overwrite: bool,
    /// Dataset root to create.
    #[arg(long)]
    pub out: PathBuf,
}

/// Controllers `dataset record` can run.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum RecordPolicy {
    /// The task's scripted controller.
    Scripted,
    /// Uniform random controls within the action space (±1 where unbounded).
    Random,
}

/// Runs a dataset subcommand.
pub fn run(g: Global, c: DatasetCmd) -> Result<()> {
    match c {
        DatasetCmd::Record(a) => record(g, a),
        DatasetCmd::Multiview(a) => super::tcn::multiview(g, a),
        DatasetCmd::Info { dir, json } => {
            let ds = Dataset::open(&dir)?;
            let report = ValidationReport::of(&ds);
            if json {
                println!("{}", serde_json::to_string_pretty(&report)?);
            } else {
                print_summary(&report);
            }
            Ok(())
        }
        DatasetCmd::Validate { dir } => {
            let ds = Dataset::open(&dir)?;
            if !g.quiet {
                println!(
                    "valid LeRobot {} dataset: {} episodes, {} frames at {} fps, {} features",
                    ds.info.codebase_version,
                    ds.episodes.len(),
                    ds.num_frames(),
                    ds.info.fps,
                    ds.info.features.len()
                );
            }
            Ok(())
        }
    }
}

fn record(g: Global, a: RecordArgs) -> Result<()> {
    if a.episodes == 0 {
        anyhow::bail!("--episodes must be at least 1");
    }
    let scene = Scene::load(&a.scene)?;
    let mut env = MujocoEnv::new(&scene, &a.overrides)?;
    let spec = env.spec().clone();
    let fps = (1.0 / spec.dt_s).round();
    if !(fps.is_finite() && fps >= 1.0 && fps <= f64::from(u32::MAX))
        || (fps * spec.dt_s - 1.0).abs() > 1e-9
    {
        anyhow::bail!(
            "control period {} s is not 1/integer; LeRobot needs an integer fps",
            spec.dt_s
        );
    }
    let mut camera = match &a.camera {
        Some(name) => {
            let sel = CameraSel::by_name(env.model(), name)?;
            Some((
                name.clone(),
                sel,
                OffscreenCamera::new(env.model(), a.size.0, a.size.1, false)?,
            ))
        }
        None => None,
    };
    let mut features = BTreeMap::new();
    features.insert(
        "observation.state".to_string(),
        Feature::vector(spec.observation.names.clone()),
    );
    features.insert(
        "action".to_string(),
        Feature::vector(spec.action.names.clone()),
    );
    features.insert("next.reward".to_string(), Feature::scalar(Dtype::Float32));
    features.insert("next.success".to_string(), Feature::scalar(Dtype::Bool));
    let image_key = camera
        .as_ref()
        .map(|(n, _, _)| format!("observation.images.{n}"));
    if let Some(k) = &image_key {
        features.insert(k.clone(), Feature::image(a.size.1, a.size.0));
    }
    let mut writer = DatasetWriter::create(
        &a.out,
        fps as u32,
        Some(scene.name.clone()),
        features,
        a.overwrite,
    )?;
    let task = format!(
        "{}: {} controller",
        scene.name,
        match a.policy {
            RecordPolicy::Scripted => "scripted",
            RecordPolicy::Random => "random",
        }
    );
    let seeds = SeedSeq::new(g.seed);
    let mut rng = rng_from_seed(seeds.child(u64::MAX));
    let pb = crate::progress::bar(a.episodes as u64, "episodes", g.quiet);
    let (mut successes, mut total_reward) = (0usize, 0.0);
    for ep in 0..a.episodes {
        let mut obs = env.reset(seeds.child(ep as u64))?;
        let mut ep_reward = 0.0;
        loop {
            let mut action = match a.policy {
                RecordPolicy::Scripted => env.scripted_action(),
                RecordPolicy::Random => spec.action.sample(&mut rng),
            };
            spec.action.clip(&mut action);
            let image = match &mut camera {
                Some((_, sel, cam)) => Some(cam.render(env.data_mut(), *sel)?),
                None => None,
            };
            let step = env.step(&action).with_context(|| format!("episode {ep}"))?;
            let reward = [step.reward];
            let success = [step.info.success];
            let mut values = vec![
                ("observation.state", FeatureValue::Floats(&obs)),
                ("action", FeatureValue::Floats(&action)),
                ("next.reward", FeatureValue::Floats(&reward)),
                ("next.success", FeatureValue::Bools(&success)),
            ];
            if let (Some(k), Some(img)) = (&image_key, &image) {
                values.push((
                    k.as_str(),
                    FeatureValue::Rgb {
                        width: img.width,
                        height: img.height,
                        data: &img.rgb,
                    },
                ));
            }
            writer.add_frame(&values, &task)?;
            ep_reward += step.reward;
            obs = step.obs;
            if step.outcome.is_done() {
                successes += usize::from(step.info.success);
                break;
            }
        }
        writer.end_episode()?;
        total_reward += ep_reward;
        pb.inc(1);
    }
    pb.finish_and_clear();
    let root = writer.finish()?;
    if !g.quiet {
        let report = ValidationReport::of(&Dataset::open(&root)?);
        print_summary(&report);
        println!(
            "controller: {} — success {successes}/{}, mean return {:.3}",
            task,
            a.episodes,
            total_reward / a.episodes as f64
        );
    }
    Ok(())
}

fn print_summary(r: &ValidationReport) {
    println!(
        "dataset {} (LeRobot {}, robot {})",
        r.root,
        r.codebase_version,
        r.robot_type.as_deref().unwrap_or("-")
    );
    println!(
        "  {} episodes, {} frames, {} fps, lengths {:?}",
        r.episodes, r.frames, r.fps, r.episode_lengths
    );
    println!("  tasks: {}", r.tasks.join(" | "));
    for (name, dtype, shape, names) in &r.features {
        let shown = if names.len() > 6 {
            format!("{} ... ({} names)", names[..6].join(", "), names.len())
        } else {
            names.join(", ")
        };
        println!("  {name:<28} {dtype:?} {shape:?} {shown}");
    }
}
