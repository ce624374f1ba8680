//! Vision pre-training data (thesis Sec. 2.4.4): camera images labelled with the 3-D
//! positions of three points rigidly attached to the object and three on the end-effector
//! (18 numbers, metres, world frame), from two sources —
//! - *random poses*: each episode draws a task instance (object pose) and then renders
//!   frames with the arm teleported to random configurations around its home pose;
//! - *practice*: the scripted demonstrator with Gaussian action noise, rendered every few
//!   steps (the thesis' images "from the robot practising the task").
//!
//! Episodes of the two kinds alternate, so a held-out split by episode holds both. Stored as
//! a LeRobot dataset with `observation.images.<camera>`, `observation.pose` (the label, with
//! the probe names of the points) and `observation.state`; `closedloop train pose` trains
//! the trunk on it.

use crate::VisuomotorError;
use closedloop_core::seed::{rng_from_seed, standard_normal};
use closedloop_core::{Env, SeedSeq};
use closedloop_data::{DatasetWriter, Feature, FeatureValue};
use closedloop_sim::{CameraSel, MujocoEnv, OffscreenCamera, Scene};
use rand::RngExt;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// What [`generate`] renders.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct PoseDataConfig {
    /// Random-pose episodes.
    pub random_episodes: usize,
    /// Frames per random-pose episode.
    pub frames_per_episode: usize,
    /// Uniform half-range of the arm joints around home (rad).
    pub arm_noise_rad: f64,
    /// Practice episodes.
    pub practice_episodes: usize,
    /// Record every n-th control step of a practice episode.
    pub practice_stride: usize,
    /// Standard deviation of the practice action noise (control units).
    pub action_noise: f64,
    /// Camera name.
    pub camera: String,
    /// Image width (px).
    pub width: usize,
    /// Image height (px).
    pub height: usize,
    /// Root seed.
    pub seed: u64,
}

impl Default for PoseDataConfig {
    fn default() -> Self {
        Self {
            random_episodes: 20,
            frames_per_episode: 10,
            arm_noise_rad: 0.4,
            practice_episodes: 10,
            practice_stride: 5,
            action_noise: 0.1,
            camera: "shoulder".into(),
            width: 80,
            height: 64,
            seed: 0,
        }
    }
}

/// One pose-labelled frame.
#[derive(Debug, Clone, PartialEq)]
pub struct PoseFrame {
    /// Episode index (random-pose and practice episodes alternate).
    pub episode: usize,
    /// Whether the frame comes from a practice rollout.
    pub practice: bool,
    /// Interleaved RGB bytes, height × width × 3.
    pub rgb: Vec<u8>,
    /// The 18-D label (object points, then end-effector points), metres.
    pub label: Vec<f64>,
    /// The task observation at the frame.
    pub state: Vec<f64>,
}

/// Pose-labelled frames of a scene, with the label names.
#[derive(Debug, Clone)]
pub struct PoseFrames {
    /// Scene (task) name.
    pub scene: String,
    /// Control rate of the task (frames of practice episodes are `practice_stride` apart).
    pub fps: u32,
    /// Probe names of the label's dimensions.
    pub label_names: Vec<String>,
    /// Observation names of `state`.
    pub state_names: Vec<String>,
    /// The frames.
    pub frames: Vec<PoseFrame>,
}

