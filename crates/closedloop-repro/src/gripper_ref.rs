//! Fig. 3.3 (left) and Fig. A.2 on the reference scene (`--scene ref`):
//! `gripper_pusher_ref_v1` with the author's settings, PI2 vs LQR-FLM vs PILQR on its four
//! conditions, plus PI2 with 10× the rollouts ([`crate::ref_tvlg`]). Success: the block ends
//! within 0.1 of the distance it started at.

use crate::ref_tvlg::RefTvlg;

/// The gripper pusher's reference-scene comparison.
pub const GRIPPER_REF: RefTvlg = RefTvlg {
    experiment: "fig3.3-gripper",
    scene: "gripper_pusher_ref_v1",
    title: "Fig. 3.3 (left) / Fig. A.2 — gripper pusher on the reference scene: PI2 vs LQR-FLM vs PILQR",
    plot_title: "Gripper pusher (reference scene)",
    plot_prefix: "gripper_ref_condition",
    distance_label: "avg final block-goal distance (m)",
    distance_column: "final distance (m)",
    success: "ends with the block within 0.1 of its initial distance to the goal (x–z plane)",
    pi2_10x: true,
    network: false,
};
