//! An [`Env`] whose observation carries what the visuomotor policy sees (thesis Sec. 2.4.4,
//! Fig. 2.2): after every reset and step the scene is rendered from the task camera and the
//! frozen trunk's feature points of that frame, and of the episode's first frame, are
//! appended to the task's own observation. The trajectory optimisers see the whole vector
//! (the local controllers may use the full state); the global policy reads only the robot
//! state and these points ([`crate::policy::PolicyInputs`]), never the object pose.
//!
//! Rendering uses a per-thread EGL camera ([`closedloop_sim::render_on_thread`]), so many
//! `VisualEnv`s can be stepped in parallel. Time spent in simulation, rendering and the
//! trunk is accumulated in a shared [`Timers`]. An [`ActionSchedule`] set on the env
//! replaces the action dimensions it covers before each step (the timed gripper).

use crate::VisuomotorError;
use crate::schedule::ActionSchedule;
use crate::trunk::FrozenTrunk;
use closedloop_core::{BoxSpace, CoreError, Env, EnvSpec, EnvState, Step};
use closedloop_sim::{CameraSel, MujocoEnv, Scene, render_on_thread};
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

/// Accumulated wall time (ns) and counts, shared by all envs of a run.
#[derive(Debug, Default)]
pub struct Timers {
    /// Physics (reset + steps).
    pub sim_ns: AtomicU64,
    /// Rendering.
    pub render_ns: AtomicU64,
    /// Trunk forward passes.
    pub net_ns: AtomicU64,
    /// Frames rendered.
    pub frames: AtomicU64,
}

/// A snapshot of [`Timers`] in seconds.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Timing {
    /// Physics (s, summed over threads).
    pub sim_s: f64,
    /// Rendering (s, summed over threads).
    pub render_s: f64,
    /// Trunk forward passes (s, summed over threads).
    pub net_s: f64,
    /// Frames rendered.
    pub frames: u64,
}

impl Timers {
    /// The totals so far.
    pub fn snapshot(&self) -> Timing {
        let s = |a: &AtomicU64| a.load(Ordering::Relaxed) as f64 * 1e-9;
        Timing {
            sim_s: s(&self.sim_ns),
            render_s: s(&self.render_ns),
            net_s: s(&self.net_ns),
            frames: self.frames.load(Ordering::Relaxed),
        }
    }
}

impl Timing {
    /// `self − earlier`.
    pub fn since(&self, earlier: &Timing) -> Timing {
        Timing {
            sim_s: self.sim_s - earlier.sim_s,
            render_s: self.render_s - earlier.render_s,
            net_s: self.net_s - earlier.net_s,
            frames: self.frames - earlier.frames,
        }
    }
}

fn add(a: &AtomicU64, since: Instant) {
    a.fetch_add(since.elapsed().as_nanos() as u64, Ordering::Relaxed);
}

/// Names of the feature-point observations: `<prefix>:fp<k>:x|y`.
pub fn point_names(prefix: &str, points: usize) -> Vec<String> {
    (0..points / 2)
        .flat_map(|k| ["x", "y"].map(|a| format!("{prefix}:fp{k}:{a}")))
        .collect()
}

/// A task env with the camera's feature points appended to its observation.
pub struct VisualEnv {
    env: MujocoEnv,
    trunk: Arc<FrozenTrunk>,
    camera: CameraSel,
    spec: EnvSpec,
    current: Vec<f64>,
    first: Vec<f64>,
    timers: Arc<Timers>,
    schedule: ActionSchedule,
}

