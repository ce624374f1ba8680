//! The task layer over a generic [`crate::MujocoEnv`]: which numbers are observed, how an
//! episode starts (reset distribution), what it costs (named terms built from the thesis'
//! l(z), Eq. A.1), when it succeeds, and a scripted controller used to record
//! demonstrations. Scenes are matched to tasks by name; any other MJCF gets [`GenericTask`].

mod arm7;
mod arm7_door;
mod arm7_pickplace;
mod dls;
mod door;
mod door_ref;
mod drawer;
mod generic;
mod gripper_pusher;
mod gripper_pusher_ref;
mod point_mass;
mod pour;
mod reach;
mod reacher;
mod swing_peg;
mod walker2d;

pub use arm7::{ARM7_HOME, ARM7_JOINTS, robot_state_names};
pub use arm7_door::{Arm7DoorTask, DOOR_SUCCESS_RAD};
pub use arm7_pickplace::{Arm7PickPlaceTask, PLACE_SUCCESS_M};
pub use door::DoorTask;
pub use door_ref::{DOOR_REF_OFFSETS, DOOR_REF_TARGET, DOOR_REF_TOLERANCE, DoorRefTask, PR2_GAINS};
pub use drawer::{DRAWER_JOINTS, DrawerTask, OPEN_TARGET_M, SUCCESS_OPEN_M};
pub use generic::GenericTask;
pub use gripper_pusher::GripperPusherTask;
pub use gripper_pusher_ref::{GripperPusherRefTask, REF_CONDITIONS, REF_SUCCESS_FRACTION};
pub use point_mass::PointMassTask;
pub use pour::{POURING_DISTANCE_M, PourActor, PourLabels, PourTask, ROBOT_PARK, pour_labels};
pub use reacher::ReacherTask;
pub use swing_peg::{SUCCESS_RADIUS_M, SWING_PEG_JOINTS, SwingPegTask};
pub use walker2d::{
    WALKER_HEALTHY_HEIGHT_M, WALKER_HEALTHY_PITCH_RAD, WALKER_JOINTS, WALKER_TORSO_REST_M,
    Walker2dTask, walker_torso,
};

use crate::SimError;
use closedloop_core::seed::Rng;
use closedloop_core::{Component, CostSpec, CostTerm, LossTerm, Schedule, TermKind};
use mujoco_rs::prelude::{MjData, MjModel};
use std::sync::Arc;

/// The simulator data type every env and task works on.
pub type Data = MjData<Arc<MjModel>>;

/// A task: observation, reset distribution, reward terms, success, scripted controller.
pub trait Task: Send + Sync {
    /// Task name (the scene's versioned name).
    fn name(&self) -> &str;
    /// Simulator steps per control step.
    fn frame_skip(&self) -> usize;
    /// Episode length in control steps.
    fn max_episode_steps(&self) -> usize;
    /// Probe names (see [`crate::probe`]) making up the observation, in order.
    fn observation_names(&self) -> Vec<String>;
    /// Samples the initial state into `data` (qpos, qvel, mocap); `mj_forward` follows.
    fn reset(&self, data: &mut Data, rng: &mut Rng);
    /// The cost as named terms over [`Task::observation_names`]; the reward of step t is
    /// minus its terms evaluated on the observation after the step (one description for the
    /// simulator's reward and the trajectory optimisers' analytic expansions).
    fn cost(&self) -> CostSpec;
    /// Number of hand-placed conditions (e.g. the thesis' four gripper-pusher set-ups,
    /// Fig. A.1); 0 when the task only has its reset distribution.
    fn fixed_conditions(&self) -> usize {
        0
    }
    /// Places hand-placed condition `index` (< [`Task::fixed_conditions`]) into `data`
    /// after a reset; `mj_forward` follows.
    fn apply_condition(&self, _data: &mut Data, _index: usize) {}
    /// Whether the task is solved in the current state.
    fn success(&self, data: &Data) -> bool;
    /// Whether the episode ends here (default: never before the time limit).
    fn terminated(&self, _data: &Data) -> bool {
        false
    }
    /// Observation names of the points a pose-regression label is made of (thesis Sec.
    /// 2.4.4: three points on the object, then three on the end-effector); empty when the
    /// task has none.
    fn pose_label_names(&self) -> Vec<String> {
        Vec::new()
    }
    /// A scripted (privileged, full-state) controller: the action at step `t`.
    fn scripted_action(&self, data: &Data, t: usize) -> Vec<f64>;
}

