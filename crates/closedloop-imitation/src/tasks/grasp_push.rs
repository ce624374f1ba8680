//! The gripper-pusher of thesis Sec. 6.6 (Fig. 6.2 right, Fig. 6.6): `gripper_pusher_v1`'s
//! 4-DoF arm with a two-finger gripper, a sliding block and a goal, with two skills whose
//! experts start from different states, as in the thesis:
//!
//! - 0 **grasp**: from a random arm pose with the fingers closed and the block 8–14 cm
//!   ahead of the grip site (within ±0.3 rad of the fingers' axis, yaw ±0.3 rad), open the
//!   fingers, bring the block between them and close them on it. (The scene's own reset
//!   puts the block behind the outstretched hand, so the arm must fold round it; we chose
//!   this easier start while experts at the scene's full torques grasped from neither.)
//! - 1 **push when grasped**: from a random arm pose with the block already between the
//!   fingers (fingers touching it), bring the block to the goal.
//!
//! Rewards (ours; the thesis gives none), with d the distances in metres and c = 10⁻³ on
//! the four joint torques (the gripper's command is a position, not a torque):
//!
//! - grasp: −‖grip site − block‖ − |block across the fingers| + b_g · 1[grasped] − c‖u‖²
//!   (the second term turns the open fingers towards the block instead of into it),
//! - push: −‖block − goal‖ₓᵧ + b_p · 1[‖block − goal‖ₓᵧ < r] − c‖u‖²,
//!
//! b_g = 1, b_p = 1, r = 5 cm. *Grasped*: the block's centre lies between the fingers
//! (in the hand's frame within −1.5…+3 cm of the grip site along the fingers and 1.5 cm
//! across, 2 cm in height) and the fingers rest on it (opening 2–3.6 cm; the block is
//! 6 cm wide, so a closed hand is at 0 and an open one at 4 cm). Which start an episode
//! has is the config's `start`, or drawn from the reset seed when it is `None` (the
//! generator's episodes, half of each). An episode *achieved* its start's skill: grasp —
//! grasped at the end; push — the block within r of the goal at the end. Observations:
//! the scene's 21 values, then the block's offset from the grip site in the hand's frame
//! (2) and the goal's offset from the block (2). Actions: the four joint torques in
//! [−1, 1], scaled by `torque_scale` (0.2) onto the scene's controls — one unit of the
//! scene's torque held for one 0.05 s step turns j2 by 0.44 rad (MuJoCo 3.17), so at
//! PPO's exploration noise the arm flails and flings the block from the hand — then the
//! gripper's command in [−1, 1] (−1 closed, +1 open 4 cm), mapped onto the position
//! servo's 0–4 cm, so that exploration noise does not make the gripper a coin flip
//! between the ends of its range. It trains nothing.

use crate::ImitationError;
use closedloop_core::{BoxSpace, Env, EnvSpec};
use closedloop_sim::probe::{ObjKind, lookup, lookup_mocap};
use closedloop_sim::task::Data;
use closedloop_sim::{CameraImage, CameraSel, MujocoEnv, Scene, render_on_thread};
use serde::{Deserialize, Serialize};

/// The gripper-pusher's skills, in index order.
pub const GRASP_PUSH_SKILLS: [&str; 2] = ["grasp", "push when grasped"];

/// Settings of [`GraspPush`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct GraspPushConfig {
    /// The skill whose reward the env gives (None: reward 0).
    pub skill: Option<usize>,
    /// The skill whose start every reset takes (None: drawn from the seed, half each).
    pub start: Option<usize>,
    /// Reward per step while grasped (grasp skill).
    pub grasp_bonus: f64,
    /// Reward per step while the block is within `goal_radius` of the goal (push skill).
    pub goal_bonus: f64,
    /// Distance (m) of the block from the goal that counts as there.
    pub goal_radius: f64,
    /// Weight of the torque penalty (on the policy's actions, before scaling).
    pub torque_weight: f64,
    /// Scene control per unit of the policy's torque action.
    pub torque_scale: f64,
}

impl Default for GraspPushConfig {
    fn default() -> Self {
        Self {
            skill: None,
            start: None,
            grasp_bonus: 1.0,
            goal_bonus: 1.0,
            goal_radius: 0.05,
            torque_weight: 1e-3,
            torque_scale: 0.2,
        }
    }
}

