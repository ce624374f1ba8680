//! Multi-view pouring sequences rendered from MuJoCo (thesis Sec. 5.4.1, where two phones
//! filmed each sequence; here the `fixed` camera, jittered per sequence, and the `moving`
//! camera on a rig that circles the table along a random smooth path). Each sequence draws
//! its appearance ([`crate::appearance`]), its containers' placement (the task's reset),
//! its path ([`crate::motion`]) and its camera path from its own seed, then records every
//! `stride`-th control step: one image per view, Table 5.3's attributes from the simulator
//! state, and the embodiment's palm pose. Key frames (the thesis' four alignment events)
//! are read off the labels afterwards.
//!
//! Sequences render in parallel, one EGL camera per worker thread (a camera renders any
//! model of the same scene, so appearance overrides need no new context).

use crate::TcnError;
use crate::appearance::{self, Palette};
use crate::motion::{self, Motion, SequenceKind};
use closedloop_core::Env;
use closedloop_core::seed::{Rng, rng_from_seed};
use closedloop_sim::probe::lookup_mocap;
use closedloop_sim::task::{PourActor, PourLabels, PourTask, ROBOT_PARK};
use closedloop_sim::{CameraSel, MujocoEnv, OffscreenCamera, Scene};
use rand::RngExt;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::cell::RefCell;
use std::sync::atomic::{AtomicUsize, Ordering};

/// What one sequence shows, and the seed of everything random in it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct SequenceSpec {
    /// What happens.
    pub kind: SequenceKind,
    /// Who does it.
    pub actor: PourActor,
    /// Which colours it may have.
    pub palette: Palette,
    /// Seed of the appearance, placement, path and camera path.
    pub seed: u64,
    /// Start holding the source at the grasp pose (the pouring task's reset), no approach.
    #[serde(default)]
    pub held: bool,
}

/// Rendering settings shared by every sequence.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct RenderConfig {
    /// Cameras, one view each (the first is the fixed one).
    pub views: Vec<String>,
    /// Image width (px).
    pub width: usize,
    /// Image height (px).
    pub height: usize,
    /// Record every n-th control step (20 / n frames per second).
    pub stride: usize,
}

impl Default for RenderConfig {
    fn default() -> Self {
        Self {
            views: vec!["fixed".into(), "moving".into()],
            width: 128,
            height: 128,
            stride: 1,
        }
    }
}

/// The four alignment events of thesis Sec. 5.4.1, as recorded-frame indices.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct KeyFrames {
    /// First frame with hand contact.
    pub first_contact: usize,
    /// First frame with beads flowing.
    pub first_flow: usize,
    /// Last frame with beads flowing.
    pub last_flow: usize,
    /// Last frame with hand contact.
    pub last_contact: usize,
}

impl KeyFrames {
    /// Reads the events off a sequence's labels; `None` unless it has contact and flow, in
    /// this order.
    pub fn from_labels(labels: &[PourLabels]) -> Option<Self> {
        let first = |f: &dyn Fn(&PourLabels) -> bool| labels.iter().position(f);
        let last = |f: &dyn Fn(&PourLabels) -> bool| labels.iter().rposition(f);
        let k = Self {
            first_contact: first(&|l| l.hand_contact)?,
            first_flow: first(&|l| l.flowing)?,
            last_flow: last(&|l| l.flowing)?,
            last_contact: last(&|l| l.hand_contact)?,
        };
        let v = k.as_array();
        v.windows(2).all(|w| w[0] <= w[1]).then_some(k)
    }

    /// The four events in order.
    pub fn as_array(&self) -> [usize; 4] {
        [
            self.first_contact,
            self.first_flow,
            self.last_flow,
            self.last_contact,
        ]
    }
}

/// One rendered sequence.
#[derive(Debug, Clone)]
pub struct RenderedSequence {
    /// What was asked for.
    pub spec: SequenceSpec,
    /// The appearance overrides it drew (text form).
    pub appearance: Vec<String>,
    /// `views[v][f]`: RGB bytes of view `v` at recorded frame `f`.
    pub views: Vec<Vec<Vec<u8>>>,
    /// Attributes per recorded frame.
    pub labels: Vec<PourLabels>,
    /// Commanded palm pose (x, y, z, roll) of the acting embodiment per recorded frame.
    pub palm: Vec<[f64; 4]>,
    /// Robot joint positions (x, y, z, roll) per recorded frame.
    pub robot_q: Vec<[f64; 4]>,
    /// Alignment events of a pour (None for other kinds, and for a pour without flow).
    pub key_frames: Option<KeyFrames>,
}

/// The moving camera's path: azimuth, elevation and distance around the table centre,
/// each a slow drift plus a sinusoid.
struct CameraPath {
    az: (f64, f64, f64, f64),
    el: (f64, f64, f64),
    radius: (f64, f64, f64),
}

const LOOK: [f64; 3] = [0.0, 0.0, 0.06];

