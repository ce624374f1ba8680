//! The reacher with several targets (thesis Sec. 6.6, Fig. 6.2 left, Fig. 6.3): the 2-DoF
//! planar arm of `reacher_v1`, with k targets drawn at every reset uniformly in the disc
//! of radius 0.2 m (at least `min_separation` apart), all of them in the observation,
//! followed by each target's offset from the fingertip (as Gym's reacher observes
//! `fingertip − target`): 6 + 4k values (6 + 2k without the offsets). With the offsets,
//! GAIL on one target's demonstrations reaches it from 80 % of test resets instead of
//! 25 % (200 iterations, 40 demonstration episodes).
//! Skill j is reaching target j; its reward is the scene's reacher cost on that target,
//! −‖fingertip − target_j‖ − 10⁻³‖u‖², and its success a distance under 2 cm. Without a
//! skill the reward is 0 (the generator's reward comes from the discriminator). The
//! scene's own mocap target is moved to the skill's target (target 0 without a skill),
//! for rendering only. It does not train anything.

use super::SkillTask;
use crate::ImitationError;
use closedloop_core::seed::rng_from_seed;
use closedloop_core::{BoxSpace, CoreError, Env, EnvSpec, EnvState, Outcome, Step};
use closedloop_sim::{MujocoEnv, Scene};
use rand::RngExt;
use serde::{Deserialize, Serialize};

/// The arm part of the observation: joint angles, joint velocities, fingertip (x, y). It is
/// read from the simulator, not from `reacher_v1`'s observation, so this task's layout (and
/// the chapter-6 reports measured on it) does not follow changes of that one.
const ARM_NAMES: [&str; 6] = [
    "qpos:joint0",
    "qpos:joint1",
    "qvel:joint0",
    "qvel:joint1",
    "site:fingertip:x",
    "site:fingertip:y",
];

/// Settings of [`MultiReacher`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct MultiReacherConfig {
    /// Number of targets k.
    pub targets: usize,
    /// The skill whose reward the env gives (None: reward 0).
    pub skill: Option<usize>,
    /// Radius of the disc the targets are drawn in (m).
    pub radius: f64,
    /// Least distance between two targets (m).
    pub min_separation: f64,
    /// Weight of the torque penalty.
    pub torque_weight: f64,
    /// Success distance (m).
    pub success_distance: f64,
    /// Whether the observation ends with every target's offset from the fingertip.
    pub observe_offsets: bool,
}

impl Default for MultiReacherConfig {
    fn default() -> Self {
        Self {
            targets: 2,
            skill: None,
            radius: 0.2,
            min_separation: 0.1,
            torque_weight: 1e-3,
            success_distance: 0.02,
            observe_offsets: true,
        }
    }
}

/// `reacher_v1` with k targets.
pub struct MultiReacher {
    env: MujocoEnv,
    config: MultiReacherConfig,
    spec: EnvSpec,
    targets: Vec<[f64; 2]>,
    obs: Vec<f64>,
    /// Index of the fingertip site.
    tip: usize,
}

impl MultiReacher {
    /// The task on `scene` (a reacher_v1-compatible MJCF).
    pub fn new(scene: &Scene, config: MultiReacherConfig) -> Result<Self, ImitationError> {
        if config.targets == 0 {
            return Err(ImitationError::Config(
                "the reacher needs at least one target".into(),
            ));
        }
        if let Some(j) = config.skill.filter(|j| *j >= config.targets) {
            return Err(ImitationError::Config(format!(
                "skill {j} of a reacher with {} targets",
                config.targets
            )));
        }
        let env = MujocoEnv::new(scene, &[]).map_err(|e| ImitationError::Config(e.to_string()))?;
        let tip = closedloop_sim::probe::lookup(
            env.model(),
            closedloop_sim::probe::ObjKind::Site,
            "fingertip",
        )
        .map_err(|e| ImitationError::Config(e.to_string()))?;
        if env.data().qpos().len() < 2 || env.data().qvel().len() < 2 {
            return Err(ImitationError::Config(
                "the reacher scene needs two joints".into(),
            ));
        }
        let inner = env.spec().clone();
        let mut names: Vec<String> = ARM_NAMES.iter().map(|n| n.to_string()).collect();
        for j in 0..config.targets {
            names.push(format!("target{j}:x"));
            names.push(format!("target{j}:y"));
        }
        for j in (0..config.targets).filter(|_| config.observe_offsets) {
            names.push(format!("target{j}:dx"));
            names.push(format!("target{j}:dy"));
        }
        let spec = EnvSpec {
            name: format!("reacher_{}targets", config.targets),
            observation: BoxSpace::unbounded(names),
            ..inner
        };
        Ok(Self {
            env,
            targets: vec![[0.0; 2]; config.targets],
            config,
            spec,
            obs: Vec::new(),
            tip,
        })
    }