impl GraspPushConfig {
    /// Skill `j`'s expert: its reward, its start.
    pub fn expert(j: usize) -> Self {
        Self {
            skill: Some(j),
            start: Some(j),
            ..Self::default()
        }
    }
}

/// Indices into the scene's model.
#[derive(Debug, Clone, Copy)]
struct Ids {
    grip: usize,
    block: usize,
    goal: usize,
    goal_mocap: usize,
    arm: [usize; 3],
    block_q: usize,
    finger_l: usize,
    finger_r: usize,
    block_rest: [f64; 3],
}

/// Opening (m) of the left finger between which and `GRASP_OPENING[1]` it rests on the block.
const GRASP_OPENING: [f64; 2] = [0.02, 0.036];
/// The observation widths: the scene's, then the two offsets.
const SCENE_OBS: usize = 21;
/// Torque actuators j1–j4 (the fifth is the gripper's position servo).
const TORQUES: usize = 4;
/// The gripper servo's range (m of opening).
const GRIPPER_RANGE: f64 = 0.04;

/// `gripper_pusher_v1` with its two skills.
pub struct GraspPush {
    env: MujocoEnv,
    config: GraspPushConfig,
    spec: EnvSpec,
    ids: Ids,
    started: usize,
    obs: Vec<f64>,
}

impl GraspPush {
    /// The task on `scene` (a gripper_pusher_v1-compatible MJCF).
    pub fn new(scene: &Scene, config: GraspPushConfig) -> Result<Self, ImitationError> {
        let n = GRASP_PUSH_SKILLS.len();
        if let Some(j) = [config.skill, config.start]
            .into_iter()
            .flatten()
            .find(|j| *j >= n)
        {
            return Err(ImitationError::Config(format!(
                "skill {j} of the gripper-pusher, whose skills are 0 {}, 1 {}",
                GRASP_PUSH_SKILLS[0], GRASP_PUSH_SKILLS[1]
            )));
        }
        if !(config.torque_scale.is_finite() && config.torque_scale > 0.0) {
            return Err(ImitationError::Config(format!(
                "torque_scale must be positive, not {}",
                config.torque_scale
            )));
        }
        let cfg = |e: closedloop_sim::SimError| ImitationError::Config(e.to_string());
        let env = MujocoEnv::new(scene, &[]).map_err(cfg)?;
        let m = env.model();
        let joint = |j: &str| lookup(m, ObjKind::Joint, j).map(|i| m.jnt_qposadr()[i] as usize);
        let block = lookup(m, ObjKind::Body, "block").map_err(cfg)?;
        let (goal, goal_mocap) = lookup_mocap(m, "goal").map_err(cfg)?;
        let ids = Ids {
            grip: lookup(m, ObjKind::Site, "grip").map_err(cfg)?,
            block,
            goal,
            goal_mocap,
            arm: [
                joint("j1").map_err(cfg)?,
                joint("j2").map_err(cfg)?,
                joint("j3").map_err(cfg)?,
            ],
            block_q: joint("block_x").map_err(cfg)?,
            finger_l: joint("finger_l").map_err(cfg)?,
            finger_r: joint("finger_r").map_err(cfg)?,
            block_rest: m.body_pos()[block],
        };
        let inner = env.spec().clone();
        if inner.observation.dim() != SCENE_OBS {
            return Err(ImitationError::Mismatch(format!(
                "gripper_pusher_v1 observes {SCENE_OBS} values, this scene {}",
                inner.observation.dim()
            )));
        }
        let mut names = inner.observation.names.clone();
        names.extend(
            [
                "hand:block:dx",
                "hand:block:dy",
                "goal:block:dx",
                "goal:block:dy",
            ]
            .map(String::from),
        );
        let mut action = inner.action.clone();
        if action.dim() != TORQUES + 1 {
            return Err(ImitationError::Mismatch(format!(
                "gripper_pusher_v1 has {} actuators, this scene {}",
                TORQUES + 1,
                action.dim()
            )));
        }
        action.low[TORQUES] = -1.0;
        action.high[TORQUES] = 1.0;
        action.names[TORQUES] = "gripper:command".into();
        let spec = EnvSpec {
            name: "gripper_pusher_skills".into(),
            observation: BoxSpace::unbounded(names),
            action,
            ..inner
        };
        Ok(Self {
            env,
            started: config.start.unwrap_or(0),
            config,
            spec,
            ids,
            obs: Vec::new(),
        })
    }

