//! `closedloop`: the command-line program. Each subcommand maps its arguments to a library
//! call (closedloop-sim, closedloop-data) and prints the result; no algorithm lives here.

mod cmd;
mod progress;

use clap::{Parser, Subcommand};

/// Robot learning with closed-loop skills: MuJoCo scenes, cameras, datasets, checkpoints,
/// trajectory-centric RL.
#[derive(Parser, Debug)]
#[command(name = "closedloop", version, about, long_about = None)]
struct Cli {
    /// Seed of every random draw of the command.
    #[arg(long, global = true, default_value_t = 0)]
    seed: u64,
    /// No progress bars or summaries (errors are still printed).
    #[arg(long, short, global = true)]
    quiet: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Render camera frames of a scene to PNG (one frame) or GIF (several).
    Render(cmd::render::RenderArgs),
    /// Record, inspect and validate LeRobot v3.0 datasets.
    #[command(subcommand)]
    Dataset(cmd::dataset::DatasetCmd),
    /// Inspect safetensors checkpoints.
    #[command(subcommand)]
    Checkpoint(cmd::checkpoint::CheckpointCmd),
    /// Throughput benchmarks against Python `mujoco` in the same invocation.
    #[command(subcommand)]
    Bench(cmd::bench::BenchCmd),
    /// Train policies (trajectory-centric RL).
    #[command(subcommand)]
    Train(cmd::train::TrainCmd),
    /// Reproduce a thesis experiment (`experiment list` names them).
    Experiment(cmd::experiment::ExperimentArgs),
    /// Roll skill experts out into one shuffled, unlabelled demonstration dataset (ch. 6).
    Demos(cmd::imitation::DemosArgs),
    /// Evaluate a trained checkpoint without exploration noise.
    Eval(cmd::eval::EvalArgs),
    /// A trained policy's actions for given observations (`policy act`).
    #[command(subcommand)]
    Policy(cmd::policy::PolicyCmd),
    /// SimOpt (thesis ch. 7): learn the simulation-parameter distribution from a held-out
    /// reality while training a policy on it.
    Simopt(cmd::simopt::SimOptArgs),
    /// Sim-to-real gap diagnosis against a recorded dataset, and patched scenes.
    #[command(subcommand)]
    Gap(cmd::gap::GapCmd),
    /// Plain domain randomisation: PPO on a fixed parameter distribution.
    Randomize(cmd::randomize::RandomizeArgs),
    /// The versioned scenes in scenes/.
    #[command(subcommand)]
    Scenes(cmd::scenes::ScenesCmd),
    /// Tactile regrasping (ch. 4): grasp trials, ST-HMP, stability predictor, regrasp
    /// policies.
    #[command(subcommand)]
    Tactile(cmd::tactile::TactileCmd),
    /// Visuomotor PI-GPS (ch. 2): demonstrations, pose data, training, evaluation.
    #[command(subcommand)]
    Visuomotor(cmd::visuomotor::VisuomotorCmd),
}

/// Options every subcommand sees.
#[derive(Debug, Clone, Copy)]
pub struct Global {
    /// `--seed`
    pub seed: u64,
    /// `--quiet`
    pub quiet: bool,
}

fn main() {
    let cli = Cli::parse();
    tracing_subscriber::fmt()
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_env("CLOSEDLOOP_LOG")
                .unwrap_or_else(|_| "warn".into()),
        )
        .with_writer(std::io::stderr)
        .init();
    let g = Global {
        seed: cli.seed,
        quiet: cli.quiet,
    };
    let result = match cli.command {
        Command::Render(a) => cmd::render::run(g, a),
        Command::Dataset(c) => cmd::dataset::run(g, c),
        Command::Checkpoint(c) => cmd::checkpoint::run(g, c),
        Command::Bench(c) => cmd::bench::run(g, c),
        Command::Scenes(c) => cmd::scenes::run(g, c),
        Command::Train(c) => cmd::train::run(g, c),
        Command::Eval(a) => cmd::eval::run(g, a),
        Command::Policy(c) => cmd::policy::run(g, c),
        Command::Demos(a) => cmd::imitation::demos(g, a),
        Command::Experiment(a) => cmd::experiment::run(g, a),
        Command::Simopt(a) => cmd::simopt::run(g, a),
        Command::Randomize(a) => cmd::randomize::run(g, a),
        Command::Gap(c) => cmd::gap::run(g, c),
        Command::Tactile(c) => cmd::tactile::run(g, c),
        Command::Visuomotor(c) => cmd::visuomotor::run(g, c),
    };
    if let Err(e) = result {
        let msg = format!("{e:#}").replace('\n', " ");
        eprintln!("error: {msg}");
        std::process::exit(1);
    }
}