    /// The current targets (m).
    pub fn targets(&self) -> &[[f64; 2]] {
        &self.targets
    }

    /// The fingertip's position (m) in an observation of this env.
    pub fn fingertip(obs: &[f64]) -> [f64; 2] {
        [obs[4], obs[5]]
    }

    fn draw_targets(&mut self, seed: u64) {
        let mut rng = rng_from_seed(seed ^ 0x007A_26E7);
        let r = self.config.radius;
        let mut out: Vec<[f64; 2]> = Vec::with_capacity(self.config.targets);
        let mut tries = 0;
        while out.len() < self.config.targets {
            let p = [rng.random_range(-r..r), rng.random_range(-r..r)];
            tries += 1;
            let inside = p[0].hypot(p[1]) < r;
            // Far enough from the others (given up after many tries: crowded settings).
            let apart = tries > 10_000
                || out
                    .iter()
                    .all(|q| (p[0] - q[0]).hypot(p[1] - q[1]) >= self.config.min_separation);
            if inside && apart {
                out.push(p);
            }
        }
        self.targets = out;
        let shown = self.targets[self.config.skill.unwrap_or(0)];
        let mocap = self.env.data_mut().mocap_pos_mut();
        mocap[0][0] = shown[0];
        mocap[0][1] = shown[1];
    }

    /// The observation of the simulator's current state.
    fn full(&self) -> Vec<f64> {
        let data = self.env.data();
        let tip = data.site_xpos()[self.tip];
        let tip = [tip[0], tip[1]];
        let mut x = vec![
            data.qpos()[0],
            data.qpos()[1],
            data.qvel()[0],
            data.qvel()[1],
            tip[0],
            tip[1],
        ];
        x.extend(self.targets.iter().flatten());
        if self.config.observe_offsets {
            x.extend(
                self.targets
                    .iter()
                    .flat_map(|t| [t[0] - tip[0], t[1] - tip[1]]),
            );
        }
        x
    }

    /// Target `j`'s reward for a step that applied `action`.
    fn skill_reward(&self, j: usize, action: &[f64]) -> f64 {
        let u2: f64 = action.iter().map(|u| u.clamp(-1.0, 1.0).powi(2)).sum();
        -self.distance(j) - self.config.torque_weight * u2
    }

    /// Distance (m) from the fingertip to target `j`.
    pub fn distance(&self, j: usize) -> f64 {
        let tip = Self::fingertip(&self.obs);
        let t = self.targets[j];
        (tip[0] - t[0]).hypot(tip[1] - t[1])
    }
}

impl Env for MultiReacher {
    fn spec(&self) -> &EnvSpec {
        &self.spec
    }
    fn reset(&mut self, seed: u64) -> Result<Vec<f64>, CoreError> {
        self.env.reset(seed)?;
        self.draw_targets(seed);
        self.obs = self.full();
        Ok(self.obs.clone())
    }
    fn step(&mut self, action: &[f64]) -> Result<Step, CoreError> {
        let mut step = self.env.step(action)?;
        self.obs = self.full();
        step.obs = self.obs.clone();
        let (reward, success) = match self.config.skill {
            Some(j) => (
                self.skill_reward(j, action),
                self.distance(j) < self.config.success_distance,
            ),
            None => (0.0, false),
        };
        step.reward = reward;
        step.info.reward_terms = vec![("skill".into(), reward)];
        step.info.success = success;
        if step.outcome == Outcome::Terminated {
            step.outcome = Outcome::Truncated;
        }
        Ok(step)
    }
    /// The simulator's state with the episode's targets appended.
    fn get_state(&self) -> EnvState {
        let targets: Vec<f64> = self.targets.iter().flatten().copied().collect();
        self.env.get_state().with_extra(&targets)
    }
    fn set_state(&mut self, state: &EnvState) -> Result<(), CoreError> {
        let (inner, targets) = state.split_extra(2 * self.config.targets)?;
        self.env.set_state(&inner)?;
        self.targets = targets.chunks(2).map(|t| [t[0], t[1]]).collect();
        self.obs = self.full();
        Ok(())
    }
    fn observe(&self) -> Vec<f64> {
        self.obs.clone()
    }
}

/// Skill j is target j; an episode achieved the target its fingertip ends within half the
/// targets' least separation of (so at most one).
impl SkillTask for MultiReacher {
    fn skills(&self) -> usize {
        self.config.targets
    }
    fn skill_rewards(&self, action: &[f64]) -> Vec<f64> {
        (0..self.config.targets)
            .map(|j| self.skill_reward(j, action))
            .collect()
    }
    fn achieved(&self) -> Option<usize> {
        (0..self.config.targets)
            .map(|j| (j, self.distance(j)))
            .filter(|(_, d)| *d < 0.5 * self.config.min_separation)
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(j, _)| j)
    }
    fn point(&self) -> Vec<f64> {
        Self::fingertip(&self.obs).to_vec()
    }
}