impl CameraPath {
    fn draw(rng: &mut Rng) -> Self {
        let mut u = |a: f64, b: f64| rng.random_range(a..b);
        let dir = if u(0.0, 1.0) < 0.5 { 1.0 } else { -1.0 };
        Self {
            az: (
                u(0.0, std::f64::consts::TAU),
                dir * u(0.1, 0.4),
                u(0.0, 0.3),
                u(0.5, 1.5),
            ),
            el: (u(0.35, 0.75), u(0.0, 0.15), u(0.4, 1.2)),
            radius: (u(0.45, 0.62), u(0.0, 0.05), u(0.4, 1.2)),
        }
    }

    fn at(&self, time_s: f64) -> [f64; 3] {
        let (a0, w, amp, f) = self.az;
        let az = a0 + w * time_s + amp * (f * time_s).sin();
        let el = self.el.0 + self.el.1 * (self.el.2 * time_s).sin();
        let r = self.radius.0 + self.radius.1 * (self.radius.2 * time_s).cos();
        [
            LOOK[0] + r * el.cos() * az.cos(),
            LOOK[1] + r * el.cos() * az.sin(),
            LOOK[2] + r * el.sin(),
        ]
    }
}

/// Renders one sequence with `cam` (any camera of the scene's size).
pub fn render_sequence(
    scene: &Scene,
    spec: SequenceSpec,
    config: &RenderConfig,
    cam: &mut OffscreenCamera,
) -> Result<RenderedSequence, TcnError> {
    let mut rng = rng_from_seed(spec.seed);
    let overrides = appearance::sample(scene, spec.palette, &mut rng)?;
    let mut env = MujocoEnv::new(scene, &overrides)?;
    let task = PourTask::new(env.model())?;
    let horizon = env.spec().max_episode_steps;
    let dt = env.spec().dt_s;
    env.reset(spec.seed)?;
    let (source, recipient) = task.container_xy(env.data());
    let path: Motion = motion::plan(spec.kind, spec.held, source, recipient, horizon, &mut rng);
    let camera_path = CameraPath::draw(&mut rng);
    let rig = lookup_mocap(env.model(), "cam_rig")?.1;
    let sels: Vec<CameraSel> = config
        .views
        .iter()
        .map(|v| CameraSel::by_name(env.model(), v))
        .collect::<Result<_, _>>()?;
    env.data_mut().mocap_pos_mut()[rig] = camera_path.at(0.0);
    task.start_free(env.data_mut(), spec.actor, path.pose(0));
    if path.holding(0) {
        task.set_hold(env.data_mut(), spec.actor, true);
        env.data_mut().forward();
    }
    let mut out = RenderedSequence {
        spec,
        appearance: overrides.iter().map(ToString::to_string).collect(),
        views: vec![Vec::new(); sels.len()],
        labels: Vec::new(),
        palm: Vec::new(),
        robot_q: Vec::new(),
        key_frames: None,
    };
    let robot_q = |env: &MujocoEnv| -> [f64; 4] {
        let o = env.observe();
        [o[0], o[1], o[2], o[3]]
    };
    for t in 0..horizon {
        if t % config.stride.max(1) == 0 {
            for (v, sel) in sels.iter().enumerate() {
                out.views[v].push(cam.render(env.data_mut(), *sel)?.rgb);
            }
            out.labels.push(task.labels(env.data()));
            out.palm.push(path.pose(t));
            out.robot_q.push(robot_q(&env));
        }
        let next = path.pose(t + 1);
        let data = env.data_mut();
        data.mocap_pos_mut()[rig] = camera_path.at((t + 1) as f64 * dt);
        task.set_hold(data, spec.actor, path.holding(t + 1));
        let action = match spec.actor {
            PourActor::Human => {
                task.set_hand(data, next);
                ROBOT_PARK.to_vec()
            }
            PourActor::Robot => next.to_vec(),
        };
        env.step(&action)?;
    }
    // The alignment metric is defined on pouring videos (thesis Sec. 5.4.1).
    if spec.kind == SequenceKind::Pour {
        out.key_frames = KeyFrames::from_labels(&out.labels);
    }
    Ok(out)
}

thread_local! {
    static CAMERA: RefCell<Option<OffscreenCamera>> = const { RefCell::new(None) };
}

/// Renders `specs` in parallel; `progress(done, total)` after each sequence.
pub fn render_all(
    scene: &Scene,
    specs: &[SequenceSpec],
    config: &RenderConfig,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<RenderedSequence>, TcnError> {
    if config.views.is_empty() || config.stride == 0 || 20 % config.stride != 0 {
        return Err(TcnError::Config(format!(
            "need at least one view and a stride dividing 20 (got {} views, stride {})",
            config.views.len(),
            config.stride
        )));
    }
    let done = AtomicUsize::new(0);
    specs
        .par_iter()
        .map(|spec| {
            let seq = CAMERA.with(|c| {
                let mut c = c.borrow_mut();
                let fits = c
                    .as_ref()
                    .is_some_and(|c| c.width() == config.width && c.height() == config.height);
                if !fits {
                    *c = Some(OffscreenCamera::new(
                        &scene.model,
                        config.width,
                        config.height,
                        false,
                    )?);
                }
                let cam = c
                    .as_mut()
                    .ok_or_else(|| TcnError::Config("no camera".into()))?;
                render_sequence(scene, *spec, config, cam)
            })?;
            progress(done.fetch_add(1, Ordering::Relaxed) + 1, specs.len());
            Ok(seq)
        })
        .collect()
}