    fn data(&self) -> &Data {
        self.env.data()
    }

    /// The hand's heading in the table plane (rad): j1 + j2 + j3, all about z.
    fn heading(&self) -> f64 {
        self.ids.arm.iter().map(|&q| self.data().qpos()[q]).sum()
    }

    /// The block's centre relative to the grip site in the hand's frame (along the
    /// fingers, across them, up), m.
    pub fn block_in_hand(&self) -> [f64; 3] {
        let (g, b) = (
            self.data().site_xpos()[self.ids.grip],
            self.data().xpos()[self.ids.block],
        );
        let (s, c) = self.heading().sin_cos();
        let d = [b[0] - g[0], b[1] - g[1], b[2] - g[2]];
        [c * d[0] + s * d[1], -s * d[0] + c * d[1], d[2]]
    }

    /// Whether the block is held between the fingers.
    pub fn grasped(&self) -> bool {
        let [along, across, up] = self.block_in_hand();
        let q = self.data().qpos()[self.ids.finger_l];
        (-0.015..=0.03).contains(&along)
            && across.abs() <= 0.015
            && up.abs() <= 0.02
            && (GRASP_OPENING[0]..=GRASP_OPENING[1]).contains(&q)
    }

    /// The block's distance from the goal in the table plane (m).
    pub fn block_to_goal(&self) -> f64 {
        let (b, g) = (
            self.data().xpos()[self.ids.block],
            self.data().xpos()[self.ids.goal],
        );
        (b[0] - g[0]).hypot(b[1] - g[1])
    }

    /// The current state seen from the scene's camera `camera` (`top`, `front`), for
    /// time-lapses (EGL offscreen; one renderer per thread and size).
    pub fn render(
        &mut self,
        camera: &str,
        width: usize,
        height: usize,
    ) -> Result<CameraImage, ImitationError> {
        let e = |e: closedloop_sim::SimError| ImitationError::Config(e.to_string());
        let cam = CameraSel::by_name(self.env.model(), camera).map_err(e)?;
        render_on_thread(self.env.data_mut(), cam, width, height).map_err(e)
    }

    /// The goal's centre in the table plane (m).
    pub fn goal(&self) -> [f64; 2] {
        let g = self.data().xpos()[self.ids.goal];
        [g[0], g[1]]
    }

    /// The start the current episode took (a skill index).
    pub fn started(&self) -> usize {
        self.started
    }

    fn grip_to_block(&self) -> f64 {
        let (g, b) = (
            self.data().site_xpos()[self.ids.grip],
            self.data().xpos()[self.ids.block],
        );
        ((g[0] - b[0]).powi(2) + (g[1] - b[1]).powi(2) + (g[2] - b[2]).powi(2)).sqrt()
    }

    /// Skill `j`'s reward for the last step, which applied `action`.
    fn skill_reward(&self, j: usize, action: &[f64]) -> f64 {
        let c = &self.config;
        let u2: f64 = action[..TORQUES]
            .iter()
            .map(|u| u.clamp(-1.0, 1.0).powi(2))
            .sum();
        let task = if j == 0 {
            let across = self.block_in_hand()[1].abs();
            -self.grip_to_block() - across + if self.grasped() { c.grasp_bonus } else { 0.0 }
        } else {
            let d = self.block_to_goal();
            -d + if d < c.goal_radius { c.goal_bonus } else { 0.0 }
        };
        task - c.torque_weight * u2
    }

    fn full(&self, inner: &[f64]) -> Vec<f64> {
        let mut x = inner.to_vec();
        let [along, across, _] = self.block_in_hand();
        let (b, g) = (
            self.data().xpos()[self.ids.block],
            self.data().xpos()[self.ids.goal],
        );
        x.extend([along, across, g[0] - b[0], g[1] - b[1]]);
        x
    }
}

#[path = "grasp_push_env.rs"]
mod env;
#[path = "grasp_push_start.rs"]
mod start;

#[cfg(test)]
#[path = "grasp_push_tests.rs"]
mod tests;
