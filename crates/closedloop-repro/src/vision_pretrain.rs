//! The vision stage of the Fig. 2.7 reproduction (thesis Sec. 2.4.4): pose-labelled frames
//! (random object poses + practice rollouts), SGD-with-momentum pose pre-training of the
//! conv trunk with an episode-wise held-out split, and the frozen trunk it yields.

use crate::frames::Frame;
use crate::visuomotor_budget::{pose_config, pose_epochs};
use crate::{Budget, ReproError};
use closedloop_nets::{Backend, VisuomotorConfig};
use closedloop_rl::supervised::{PoseTrainConfig, PoseTrainer};
use closedloop_sim::Scene;
use closedloop_visuomotor::trunk::chw;
use closedloop_visuomotor::{FrozenTrunk, pose_data};
use serde::Serialize;

/// Image size of the CPU-sized network (the small preset: 80×64, three stages).
pub const IMAGE: (usize, usize) = (80, 64);

/// What pre-training did.
#[derive(Debug, Clone, Serialize)]
pub struct Pretrained {
    /// Frames rendered (random-pose, practice).
    pub frames: (usize, usize),
    /// Training / held-out frames.
    pub split: (usize, usize),
    /// Held-out mean error per 3-D point (cm) after each epoch.
    pub heldout_cm: Vec<f64>,
    /// Held-out error per point before training (cm).
    pub untrained_cm: f64,
    /// Wall time (s) of rendering and of training.
    pub wall_s: (f64, f64),
    /// Example frames (not serialised).
    #[serde(skip)]
    pub examples: Vec<Frame>,
}

/// Renders the pose data for `scene`, pre-trains the trunk, and returns it (with a policy
/// head for `state_dim` inputs and `action_dim` torques) and what happened.
pub fn pretrain(
    scene: &Scene,
    budget: Budget,
    state_dim: usize,
    action_dim: usize,
    seed: u64,
    progress: &dyn Fn(&str),
) -> Result<(FrozenTrunk, Pretrained), ReproError> {
    let (w, h) = IMAGE;
    let cfg = pose_config(budget, IMAGE, "shoulder", seed);
    let t0 = std::time::Instant::now();
    let data = pose_data::render(scene, &cfg, |_, _| {})?;
    let render_s = t0.elapsed().as_secs_f64();
    let episodes = data
        .frames
        .iter()
        .map(|f| f.episode)
        .max()
        .map_or(0, |e| e + 1);
    let held_from = episodes - (episodes / 5).max(1);
    let (mut xs, mut ys, mut xt, mut yt) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for f in &data.frames {
        let img = chw(&f.rgb, h, w);
        if f.episode >= held_from {
            xt.push(img);
            yt.push(f.label.clone());
        } else {
            xs.push(img);
            ys.push(f.label.clone());
        }
    }
    let practice = data.frames.iter().filter(|f| f.practice).count();
    let examples = data
        .frames
        .iter()
        .step_by((data.frames.len() / 6).max(1))
        .take(6)
        .map(|f| Frame {
            width: w,
            height: h,
            rgb: f.rgb.clone(),
        })
        .collect();
    let net = VisuomotorConfig::small().with_pose_dim(data.label_names.len());
    let mut trainer = PoseTrainer::new(
        &net,
        PoseTrainConfig {
            seed,
            ..PoseTrainConfig::default()
        },
        Backend::Flex,
    )?;
    let untrained_cm = 100.0 * trainer.evaluate(&xt, &yt)?.mean_point_error_m;
    let epochs = pose_epochs(budget);
    let t1 = std::time::Instant::now();
    let mut heldout_cm = Vec::with_capacity(epochs);
    for e in 0..epochs {
        trainer.epoch(&xs, &ys, e)?;
        let err = 100.0 * trainer.evaluate(&xt, &yt)?.mean_point_error_m;
        progress(&format!(
            "pose pre-training epoch {}/{epochs}: held-out {err:.2} cm per point",
            e + 1
        ));
        heldout_cm.push(err);
    }
    let trunk_cfg = net.with_state_dim(state_dim).with_action_dim(action_dim);
    let trunk = FrozenTrunk::from_tensors(&trunk_cfg, &trainer.named_tensors()?)?;
    Ok((
        trunk,
        Pretrained {
            frames: (data.frames.len() - practice, practice),
            split: (xs.len(), xt.len()),
            heldout_cm,
            untrained_cm,
            wall_s: (render_s, t1.elapsed().as_secs_f64()),
            examples,
        },
    ))
}
