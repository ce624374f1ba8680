//! `closedloop visuomotor demos|pose-data|gps|eval`: the stages of visuomotor PI-GPS
//! (thesis Sec. 2.4–2.5) over `closedloop-visuomotor`. The trunk is pre-trained in between
//! with `closedloop train pose --dataset <pose-data> --label observation.pose`.

use crate::Global;
use anyhow::{Result, bail};
use clap::{Args, Subcommand};
use closedloop_repro::{Budget, visuomotor_budget};
use closedloop_sim::{MujocoEnv, Scene};
use closedloop_visuomotor::demos;
use closedloop_visuomotor::{placement, pose_data};
use std::path::PathBuf;

/// `visuomotor` subcommands.
#[derive(Subcommand, Debug)]
pub enum VisuomotorCmd {
    /// Scripted full-state demonstrations on random instances → LeRobot dataset.
    Demos(DemosArgs),
    /// Pose-labelled camera images (random object poses + practice) → LeRobot dataset.
    PoseData(PoseDataArgs),
    /// PI-GPS with the visuomotor policy (resumable run folder).
    Gps(super::visuomotor_gps::GpsArgs),
    /// Test a run's global policy on random instances.
    Eval(super::visuomotor_gps::EvalArgs),
}

/// Arguments of `visuomotor demos`.
#[derive(Args, Debug)]
pub struct DemosArgs {
    /// Scene (`arm7_door_v1`, `arm7_pickplace_v1`).
    #[arg(long)]
    pub scene: String,
    /// Dataset folder to create.
    #[arg(long)]
    pub out: PathBuf,
    /// Successful demonstrations to record.
    #[arg(long, default_value_t = 5)]
    pub count: usize,
    /// Instances to try at most (failed demonstrations are skipped); with `--placement
    /// spread` also the candidates the spread poses are chosen from.
    #[arg(long, default_value_t = 50)]
    pub max_attempts: usize,
    /// Where the demonstrated instances lie: `spread` over the training area (the first
    /// nearest its middle, each next farthest from those chosen, as a person would place
    /// the object) or `random` draws.
    #[arg(long, default_value = "spread")]
    pub placement: String,
    /// Replace an existing dataset.
    #[arg(long)]
    pub overwrite: bool,
}

/// Arguments of `visuomotor pose-data`.
#[derive(Args, Debug)]
pub struct PoseDataArgs {
    /// Scene.
    #[arg(long)]
    pub scene: String,
    /// Dataset folder to create.
    #[arg(long)]
    pub out: PathBuf,
    /// tiny (≈40 frames), small (≈800), full (≈3800: 1800 random-pose + 2000 practice).
    #[arg(long, default_value = "small")]
    pub budget: Budget,
    /// Image size WIDTHxHEIGHT.
    #[arg(long, default_value = "80x64", value_parser = super::render::parse_size)]
    pub size: (usize, usize),
    /// Camera.
    #[arg(long, default_value = "shoulder")]
    pub camera: String,
    /// Replace an existing dataset.
    #[arg(long)]
    pub overwrite: bool,
}

/// Runs a `visuomotor` subcommand.
pub fn run(g: Global, c: VisuomotorCmd) -> Result<()> {
    match c {
        VisuomotorCmd::Demos(a) => record_demos(g, a),
        VisuomotorCmd::PoseData(a) => pose(g, a),
        VisuomotorCmd::Gps(a) => super::visuomotor_gps::gps(g, a),
        VisuomotorCmd::Eval(a) => super::visuomotor_gps::eval(g, a),
    }
}

fn record_demos(g: Global, a: DemosArgs) -> Result<()> {
    if a.count == 0 {
        bail!("--count must be at least 1");
    }
    let scene = Scene::load(&a.scene)?;
    let env = MujocoEnv::new(&scene, &[])?;
    let (list, tried) = match a.placement.as_str() {
        "spread" => placement::record_spread(&scene, a.count, a.max_attempts, g.seed)?,
        "random" => demos::record(&scene, a.count, a.max_attempts, g.seed)?,
        o => bail!("--placement must be spread or random, not '{o}'"),
    };
    let dir = demos::write(&list, &env, &a.out, a.overwrite)?;
    if !g.quiet {
        println!(
            "{} demonstrations ({} instances tried, scripted full-state demonstrator); seeds {:?}; wrote {}",
            list.len(),
            tried,
            list.iter().map(|d| d.seed).collect::<Vec<_>>(),
            dir.display()
        );
    }
    Ok(())
}

fn pose(g: Global, a: PoseDataArgs) -> Result<()> {
    let scene = Scene::load(&a.scene)?;
    let cfg = visuomotor_budget::pose_config(a.budget, a.size, &a.camera, g.seed);
    let total = (cfg.random_episodes + cfg.practice_episodes) as u64;
    let pb = crate::progress::bar(total, "episodes", g.quiet);
    let frames = pose_data::render(&scene, &cfg, |done, _| pb.set_position(done as u64))?;
    pb.finish_and_clear();
    let dir = pose_data::write(&frames, &cfg, &a.out, a.overwrite)?;
    if !g.quiet {
        let practice = frames.frames.iter().filter(|f| f.practice).count();
        println!(
            "{} frames ({} random-pose, {} practice) of {}x{} from '{}', labels {:?}; wrote {}",
            frames.frames.len(),
            frames.frames.len() - practice,
            practice,
            cfg.width,
            cfg.height,
            cfg.camera,
            frames.label_names,
            dir.display()
        );
    }
    Ok(())
}