/// Renders the frames; `progress(done, total)` after each episode.
pub fn render(
    scene: &Scene,
    config: &PoseDataConfig,
    mut progress: impl FnMut(usize, usize),
) -> Result<PoseFrames, VisuomotorError> {
    let mut env = MujocoEnv::new(scene, &[])?;
    let spec = env.spec().clone();
    let labels = env.task().pose_label_names();
    if labels.is_empty() {
        return Err(VisuomotorError::Config(format!(
            "{} has no pose-label points",
            spec.name
        )));
    }
    let names = &spec.observation.names;
    let label_at: Vec<usize> = labels
        .iter()
        .map(|l| {
            names.iter().position(|n| n == l).ok_or_else(|| {
                VisuomotorError::Mismatch(format!("{}: label '{l}' is not observed", spec.name))
            })
        })
        .collect::<Result<_, _>>()?;
    let camera = CameraSel::by_name(env.model(), &config.camera)?;
    let mut cam = OffscreenCamera::new(env.model(), config.width, config.height, false)?;
    let arm: Vec<String> = spec
        .action
        .names
        .iter()
        .filter(|a| names.contains(&format!("qpos:{a}")))
        .cloned()
        .collect();
    let home: Vec<f64> = {
        let x = env.reset(0)?;
        arm.iter()
            .map(|a| {
                x[names
                    .iter()
                    .position(|n| *n == format!("qpos:{a}"))
                    .unwrap_or(0)]
            })
            .collect()
    };
    let seeds = SeedSeq::new(config.seed);
    let total = config.random_episodes + config.practice_episodes;
    let (mut random_done, mut practice_done) = (0, 0);
    let mut frames = Vec::new();
    for e in 0..total {
        let practice = (e % 2 == 1 && practice_done < config.practice_episodes)
            || random_done >= config.random_episodes;
        let mut rng = rng_from_seed(seeds.child(2 * e as u64 + 1));
        env.reset(seeds.child(2 * e as u64))?;
        let mut shot = |env: &mut MujocoEnv| -> Result<PoseFrame, VisuomotorError> {
            let img = cam.render(env.data_mut(), camera)?;
            let x = env.observe();
            Ok(PoseFrame {
                episode: e,
                practice,
                rgb: img.rgb,
                label: label_at.iter().map(|&i| x[i]).collect(),
                state: x,
            })
        };
        if practice {
            practice_done += 1;
            for t in 0..spec.max_episode_steps {
                if t % config.practice_stride.max(1) == 0 {
                    frames.push(shot(&mut env)?);
                }
                let mut u = env.scripted_action();
                for v in &mut u {
                    *v += config.action_noise * standard_normal(&mut rng);
                }
                spec.action.clip(&mut u);
                env.step(&u)?;
            }
        } else {
            random_done += 1;
            let h = config.arm_noise_rad;
            for _ in 0..config.frames_per_episode {
                let placed: Vec<(&str, f64)> = arm
                    .iter()
                    .zip(&home)
                    .map(|(a, q)| {
                        let n = if h > 0.0 {
                            rng.random_range(-h..h)
                        } else {
                            0.0
                        };
                        (a.as_str(), q + n)
                    })
                    .collect();
                env.place_joints(&placed)?;
                frames.push(shot(&mut env)?);
            }
        }
        progress(e + 1, total);
    }
    Ok(PoseFrames {
        scene: spec.name.clone(),
        fps: (1.0 / spec.dt_s).round() as u32,
        label_names: labels,
        state_names: names.clone(),
        frames,
    })
}

/// Writes frames as a LeRobot dataset (one episode per source episode).
pub fn write(
    data: &PoseFrames,
    config: &PoseDataConfig,
    out: &Path,
    overwrite: bool,
) -> Result<PathBuf, VisuomotorError> {
    let image_key = format!("observation.images.{}", config.camera);
    let mut features = BTreeMap::new();
    features.insert(
        image_key.clone(),
        Feature::image(config.height, config.width),
    );
    features.insert(
        "observation.pose".to_string(),
        Feature::vector(data.label_names.clone()),
    );
    features.insert(
        "observation.state".to_string(),
        Feature::vector(data.state_names.clone()),
    );
    let mut w =
        DatasetWriter::create(out, data.fps, Some(data.scene.clone()), features, overwrite)?;
    let mut current = None;
    for f in &data.frames {
        if current.is_some_and(|e| e != f.episode) {
            w.end_episode()?;
        }
        current = Some(f.episode);
        let task = if f.practice {
            format!("{}: practice with action noise", data.scene)
        } else {
            format!(
                "{}: object in a random pose, arm in random poses",
                data.scene
            )
        };
        w.add_frame(
            &[
                (
                    image_key.as_str(),
                    FeatureValue::Rgb {
                        width: config.width,
                        height: config.height,
                        data: &f.rgb,
                    },
                ),
                ("observation.pose", FeatureValue::Floats(&f.label)),
                ("observation.state", FeatureValue::Floats(&f.state)),
            ],
            &task,
        )?;
    }
    if current.is_some() {
        w.end_episode()?;
    }
    Ok(w.finish()?)
}
