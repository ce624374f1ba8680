//! What `simopt` and `randomize` read and write besides checkpoints: parameter-space
//! presets or JSON files, `name=weight` observation lists, and the SimOpt run folder's
//! records and plots (atomic writes throughout).

use anyhow::{Context, Result, bail};
use closedloop_core::EnvSpec;
use closedloop_data::atomic::write_file;
use closedloop_repro::plot::{LinePlot, Series};
use closedloop_rl::PpoConfig;
use closedloop_sim2real::presets::{
    drawer_cabinet_x, drawer_observed, drawer_robot_and_cabinet, swing_peg_initial_std,
    swing_peg_observed, swing_peg_robot_and_rope,
};
use closedloop_sim2real::{IterationRecord, ParamDistribution, ParamSpace, ParamSpec};
use std::io::Write;
use std::path::{Path, PathBuf};

/// A named parameter space, and the standard deviations p_0 starts from when none are given.
struct Preset {
    name: &'static str,
    specs: fn() -> Vec<ParamSpec>,
    std: fn() -> Vec<f64>,
}

fn std_0_02() -> Vec<f64> {
    vec![0.02]
}

/// `cabinet-x`, `robot-and-cabinet` (drawer_v1) and `robot-and-rope` (swing_peg_v1, with its
/// own Table A.2-like stds; the others start from 0.02 for every parameter).
const PRESETS: [Preset; 3] = [
    Preset {
        name: "cabinet-x",
        specs: drawer_cabinet_x,
        std: std_0_02,
    },
    Preset {
        name: "robot-and-cabinet",
        specs: drawer_robot_and_cabinet,
        std: std_0_02,
    },
    Preset {
        name: "robot-and-rope",
        specs: swing_peg_robot_and_rope,
        std: swing_peg_initial_std,
    },
];

/// A preset name (see [`PRESETS`]) or a JSON file of parameter specs.
pub fn load_params(spec: &str) -> Result<Vec<ParamSpec>> {
    if let Some(p) = PRESETS.iter().find(|p| p.name == spec) {
        return Ok((p.specs)());
    }
    let text = std::fs::read_to_string(spec).with_context(|| {
        let names: Vec<&str> = PRESETS.iter().map(|p| p.name).collect();
        format!(
            "--params {spec}: not a preset ({}) nor a readable file",
            names.join(", ")
        )
    })?;
    serde_json::from_str(&text).with_context(|| format!("{spec}: a JSON list of parameter specs"))
}

/// The standard deviations a parameter preset starts from when none are given (0.02 for a
/// parameter file).
pub fn default_std(params: &str) -> Vec<f64> {
    PRESETS
        .iter()
        .find(|p| p.name == params)
        .map_or_else(std_0_02, |p| (p.std)())
}

/// N(mean, diag(std²)) over `space`: `mean` defaults to the scene's nominal values and must
/// lie in the valid ranges; one `std` value applies to every parameter. `flags` names the
/// two options in errors (`("--mean", "--std")`).
pub fn initial_distribution(
    space: &ParamSpace,
    mean: Option<&[f64]>,
    std: &[f64],
    flags: (&str, &str),
) -> Result<ParamDistribution> {
    let mean = mean.map_or_else(|| space.nominal(), <[f64]>::to_vec);
    space.check(&mean).with_context(|| flags.0.to_string())?;
    let std = match std {
        [one] => vec![*one; space.dim()],
        all => all.to_vec(),
    };
    ParamDistribution::diagonal(&mean, &std).with_context(|| format!("{}/{}", flags.0, flags.1))
}

/// The thesis' PPO settings for `task` (Table A.4 for swing_peg_v1, Table A.3 otherwise)
/// with `agents` agents, `steps` steps per agent (default: one episode of `spec`) and `seed`.
pub fn ppo_config(
    task: &str,
    spec: &EnvSpec,
    agents: usize,
    steps: Option<usize>,
    seed: u64,
) -> PpoConfig {
    let base = if task == "swing_peg_v1" {
        PpoConfig::peg()
    } else {
        PpoConfig::drawer()
    };
    PpoConfig {
        agents,
        steps_per_agent: steps.unwrap_or(spec.max_episode_steps),
        seed,
        ..base
    }
}

/// `name=weight` items, or the task's default observed set.
pub fn parse_observed(
    items: Option<&[String]>,
    task: &str,
    hide_handle_x: bool,
) -> Result<Vec<(String, f64)>> {
    let Some(items) = items else {
        return match task {
            "drawer_v1" => Ok(drawer_observed(!hide_handle_x)),
            "swing_peg_v1" => Ok(swing_peg_observed()),
            _ => bail!("--observe is needed for task {task} (no default observed set)"),
        };
    };
    items
        .iter()
        .map(|it| {
            let (n, w) = it.split_once('=').unwrap_or((it, "1"));
            let w: f64 = w
                .parse()
                .with_context(|| format!("--observe {it}: weight is not a number"))?;
            Ok((n.to_string(), w))
        })
        .collect()
}