/// The tasks this crate knows, by scene name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum TaskKind {
    /// `point_mass_v1`
    PointMass,
    /// `reacher_v1`
    Reacher,
    /// `reacher_ref_v1` (the reference's reacher with Gym's observation)
    ReacherRef,
    /// `gripper_pusher_v1`
    GripperPusher,
    /// `gripper_pusher_ref_v1` (the reference implementation's gripper pusher)
    GripperPusherRef,
    /// `door_v1`
    Door,
    /// `door_ref_v1` (the reference implementation's door opening)
    DoorRef,
    /// `drawer_v1`
    Drawer,
    /// `swing_peg_v1`
    SwingPeg,
    /// `arm7_door_v1`
    Arm7Door,
    /// `arm7_pickplace_v1`
    Arm7PickPlace,
    /// `pour_v1`
    Pour,
    /// `walker2d_v1`
    Walker2d,
    /// Any other MJCF: all joints observed, zero reward, zero scripted action.
    Generic,
}

impl TaskKind {
    /// The task for a scene name.
    pub fn for_scene(scene_name: &str) -> Self {
        match scene_name {
            "point_mass_v1" => TaskKind::PointMass,
            "reacher_v1" => TaskKind::Reacher,
            "reacher_ref_v1" => TaskKind::ReacherRef,
            "gripper_pusher_v1" => TaskKind::GripperPusher,
            "gripper_pusher_ref_v1" => TaskKind::GripperPusherRef,
            "door_v1" => TaskKind::Door,
            "door_ref_v1" => TaskKind::DoorRef,
            "drawer_v1" => TaskKind::Drawer,
            "swing_peg_v1" => TaskKind::SwingPeg,
            "arm7_door_v1" => TaskKind::Arm7Door,
            "arm7_pickplace_v1" => TaskKind::Arm7PickPlace,
            "pour_v1" => TaskKind::Pour,
            "walker2d_v1" => TaskKind::Walker2d,
            _ => TaskKind::Generic,
        }
    }

    /// Builds the task, resolving its names against `model`.
    pub fn build(self, scene_name: &str, model: &MjModel) -> Result<Box<dyn Task>, SimError> {
        Ok(match self {
            TaskKind::PointMass => Box::new(PointMassTask::new(model)?),
            TaskKind::Reacher => Box::new(ReacherTask::new(model)?),
            TaskKind::ReacherRef => Box::new(ReacherTask::gym(model)?),
            TaskKind::GripperPusher => Box::new(GripperPusherTask::new(model)?),
            TaskKind::GripperPusherRef => Box::new(GripperPusherRefTask::new(model)?),
            TaskKind::Door => Box::new(DoorTask::new(model)?),
            TaskKind::DoorRef => Box::new(DoorRefTask::new(model)?),
            TaskKind::Drawer => Box::new(DrawerTask::new(model)?),
            TaskKind::SwingPeg => Box::new(SwingPegTask::new(model)?),
            TaskKind::Arm7Door => Box::new(Arm7DoorTask::new(model)?),
            TaskKind::Arm7PickPlace => Box::new(Arm7PickPlaceTask::new(model)?),
            TaskKind::Pour => Box::new(PourTask::new(model)?),
            TaskKind::Walker2d => Box::new(Walker2dTask::new(model)?),
            TaskKind::Generic => Box::new(GenericTask::new(scene_name, model)),
        })
    }
}

/// The reference implementation's state layout (`agent_mjc.py`): joint positions, joint
/// velocities, the points' (site) positions, then their velocities as finite differences
/// over each control step.
fn reference_state_names(joints: &[&str], points: &[&str]) -> Vec<String> {
    let mut n: Vec<String> = joints.iter().map(|j| format!("qpos:{j}")).collect();
    n.extend(joints.iter().map(|j| format!("qvel:{j}")));
    for prefix in ["site", "fd:site"] {
        for p in points {
            n.extend(["x", "y", "z"].map(|a| format!("{prefix}:{p}:{a}")));
        }
    }
    n
}

fn dist(a: &[f64], b: &[f64]) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x - y).collect()
}

fn norm(z: &[f64]) -> f64 {
    z.iter().map(|v| v * v).sum::<f64>().sqrt()
}

/// A state term w · l(z) over observation components.
fn state_term(name: &str, weight: f64, loss: LossTerm, z: Vec<Component>) -> CostTerm {
    CostTerm {
        name: name.into(),
        kind: TermKind::State { loss, z },
        weight: Schedule::Constant(weight),
    }
}

/// An action term w · ‖u‖².
fn action_term(name: &str, weight: f64) -> CostTerm {
    CostTerm {
        name: name.into(),
        kind: TermKind::Action,
        weight: Schedule::Constant(weight),
    }
}

#[cfg(test)]
mod arm7_tests;
#[cfg(test)]
mod pour_tests;
