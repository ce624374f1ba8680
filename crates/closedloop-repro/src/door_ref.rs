//! The door on the reference scene (`fig3.4-door --scene ref`): `door_ref_v1` with the
//! author's settings (`experiments/mjc_door_opening_pilqr`), PI2 vs LQR-FLM vs PILQR TVLG
//! controllers from the four corners of the base square ([`crate::ref_tvlg`]) — the thesis'
//! Sec. 3.6.1 statement that PILQR's TVLG policies open the door from each of the four
//! positions while LQR-FLM's reach the handle without opening it. Success: the hinge ends
//! within 0.2 rad of −1.0 rad. Then the MDGPS-PILQR network of Fig. 3.4
//! ([`crate::door_mdgps`]), tested from random positions in the square.

use crate::ref_tvlg::RefTvlg;

/// The door's reference-scene comparison.
pub const DOOR_REF: RefTvlg = RefTvlg {
    experiment: "fig3.4-door",
    scene: "door_ref_v1",
    title: "Sec. 3.6.1 / Fig. 3.4 — door opening on the reference scene: PI2 vs LQR-FLM vs PILQR TVLG controllers",
    plot_title: "Door (reference scene)",
    plot_prefix: "door_ref_condition",
    distance_label: "avg final |hinge angle + 1.0| (rad)",
    distance_column: "final \\|hinge − target\\| (rad)",
    success: "ends with the door hinge within 0.2 rad of −1.0 rad",
    pi2_10x: false,
    network: true,
};
