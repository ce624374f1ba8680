//! Parameter spaces and observed dimensions for the thesis' tasks, so that the CLI and the
//! reproductions name them once.
//!
//! `drawer_v1` (Table A.1, Table A.3): the cabinet's lateral position alone (the Sec. 7.4.3
//! ablation), or the robot-and-drawer set — per-joint damping and action scaling (velocity
//! servo gain, nominal 20 = scaling 1), gripper gain, drawer spring stiffness and damping,
//! handle friction, cabinet x. The thesis' joint "compliance" has no counterpart in this
//! velocity-servo arm (its joints have no springs); the drawer's stiffness is the drawer joint
//! compliance's reciprocal, on a log10 scale as the thesis' compliances are.
//!
//! `swing_peg_v1` (Table A.2, Table A.4): arm damping and action scaling (one value for all
//! seven joints each), the rope's bending and torsion stiffness (the compliances'
//! reciprocals) and damping, its segments' friction, the peg's mass and friction, the hole
//! box's friction. Not expressible as overrides and so left out: rope segment width and
//! length, peg and box scale (changing a compiled geom's size would not move the bodies
//! hung below it nor update their inertia).

use closedloop_sim::overrides::Param;
use closedloop_sim::task::{DRAWER_JOINTS, SWING_PEG_JOINTS};

use crate::params::{ParamSpec, Scale};

fn spec(
    name: &str,
    param: Param,
    object: &str,
    c: usize,
    scale: Scale,
    unit: &str,
    r: [f64; 2],
) -> ParamSpec {
    ParamSpec {
        name: name.into(),
        param,
        object: object.into(),
        component: c,
        scale,
        unit: unit.into(),
        range: r,
    }
}

/// The cabinet's lateral position (m), valid ±0.4 m.
pub fn drawer_cabinet_x() -> Vec<ParamSpec> {
    vec![spec(
        "cabinet_x",
        Param::BodyPos,
        "cabinet",
        0,
        Scale::Linear,
        "m",
        [-0.4, 0.4],
    )]
}

/// Robot and cabinet properties of `drawer_v1` (Table A.1's analogue).
pub fn drawer_robot_and_cabinet() -> Vec<ParamSpec> {
    let mut v = Vec::new();
    for j in DRAWER_JOINTS {
        v.push(spec(
            &format!("{j}_damping"),
            Param::JointDamping,
            j,
            0,
            Scale::Log10,
            "log10 N·m·s/rad",
            [-3.0, 1.5],
        ));
    }
    for j in DRAWER_JOINTS {
        v.push(spec(
            &format!("{j}_action_gain"),
            Param::ActuatorGain,
            j,
            0,
            Scale::Linear,
            "N·m·s/rad",
            [2.0, 40.0],
        ));
    }
    v.push(spec(
        "gripper_gain",
        Param::ActuatorGain,
        "gripper",
        0,
        Scale::Linear,
        "N",
        [0.5, 20.0],
    ));
    v.push(spec(
        "drawer_stiffness",
        Param::JointStiffness,
        "drawer",
        0,
        Scale::Log10,
        "log10 N/m",
        [-2.0, 2.5],
    ));
    v.push(spec(
        "drawer_damping",
        Param::JointDamping,
        "drawer",
        0,
        Scale::Log10,
        "log10 N·s/m",
        [-2.0, 1.5],
    ));
    v.push(spec(
        "handle_friction",
        Param::GeomFriction,
        "handle",
        0,
        Scale::Linear,
        "1",
        [0.05, 3.0],
    ));
    v.extend(drawer_cabinet_x());
    v
}

/// Table A.3's observed dimensions: the 7 joint angles (weight 0.5) and the handle's
/// position (weight 1.0); `with_handle_x = false` hides the handle's x (Sec. 7.4.5).
pub fn drawer_observed(with_handle_x: bool) -> Vec<(String, f64)> {
    let mut v: Vec<(String, f64)> = DRAWER_JOINTS
        .iter()
        .map(|j| (format!("qpos:{j}"), 0.5))
        .collect();
    for a in ["x", "y", "z"] {
        if a != "x" || with_handle_x {
            v.push((format!("site:handle:{a}"), 1.0));
        }
    }
    v
}

/// Robot, rope, peg and box properties of `swing_peg_v1` (Table A.2's analogue), in ξ
/// order; [`swing_peg_initial_std`] gives p_0's standard deviations.
pub fn swing_peg_robot_and_rope() -> Vec<ParamSpec> {
    let log = Scale::Log10;
    vec![
        spec(
            "arm_damping",
            Param::JointDamping,
            "joint*",
            0,
            log,
            "log10 N·m·s/rad",
            [-3.0, 1.5],
        ),
        spec(
            "arm_action_gain",
            Param::ActuatorGain,
            "joint*",
            0,
            Scale::Linear,
            "N·m·s/rad",
            [4.0, 40.0],
        ),
        spec(
            "rope_bend_stiffness",
            Param::JointStiffness,
            "rope_bend*",
            0,
            log,
            "log10 N·m/rad",
            [-4.0, 0.0],
        ),
        spec(
            "rope_bend_damping",
            Param::JointDamping,
            "rope_bend*",
            0,
            log,
            "log10 N·m·s/rad",
            [-5.0, -1.0],
        ),
        spec(
            "rope_twist_stiffness",
            Param::JointStiffness,
            "rope_twist*",
            0,
            log,
            "log10 N·m/rad",
            [-4.0, 0.0],
        ),
        spec(
            "rope_twist_damping",
            Param::JointDamping,
            "rope_twist*",
            0,
            log,
            "log10 N·m·s/rad",
            [-5.0, -1.0],
        ),
        spec(
            "rope_friction",
            Param::GeomFriction,
            "rope*",
            0,
            Scale::Linear,
            "1",
            [0.01, 2.0],
        ),
        spec(
            "peg_mass",
            Param::BodyMass,
            "peg",
            0,
            Scale::Linear,
            "kg",
            [0.002, 0.1],
        ),
        spec(
            "peg_friction",
            Param::GeomFriction,
            "peg",
            0,
            Scale::Linear,
            "1",
            [0.05, 2.0],
        ),
        spec(
            "box_friction",
            Param::GeomFriction,
            "box_*",
            0,
            Scale::Linear,
            "1",
            [0.05, 2.0],
        ),
    ]
}

/// p_0's standard deviations for [`swing_peg_robot_and_rope`], in its units (Table A.2's
/// diag(init) in spirit: about half a decade for the log-scale rope quantities, 10 % of the
/// action gain, a few percent of the rest).
pub fn swing_peg_initial_std() -> Vec<f64> {
    vec![0.2, 2.0, 0.3, 0.3, 0.3, 0.3, 0.05, 0.003, 0.05, 0.05]
}

/// Table A.4's observed dimensions: the 7 joint angles (weight 0.05) and the peg's position
/// (1.0); its "peg position in the previous timestep" (1.0) is carried by the peg's
/// velocity, weighted by one control period (0.05 s) so that it measures the change of
/// position since the previous step.
pub fn swing_peg_observed() -> Vec<(String, f64)> {
    let mut v: Vec<(String, f64)> = SWING_PEG_JOINTS
        .iter()
        .map(|j| (format!("qpos:{j}"), 0.05))
        .collect();
    v.extend(
        ["x", "y", "z"]
            .iter()
            .map(|a| (format!("site:peg:{a}"), 1.0)),
    );
    v.extend((0..3).map(|i| (format!("sensor:peg_vel:{i}"), 0.05)));
    v
}
