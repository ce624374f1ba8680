//! Driving either embodiment of `pour_v1` from a data generator (closedloop-tcn): start a
//! sequence with neither holding the source, move the demonstrator's mocap hand, and switch
//! a grasp (weld) on or off. The robot is moved through its servo targets (the actions);
//! these helpers only place it at the start.

use super::PourTask;
use crate::task::Data;

/// Who acts in a pouring sequence.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PourActor {
    /// The skin-coloured mocap hand (the demonstrator).
    Human,
    /// The gantry robot.
    Robot,
}

/// The robot's servo targets when it is out of the way (under the table, out of view).
pub const ROBOT_PARK: [f64; 4] = [0.35, -0.35, -0.6, 0.0];
const HAND_PARK: [f64; 3] = [0.0, 0.0, -0.5];

impl PourTask {
    /// After a reset: neither embodiment holds the source, `actor`'s palm is at `palm`
    /// (x, y, z in m, roll about x in rad), the other is parked; ends with `forward`.
    pub fn start_free(&self, data: &mut Data, actor: PourActor, palm: [f64; 4]) {
        let robot = match actor {
            PourActor::Robot => palm,
            PourActor::Human => ROBOT_PARK,
        };
        let q = data.qpos_mut();
        for (k, &adr) in self.robot_qpos.iter().enumerate() {
            q[adr] = robot[k];
        }
        let eq = data.eq_active_mut();
        eq[self.robot_hold] = false;
        eq[self.hand_hold] = false;
        match actor {
            PourActor::Human => self.set_hand(data, palm),
            PourActor::Robot => data.mocap_pos_mut()[self.hand_mocap] = HAND_PARK,
        }
        data.qvel_mut().fill(0.0);
        data.forward();
    }

    /// Moves the demonstrator's hand (mocap) to `palm` = (x, y, z, roll about x); it takes
    /// effect at the next simulator step.
    pub fn set_hand(&self, data: &mut Data, palm: [f64; 4]) {
        data.mocap_pos_mut()[self.hand_mocap] = [palm[0], palm[1], palm[2]];
        let h = 0.5 * palm[3];
        data.mocap_quat_mut()[self.hand_mocap] = [h.cos(), h.sin(), 0.0, 0.0];
    }

    /// Switches `actor`'s grasp of the source (its weld) on or off.
    pub fn set_hold(&self, data: &mut Data, actor: PourActor, on: bool) {
        let eq = match actor {
            PourActor::Human => self.hand_hold,
            PourActor::Robot => self.robot_hold,
        };
        data.eq_active_mut()[eq] = on;
    }

    /// Horizontal positions (m) of the source and the recipient.
    pub fn container_xy(&self, data: &Data) -> ([f64; 2], [f64; 2]) {
        let (s, r) = (data.xpos()[self.source], data.xpos()[self.recipient]);
        ([s[0], s[1]], [r[0], r[1]])
    }

    /// The palm pose (x, y, z, roll) that grasps a source standing upright at `source_xy`.
    pub fn grasp_pose(source_xy: [f64; 2]) -> [f64; 4] {
        [
            source_xy[0] + super::GRASP[0],
            source_xy[1] + super::GRASP[1],
            super::GRASP[2],
            0.0,
        ]
    }
}
