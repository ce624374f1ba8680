//! `closedloop train pose`: pose pre-training of the visuomotor trunk (thesis Sec. 2.4.4) on a
//! LeRobot dataset of camera images and pose labels (any float feature, or named dimensions
//! of one, in metres). The last `--holdout` share of episodes is held out; the run folder gets
//! `metrics.jsonl` (train loss and held-out error in cm per epoch), `final/` (kind
//! `visuomotor`) and `training.png`.

use crate::Global;
use anyhow::{Context, Result, bail};
use clap::Args;
use closedloop_data::lerobot::Dataset;
use closedloop_data::{Checkpoint, RunDir};
use closedloop_nets::{Backend, VisuomotorConfig};
use closedloop_repro::plot::{LinePlot, Series};
use closedloop_rl::supervised::{PoseTrainConfig, PoseTrainer};
use std::io::Write;
use std::path::PathBuf;

/// Arguments of `train pose`.
#[derive(Args, Debug)]
pub struct PoseArgs {
    /// LeRobot dataset folder.
    #[arg(long)]
    pub dataset: PathBuf,
    /// Image feature (default: the dataset's first image feature).
    #[arg(long)]
    pub image: Option<String>,
    /// Label feature.
    #[arg(long, default_value = "observation.state")]
    pub label: String,
    /// Dimensions of the label feature to regress, by name (default: all).
    #[arg(long, value_delimiter = ',')]
    pub label_names: Option<Vec<String>>,
    /// Epochs.
    #[arg(long, default_value_t = 10)]
    pub epochs: usize,
    /// Minibatch size.
    #[arg(long, default_value_t = 16)]
    pub batch: usize,
    /// SGD step size (momentum 0.9).
    #[arg(long, default_value_t = 0.01)]
    pub lr: f64,
    /// Expected image size WIDTHxHEIGHT (e.g. the size a visuomotor run will render);
    /// a dataset of other-sized images is refused.
    #[arg(long, value_parser = super::render::parse_size)]
    pub size: Option<(usize, usize)>,
    /// Share of episodes held out for the reported error.
    #[arg(long, default_value_t = 0.2)]
    pub holdout: f64,
    /// Run name (default: `pose-<dataset folder>`).
    #[arg(long)]
    pub run: Option<String>,
    /// Root folder of run folders.
    #[arg(long, default_value = "checkpoints")]
    pub checkpoints: PathBuf,
    /// Replace an existing run folder.
    #[arg(long)]
    pub overwrite: bool,
}

/// Decoded images `[3, H, W]` in [0, 1] and label rows, per frame.
type Frames = (Vec<Vec<f32>>, Vec<Vec<f64>>);

/// Frames, each frame's episode, the image size `(h, w)` and the label names.
type Loaded = (Frames, Vec<usize>, (usize, usize), Vec<String>);

fn load(a: &PoseArgs) -> Result<Loaded> {
    let ds = Dataset::open(&a.dataset)?;
    let image = match &a.image {
        Some(i) => i.clone(),
        None => ds
            .columns
            .iter()
            .find(|(_, c)| c.is_camera())
            .map(|(n, _)| n.clone())
            .with_context(|| format!("{} has no image or video feature", a.dataset.display()))?,
    };
    let Some(camera) = ds.columns.get(&image).filter(|c| c.is_camera()) else {
        bail!(
            "{}: '{image}' is not an image or video feature",
            a.dataset.display()
        );
    };
    let feature = ds
        .info
        .features
        .get(&a.label)
        .with_context(|| format!("{}: no feature '{}'", a.dataset.display(), a.label))?;
    let names = feature.names.clone().unwrap_or_default();
    let pick: Vec<usize> = match &a.label_names {
        None => (0..names.len().max(feature.shape.iter().product())).collect(),
        Some(want) => want
            .iter()
            .map(|w| {
                names.iter().position(|n| n == w).with_context(|| {
                    format!("'{}' has no dimension '{w}' (it has {names:?})", a.label)
                })
            })
            .collect::<Result<_>>()?,
    };
    let label_names: Vec<String> = pick
        .iter()
        .map(|&i| names.get(i).cloned().unwrap_or_default())
        .collect();
    let col = ds.column(&a.label).context("label column")?;
    let mut images = Vec::with_capacity(camera.len());
    let mut size = None;
    for i in 0..camera.len() {
        let img = camera
            .rgb_frame(i)
            .with_context(|| format!("frame {i}: decoding '{image}'"))?;
        let (w, h) = (img.width() as usize, img.height() as usize);
        if *size.get_or_insert((h, w)) != (h, w) {
            bail!("frame {i}: image is {w}x{h}, earlier frames differ");
        }
        if let Some((ew, eh)) = a.size
            && (ew, eh) != (w, h)
        {
            bail!(
                "{}: '{image}' images are {w}x{h}, --size asks for {ew}x{eh}",
                a.dataset.display()
            );
        }
        let mut chw = vec![0.0f32; 3 * h * w];
        for (k, p) in img.pixels().enumerate() {
            for c in 0..3 {
                chw[c * h * w + k] = f32::from(p[c]) / 255.0;
            }
        }
        images.push(chw);
    }
    let labels: Vec<Vec<f64>> = (0..images.len())
        .map(|i| {
            let row = col.float_row(i).context("label feature must be float")?;
            Ok(pick.iter().map(|&j| row[j]).collect())
        })
        .collect::<Result<_>>()?;
    let episode_of: Vec<usize> = ds
        .episodes
        .iter()
        .enumerate()
        .flat_map(|(e, _)| ds.episode_rows(e).unwrap_or(0..0).map(move |_| e))
        .collect();
    Ok((
        (images, labels),
        episode_of,
        size.context("the dataset has no frames")?,
        label_names,
    ))
}