/// The SimOpt run folder's writer.
pub struct Outputs {
    root: PathBuf,
    names: Vec<String>,
    jsonl: std::fs::File,
    /// Per update: (update index over the run, mean, std) of every parameter.
    trace: Vec<(f64, Vec<f64>, Vec<f64>)>,
    costs: Vec<(f64, f64)>,
}

impl Outputs {
    /// Opens `iterations.jsonl` in `root`.
    pub fn new(root: &Path, space: &ParamSpace) -> Result<Self> {
        Ok(Self {
            root: root.to_path_buf(),
            names: space.names(),
            jsonl: std::fs::File::create(root.join("iterations.jsonl"))?,
            trace: Vec::new(),
            costs: Vec::new(),
        })
    }

    /// `name = mean ± std` for every parameter.
    pub fn describe(&self, d: &ParamDistribution) -> String {
        let s: Vec<String> = self
            .names
            .iter()
            .zip(d.mean.iter().zip(d.std()))
            .map(|(n, (m, s))| format!("{n} = {m:.4} ± {s:.4}"))
            .collect();
        s.join(", ")
    }

    /// Writes a JSON file atomically.
    pub fn write_json(&self, name: &str, v: &impl serde::Serialize) -> Result<()> {
        Ok(write_file(
            &self.root.join(name),
            serde_json::to_string_pretty(v)?.as_bytes(),
        )?)
    }

    /// `iterations.jsonl`'s complete records of a killed run (a torn last line is cut off),
    /// reopened for appending, with the plots' traces replayed from them.
    pub fn resume(root: &Path, space: &ParamSpace) -> Result<(Self, Vec<IterationRecord>)> {
        let path = root.join("iterations.jsonl");
        let text = std::fs::read_to_string(&path).unwrap_or_default();
        let mut records: Vec<IterationRecord> = Vec::new();
        for line in text.lines() {
            match serde_json::from_str::<IterationRecord>(line) {
                Ok(r) if r.iteration == records.len() => records.push(r),
                _ => break,
            }
        }
        super::history::truncate(&path, records.len())?;
        let mut out = Self {
            root: root.to_path_buf(),
            names: space.names(),
            jsonl: std::fs::OpenOptions::new().append(true).open(&path)?,
            trace: Vec::new(),
            costs: Vec::new(),
        };
        for r in &records {
            out.trace_updates(r);
        }
        Ok((out, records))
    }

    /// Writes an iteration's distribution and episodes, then appends its record (last, so
    /// a record in `iterations.jsonl` means its files are complete).
    pub fn record(&mut self, r: &IterationRecord) -> Result<()> {
        let i = r.iteration;
        let next = r.updates.last().map_or(&r.trained_on, |u| &u.distribution);
        self.write_json(&format!("distribution-{i}.json"), next)?;
        self.write_json(&format!("real-{i}.json"), &r.real)?;
        self.write_json(&format!("sim-{i}.json"), &r.sim_at_mean)?;
        writeln!(self.jsonl, "{}", serde_json::to_string(r)?)?;
        self.jsonl.sync_data()?;
        self.trace_updates(r);
        Ok(())
    }

    fn trace_updates(&mut self, r: &IterationRecord) {
        if self.trace.is_empty() {
            self.trace
                .push((0.0, r.trained_on.mean.clone(), r.trained_on.std()));
        }
        for u in &r.updates {
            let k = self.trace.len() as f64;
            self.trace
                .push((k, u.distribution.mean.clone(), u.distribution.std()));
            self.costs.push((k, u.mean_cost));
        }
    }

    /// Writes `summary.json` and the plots.
    pub fn finish(&self, d: &ParamDistribution) -> Result<()> {
        self.write_json(
            "summary.json",
            &serde_json::json!({ "parameters": self.names, "final": d }),
        )?;
        let series = self
            .names
            .iter()
            .enumerate()
            .map(|(p, n)| Series {
                name: n.clone(),
                x: self.trace.iter().map(|t| t.0).collect(),
                mean: self.trace.iter().map(|t| t.1[p]).collect(),
                std: Some(self.trace.iter().map(|t| t.2[p]).collect()),
            })
            .collect();
        LinePlot {
            title: "SimOpt parameter distribution".into(),
            x_label: "REPS update".into(),
            y_label: "mean ± std".into(),
            series,
            log_x: false,
        }
        .render(&self.root.join("distribution.png"))?;
        LinePlot {
            title: "SimOpt discrepancy".into(),
            x_label: "REPS update".into(),
            y_label: "mean D over parameter samples".into(),
            series: vec![Series {
                name: "mean D".into(),
                x: self.costs.iter().map(|c| c.0).collect(),
                mean: self.costs.iter().map(|c| c.1).collect(),
                std: None,
            }],
            log_x: false,
        }
        .render(&self.root.join("discrepancy.png"))?;
        Ok(())
    }
}
