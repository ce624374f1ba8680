//! The gripper-pusher's two starts (see the parent module): a random arm pose whose grip
//! site is over the block's area, with the block between its fingers (push when grasped)
//! or 8–14 cm ahead of them (grasp), and the goal redrawn at least 12 cm from the block.

use super::GraspPush;
use closedloop_core::seed::rng_from_seed;
use rand::RngExt;

impl GraspPush {
    /// Draws a random arm pose whose grip site is over the block's area, then puts the
    /// block between its fingers (in hand) or ahead of them (`ahead`), and redraws the goal
    /// at least 12 cm from the block.
    pub(super) fn place(&mut self, seed: u64, ahead: bool) {
        let mut rng = rng_from_seed(seed ^ 0x06A5_9000);
        let ids = self.ids;
        let data = self.env.data_mut();
        let (mut block, mut yaw);
        loop {
            let q = [
                rng.random_range(-0.5..0.5),
                rng.random_range(-1.2..1.2),
                rng.random_range(-1.0..1.0),
            ];
            for (a, v) in ids.arm.iter().zip(q) {
                data.qpos_mut()[*a] = v;
            }
            data.forward();
            let g = data.site_xpos()[ids.grip];
            let heading: f64 = ids.arm.iter().map(|&a| data.qpos()[a]).sum();
            yaw = heading;
            block = [g[0], g[1]];
            if ahead {
                let (d, a) = (
                    rng.random_range(0.08..0.14),
                    heading + rng.random_range(-0.3..0.3),
                );
                block = [g[0] + d * a.cos(), g[1] + d * a.sin()];
                yaw += rng.random_range(-0.3..0.3);
            }
            // Over the table, and within the arm's reach (0.69 m outstretched).
            let reach = block[0].hypot(block[1]);
            if (0.35..0.75).contains(&block[0]) && block[1].abs() < 0.3 && reach < 0.62 {
                break;
            }
        }
        let r = ids.block_rest;
        data.qpos_mut()[ids.block_q] = block[0] - r[0];
        data.qpos_mut()[ids.block_q + 1] = block[1] - r[1];
        data.qpos_mut()[ids.block_q + 2] = yaw;
        let opening = if ahead { 0.0 } else { 0.031 };
        data.qpos_mut()[ids.finger_l] = opening;
        data.qpos_mut()[ids.finger_r] = opening;
        let goal = loop {
            let p = [rng.random_range(0.40..0.70), rng.random_range(-0.25..0.25)];
            if (p[0] - block[0]).hypot(p[1] - block[1]) > 0.12 {
                break p;
            }
        };
        data.mocap_pos_mut()[ids.goal_mocap] = [goal[0], goal[1], 0.001];
        data.qvel_mut().fill(0.0);
        data.forward();
    }
}