/// Runs `train pose`.
pub fn run(g: Global, a: PoseArgs) -> Result<()> {
    let ((images, labels), episode_of, (h, w), label_names) = load(&a)?;
    let episodes = episode_of.iter().max().map_or(0, |m| m + 1);
    let held = ((episodes as f64) * a.holdout.clamp(0.0, 0.9)).ceil() as usize;
    if held == 0 || held >= episodes {
        bail!(
            "{episodes} episodes cannot be split with --holdout {}",
            a.holdout
        );
    }
    // Move each frame into its split (no copies of the decoded images).
    let (mut xs, mut ys, mut xt, mut yt) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for ((img, lab), e) in images.into_iter().zip(labels).zip(&episode_of) {
        if *e >= episodes - held {
            xt.push(img);
            yt.push(lab);
        } else {
            xs.push(img);
            ys.push(lab);
        }
    }
    let stages = (1..=5)
        .rev()
        .find(|&s| VisuomotorConfig::new(h, w, s).sizes().is_ok())
        .with_context(|| format!("{w}x{h} images are too small for the visuomotor net"))?;
    let net_cfg = VisuomotorConfig::new(h, w, stages).with_pose_dim(label_names.len());
    let cfg = PoseTrainConfig {
        learning_rate: a.lr,
        batch: a.batch,
        seed: g.seed,
        ..PoseTrainConfig::default()
    };
    let mut trainer = PoseTrainer::new(&net_cfg, cfg.clone(), Backend::Flex)?;
    let name = a.run.clone().unwrap_or_else(|| {
        format!(
            "pose-{}",
            a.dataset
                .file_name()
                .map_or("data".into(), |f| f.to_string_lossy().into_owned())
        )
    });
    let run = RunDir::new(&a.checkpoints, &name)?;
    run.check_replaceable(a.overwrite)?;
    run.recreate()?;
    let mut metrics = std::fs::File::create(run.path().join("metrics.jsonl"))?;
    let pb = crate::progress::bar(a.epochs as u64, "epochs", g.quiet);
    let (mut ep, mut err_cm) = (Vec::new(), Vec::new());
    let mut last = serde_json::Value::Null;
    for e in 0..a.epochs {
        let loss = trainer.epoch(&xs, &ys, e)?;
        let err = trainer.evaluate(&xt, &yt)?;
        last = serde_json::json!({
            "epoch": e, "train_loss": loss, "heldout_rmse_cm": 100.0 * err.rmse_m,
            "heldout_point_error_cm": 100.0 * err.mean_point_error_m,
        });
        writeln!(metrics, "{last}")?;
        ep.push(e as f64);
        err_cm.push(100.0 * err.mean_point_error_m);
        pb.set_message(format!("{:.2} cm", 100.0 * err.mean_point_error_m));
        pb.inc(1);
    }
    pb.finish_and_clear();
    let config = serde_json::json!({
        "kind": "visuomotor", "architecture": net_cfg, "train": cfg,
        "dataset": a.dataset.display().to_string(), "label": a.label, "label_names": label_names,
        "train_frames": xs.len(), "heldout_frames": xt.len(),
    });
    let dir = Checkpoint::save(
        &run.path().join("final"),
        &trainer.named_tensors()?,
        &config,
        &last,
    )?;
    LinePlot {
        title: "pose pre-training".into(),
        x_label: "epoch".into(),
        y_label: "held-out error per point (cm)".into(),
        series: vec![Series {
            name: "held-out".into(),
            x: ep,
            mean: err_cm,
            std: None,
        }],
        log_x: false,
    }
    .render(&run.path().join("training.png"))?;
    if !g.quiet {
        println!(
            "held-out pose error {:.2} cm per point ({} train / {} held-out frames); saved {}",
            last["heldout_point_error_cm"].as_f64().unwrap_or(f64::NAN),
            xs.len(),
            xt.len(),
            dir.display()
        );
    }
    Ok(())
}