impl VisualEnv {
    /// The scene's task env seen through `camera` by `trunk` (whose config fixes the image
    /// size; the scene's offscreen buffer must be at least that large).
    pub fn new(
        scene: &Scene,
        camera: &str,
        trunk: Arc<FrozenTrunk>,
        timers: Arc<Timers>,
    ) -> Result<Self, VisuomotorError> {
        let env = MujocoEnv::new(scene, &[])?;
        let camera = CameraSel::by_name(env.model(), camera)?;
        let mut spec = env.spec().clone();
        let p = trunk.points();
        let mut names = spec.observation.names.clone();
        names.extend(point_names("vision", p));
        names.extend(point_names("vision0", p));
        let (mut low, mut high) = (spec.observation.low.clone(), spec.observation.high.clone());
        low.extend(vec![-1.0; 2 * p]);
        high.extend(vec![1.0; 2 * p]);
        spec.observation = BoxSpace::new(low, high, names);
        Ok(Self {
            env,
            trunk,
            camera,
            spec,
            current: vec![0.0; p],
            first: vec![0.0; p],
            timers,
            schedule: ActionSchedule::default(),
        })
    }

    /// `n` (at least one) such envs sharing the trunk and the timers, one per worker thread.
    pub fn many(
        scene: &Scene,
        camera: &str,
        trunk: &Arc<FrozenTrunk>,
        timers: &Arc<Timers>,
        n: usize,
    ) -> Result<Vec<Self>, VisuomotorError> {
        (0..n.max(1))
            .map(|_| Self::new(scene, camera, trunk.clone(), timers.clone()))
            .collect()
    }

    /// Actions that follow `schedule` instead of what the caller passes to `step`, at the
    /// task env's step index (0 after a reset; restored with a state).
    pub fn set_schedule(&mut self, schedule: ActionSchedule) {
        self.schedule = schedule;
    }

    /// The wrapped task env.
    pub fn inner(&self) -> &MujocoEnv {
        &self.env
    }

    /// Renders the current state with the trunk's image size.
    pub fn render(&mut self) -> Result<closedloop_sim::CameraImage, VisuomotorError> {
        let c = self.trunk.config();
        let t = Instant::now();
        let img = render_on_thread(self.env.data_mut(), self.camera, c.width, c.height)?;
        add(&self.timers.render_ns, t);
        self.timers.frames.fetch_add(1, Ordering::Relaxed);
        Ok(img)
    }

    fn see(&mut self) -> Result<(), VisuomotorError> {
        let img = self.render()?;
        let t = Instant::now();
        let mut p = self.trunk.features(&[&img])?;
        add(&self.timers.net_ns, t);
        self.current = p.pop().unwrap_or_default();
        Ok(())
    }

    fn full(&self, mut obs: Vec<f64>) -> Vec<f64> {
        obs.extend_from_slice(&self.current);
        obs.extend_from_slice(&self.first);
        obs
    }
}

fn core(e: VisuomotorError) -> CoreError {
    match e {
        VisuomotorError::Env(c) => c,
        VisuomotorError::Sim(s) => s.into(),
        other => CoreError::Simulator(other.to_string()),
    }
}

impl Env for VisualEnv {
    fn spec(&self) -> &EnvSpec {
        &self.spec
    }
    fn reset(&mut self, seed: u64) -> Result<Vec<f64>, CoreError> {
        let t = Instant::now();
        let obs = self.env.reset(seed)?;
        add(&self.timers.sim_ns, t);
        self.see().map_err(core)?;
        self.first = self.current.clone();
        Ok(self.full(obs))
    }
    fn step(&mut self, action: &[f64]) -> Result<Step, CoreError> {
        let t = Instant::now();
        let mut step = if self.schedule.is_empty() {
            self.env.step(action)?
        } else {
            let mut a = action.to_vec();
            self.schedule.apply(self.env.step_index(), &mut a);
            self.env.step(&a)?
        };
        add(&self.timers.sim_ns, t);
        self.see().map_err(core)?;
        step.obs = self.full(std::mem::take(&mut step.obs));
        Ok(step)
    }
    fn get_state(&self) -> EnvState {
        self.env.get_state()
    }
    /// Restores the simulator state and re-renders; the restored frame becomes the
    /// episode's first frame (conditions restore states at the start of an episode).
    fn set_state(&mut self, state: &EnvState) -> Result<(), CoreError> {
        self.env.set_state(state)?;
        self.see().map_err(core)?;
        self.first = self.current.clone();
        Ok(())
    }
    fn observe(&self) -> Vec<f64> {
        self.full(self.env.observe())
    }
}
