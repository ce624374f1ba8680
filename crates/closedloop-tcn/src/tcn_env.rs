//! An [`Env`] for learning from a video with the TCN reward (thesis Sec. 5.3.2, 5.4.2): the
//! pouring task's robot, whose state for the trajectory optimiser is its joints and joint
//! velocities, the TCN embedding of its camera's current frame (`tcn:<k>`), and the
//! demonstration's embedding at the same step (`tcn_target:<k>`; constant data, carried in
//! the observation so that the cost of [`crate::reward::cost_spec`] can compare them).
//! After every reset and step the camera frame is rendered (a per-thread EGL camera) and
//! embedded. The privileged object positions of the task's own observation are dropped:
//! the learner never sees where the cups are except through the camera.

use crate::TcnError;
use crate::model::Embedder;
use crate::reward::{TcnReward, feature_name, target_name};
use closedloop_core::{BoxSpace, CoreError, Env, EnvSpec, EnvState, Step};
use closedloop_sim::task::{PourLabels, PourTask};
use closedloop_sim::{CameraSel, MujocoEnv, Scene, render_on_thread};
use std::sync::Arc;

/// The robot's joints and velocities of the pouring task's observation.
const ROBOT_STATE: usize = 8;

/// The pouring robot seen through a TCN.
pub struct TcnEnv {
    env: MujocoEnv,
    task: PourTask,
    embedder: Arc<Embedder>,
    target: Arc<Vec<Vec<f32>>>,
    reward: TcnReward,
    camera: CameraSel,
    size: (usize, usize),
    spec: EnvSpec,
    current: Vec<f32>,
}

impl TcnEnv {
    /// The robot of `scene` (a pour_v1-compatible MJCF) filmed by `camera` at
    /// `width × height`, embedded by `embedder`, compared with `target` (one embedding per
    /// step; steps past its end use its last one) by `reward`.
    pub fn new(
        scene: &Scene,
        embedder: Arc<Embedder>,
        target: Arc<Vec<Vec<f32>>>,
        reward: TcnReward,
        camera: &str,
        (width, height): (usize, usize),
    ) -> Result<Self, TcnError> {
        let env = MujocoEnv::new(scene, &[])?;
        let task = PourTask::new(env.model())?;
        let camera = CameraSel::by_name(env.model(), camera)?;
        let dim = target
            .first()
            .map(Vec::len)
            .ok_or_else(|| TcnError::Mismatch("the demonstration has no frames".into()))?;
        let inner = env.spec().clone();
        let mut names: Vec<String> = inner.observation.names[..ROBOT_STATE].to_vec();
        names.extend((0..dim).map(feature_name));
        names.extend((0..dim).map(target_name));
        let spec = EnvSpec {
            name: format!("{}+tcn", inner.name),
            observation: BoxSpace::unbounded(names),
            ..inner
        };
        let mut out = Self {
            env,
            task,
            embedder,
            target,
            reward,
            camera,
            size: (width, height),
            spec,
            current: Vec::new(),
        };
        out.see()?;
        if out.current.len() != dim {
            return Err(TcnError::Mismatch(format!(
                "the embedder gives {} dimensions, the demonstration's embedding {dim}",
                out.current.len()
            )));
        }
        Ok(out)
    }

    fn see(&mut self) -> Result<(), TcnError> {
        let (w, h) = self.size;
        let img = render_on_thread(self.env.data_mut(), self.camera, w, h)?;
        self.current = self
            .embedder
            .embed_rgb(&[img.rgb.as_slice()], w, h)?
            .pop()
            .unwrap_or_default();
        Ok(())
    }

    fn full(&self, obs: &[f64]) -> Vec<f64> {
        let t = self.env.step_index().min(self.target.len() - 1);
        let mut x = obs[..ROBOT_STATE].to_vec();
        x.extend(self.current.iter().map(|&v| f64::from(v)));
        x.extend(self.target[t].iter().map(|&v| f64::from(v)));
        x
    }

    /// The pouring attributes now (beads transferred, ...): the outcome measure.
    pub fn labels(&self) -> PourLabels {
        self.task.labels(self.env.data())
    }

    /// Horizontal positions (m) of the source and the recipient now.
    pub fn containers(&self) -> ([f64; 2], [f64; 2]) {
        self.task.container_xy(self.env.data())
    }

    /// The embedding of the current camera frame.
    pub fn embedding(&self) -> &[f32] {
        &self.current
    }

    /// The current camera frame.
    pub fn frame(&mut self) -> Result<closedloop_sim::CameraImage, TcnError> {
        let (w, h) = self.size;
        Ok(render_on_thread(self.env.data_mut(), self.camera, w, h)?)
    }
}

fn core(e: TcnError) -> CoreError {
    match e {
        TcnError::Env(c) => c,
        TcnError::Sim(s) => s.into(),
        other => CoreError::Simulator(other.to_string()),
    }
}

impl Env for TcnEnv {
    fn spec(&self) -> &EnvSpec {
        &self.spec
    }
    fn reset(&mut self, seed: u64) -> Result<Vec<f64>, CoreError> {
        let obs = self.env.reset(seed)?;
        self.see().map_err(core)?;
        Ok(self.full(&obs))
    }
    /// The step's reward is the TCN reward (the task's privileged reward is dropped); its
    /// success flag is the task's (at least half the beads in the recipient).
    fn step(&mut self, action: &[f64]) -> Result<Step, CoreError> {
        let mut step = self.env.step(action)?;
        self.see().map_err(core)?;
        step.obs = self.full(&step.obs);
        let t = self.env.step_index().min(self.target.len() - 1);
        step.reward = self.reward.value(&self.current, &self.target[t]);
        step.info.reward_terms = vec![("tcn".into(), step.reward)];
        Ok(step)
    }
    fn get_state(&self) -> EnvState {
        self.env.get_state()
    }
    fn set_state(&mut self, state: &EnvState) -> Result<(), CoreError> {
        self.env.set_state(state)?;
        self.see().map_err(core)
    }
    fn observe(&self) -> Vec<f64> {
        self.full(&self.env.observe())
    }
}
