//! How the TCN reward normalises what it sees (the batch-norm statistics; see
//! closedloop-nets' `Tcn::adapt_batch_norm`). Training batches hold frames of one
//! sequence, so batch norm taught the TCN to see each video normalised by its own
//! statistics; at inference with the running averages of training it instead sees every
//! video through pooled statistics of all the randomised appearances, and loses up to 6
//! points of alignment (docs/results/tcn.md). [`RewardNorm`] picks one of three:
//!
//! - `running`: training's running averages (plain inference);
//! - `domain` (AdaBN, Li et al. 2016): the demonstration video gets the statistics of its
//!   own frames, the robot's camera those of one episode of the imitation's initial
//!   controller (holding still with its Gaussian exploration noise) — frames the learner
//!   has before learning, with no scripted pour among them; both then fixed;
//! - `frame`: every frame normalised by its own per-channel statistics over the image (an
//!   instance normalisation), for the video and the robot alike.
//!
//! With `domain` and `frame` the reward at a step depends on that step's frame only.
//! Pixel and random embedders have no statistics and are used unchanged.

use crate::TcnError;
use crate::imitate::ImitationConfig;
use crate::model::{Embedder, rgb_tensor};
use closedloop_core::Env;
use closedloop_core::seed::{rng_from_seed, standard_normal};
use closedloop_sim::{CameraSel, MujocoEnv, Scene, render_on_thread};
use closedloop_traj::Condition;
use serde::{Deserialize, Serialize};

/// The normalisation of the reward's embeddings (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RewardNorm {
    /// Training's running averages.
    Running,
    /// Fixed statistics per domain: the video's own, the robot camera's.
    Domain,
    /// Each frame's own statistics (instance normalisation).
    #[default]
    Frame,
}

impl RewardNorm {
    /// The name [`RewardNorm::parse`] reads.
    pub fn label(self) -> &'static str {
        match self {
            Self::Running => "running",
            Self::Domain => "domain",
            Self::Frame => "frame",
        }
    }

    /// Parses `running`, `domain` or `frame`.
    pub fn parse(name: &str) -> Result<Self, TcnError> {
        match name {
            "running" => Ok(Self::Running),
            "domain" => Ok(Self::Domain),
            "frame" => Ok(Self::Frame),
            other => Err(TcnError::Config(format!(
                "unknown reward normalisation {other:?}: expected running, domain or frame"
            ))),
        }
    }
}

impl Embedder {
    /// This embedder with batch-norm statistics of `frames` (RGB, `width × height`);
    /// pixels and random vectors come back as they are.
    pub fn adapted(&self, frames: &[&[u8]], width: usize, height: usize) -> Result<Self, TcnError> {
        Ok(match self {
            Embedder::Net(net, device) => {
                if frames.is_empty() {
                    return Err(TcnError::Config(
                        "batch-norm adaptation needs at least one frame".into(),
                    ));
                }
                let images = rgb_tensor(frames, height, width, device)?;
                Embedder::Net(Box::new(net.adapt_batch_norm(images)?), device.clone())
            }
            Embedder::Pixels(side) => Embedder::Pixels(*side),
            Embedder::Random(d, seed) => Embedder::Random(*d, *seed),
        })
    }

    /// This embedder normalising every frame by its own statistics (a TCN
    /// `with_instance_norm`); other embedders are unchanged.
    pub fn per_frame(self) -> Self {
        match self {
            Embedder::Net(net, device) => {
                Embedder::Net(Box::new(net.with_instance_norm(true)), device)
            }
            other => other,
        }
    }
}

/// The robot camera's frames over one episode of the imitation's initial controller: the
/// servo targets that hold the reset pose plus i.i.d. Gaussian noise of
/// `config.init_std`, on `config`'s instance, camera and image size, seeded by
/// `config.seed`. Reset frame first, then one per step.
pub fn exploration_frames(
    scene: &Scene,
    config: &ImitationConfig,
) -> Result<Vec<Vec<u8>>, TcnError> {
    let mut env = MujocoEnv::new(scene, &[])?;
    let camera = CameraSel::by_name(env.model(), &config.camera)?;
    let (w, h) = config.size;
    let x0 = Condition::from_seed(config.instance_seed)
        .reset(&mut env)
        .map_err(|e| TcnError::Config(e.to_string()))?;
    let mut rng = rng_from_seed(config.seed ^ 0x000A_DAB0);
    let mut frames = vec![render_on_thread(env.data_mut(), camera, w, h)?.rgb];
    for _ in 0..env.spec().max_episode_steps {
        let action: Vec<f64> = (0..4)
            .map(|j| x0[j] + config.init_std[j] * standard_normal(&mut rng))
            .collect();
        let step = env.step(&action)?;
        frames.push(render_on_thread(env.data_mut(), camera, w, h)?.rgb);
        if step.outcome.is_done() {
            break;
        }
    }
    Ok(frames)
}

/// The reward's two sides under `config.normalisation`: the demonstration's embedding
/// per step (of `video`, RGB frames at `config.size`) and the embedder of the robot's
/// camera.
pub fn reward_sides(
    embedder: Embedder,
    video: &[&[u8]],
    scene: &Scene,
    config: &ImitationConfig,
) -> Result<(Vec<Vec<f32>>, Embedder), TcnError> {
    let (w, h) = config.size;
    match config.normalisation {
        RewardNorm::Running => Ok((embedder.embed_rgb(video, w, h)?, embedder)),
        RewardNorm::Domain => {
            let target = embedder.adapted(video, w, h)?.embed_rgb(video, w, h)?;
            let frames = exploration_frames(scene, config)?;
            let refs: Vec<&[u8]> = frames.iter().map(Vec::as_slice).collect();
            Ok((target, embedder.adapted(&refs, w, h)?))
        }
        RewardNorm::Frame => {
            let embedder = embedder.per_frame();
            Ok((embedder.embed_rgb(video, w, h)?, embedder))
        }
    }
}
