//! The model elements a physical effect can sit on, with the nominal values the gap
//! diagnosis starts from: named one-dof joints (hinge, slide), actuators with the joint
//! they drive and their gear, bodies with mass, and geoms that take part in contacts.
//! Read-only; it does not change the model (see [`crate::overrides`]).

use crate::probe::ObjKind;
use mujoco_rs::mujoco_c::{mjtBias, mjtJoint, mjtTrn};
use mujoco_rs::prelude::MjModel;

/// A named one-dof joint.
#[derive(Debug, Clone, PartialEq)]
pub struct JointInfo {
    /// MJCF name.
    pub name: String,
    /// Joint id.
    pub id: usize,
    /// Its dof's address in `qvel`.
    pub dof: usize,
    /// Its dof's damping (N·m·s/rad or N·s/m), frictionloss (N·m or N) and armature.
    pub damping: f64,
    /// Dry friction loss.
    pub frictionloss: f64,
    /// Armature (kg·m² or kg).
    pub armature: f64,
}

/// A named actuator.
#[derive(Debug, Clone, PartialEq)]
pub struct ActuatorInfo {
    /// MJCF name.
    pub name: String,
    /// Actuator id.
    pub id: usize,
    /// The joint it drives, if it drives one directly.
    pub joint: Option<usize>,
    /// First gear component.
    pub gear: f64,
    /// `gainprm[0]`.
    pub gain: f64,
    /// `biasprm[0..3]`: force = gain·u + bias[0] + bias[1]·q + bias[2]·q̇ (affine bias).
    pub bias: [f64; 3],
}

/// A named body with positive mass.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyInfo {
    /// MJCF name.
    pub name: String,
    /// Body id.
    pub id: usize,
    /// Mass (kg).
    pub mass: f64,
}

/// A named geom that can collide (non-zero contype or conaffinity).
#[derive(Debug, Clone, PartialEq)]
pub struct GeomInfo {
    /// MJCF name.
    pub name: String,
    /// Geom id.
    pub id: usize,
    /// Sliding friction coefficient.
    pub friction: f64,
}

fn named(model: &MjModel, kind: ObjKind, id: usize) -> Option<String> {
    model
        .id_to_name(kind.obj(), id)
        .filter(|n| !n.is_empty())
        .map(str::to_string)
}

/// Named hinge and slide joints, in id order.
pub fn joints(model: &MjModel) -> Vec<JointInfo> {
    (0..model.ffi().njnt as usize)
        .filter(|&j| {
            matches!(
                model.jnt_type()[j],
                mjtJoint::mjJNT_HINGE | mjtJoint::mjJNT_SLIDE
            )
        })
        .filter_map(|j| {
            let dof = model.jnt_dofadr()[j] as usize;
            named(model, ObjKind::Joint, j).map(|name| JointInfo {
                name,
                id: j,
                dof,
                damping: model.dof_damping()[dof],
                frictionloss: model.dof_frictionloss()[dof],
                armature: model.dof_armature()[dof],
            })
        })
        .collect()
}

/// Named actuators, in id order.
pub fn actuators(model: &MjModel) -> Vec<ActuatorInfo> {
    (0..model.ffi().nu as usize)
        .filter_map(|a| {
            let joint = (model.actuator_trntype()[a] == mjtTrn::mjTRN_JOINT)
                .then(|| model.actuator_trnid()[a][0])
                .filter(|j| *j >= 0)
                .map(|j| j as usize);
            named(model, ObjKind::Actuator, a).map(|name| ActuatorInfo {
                name,
                id: a,
                joint,
                gear: model.actuator_gear()[a][0],
                gain: model.actuator_gainprm()[a][0],
                bias: if model.actuator_biastype()[a] == mjtBias::mjBIAS_AFFINE {
                    let b = model.actuator_biasprm()[a];
                    [b[0], b[1], b[2]]
                } else {
                    [0.0; 3]
                },
            })
        })
        .collect()
}

/// Named bodies with positive mass (the world excluded), in id order.
pub fn bodies(model: &MjModel) -> Vec<BodyInfo> {
    (1..model.ffi().nbody as usize)
        .filter(|&b| model.body_mass()[b] > 0.0)
        .filter_map(|b| {
            named(model, ObjKind::Body, b).map(|name| BodyInfo {
                name,
                id: b,
                mass: model.body_mass()[b],
            })
        })
        .collect()
}

/// Named geoms with a non-zero contype or conaffinity, in id order.
pub fn colliding_geoms(model: &MjModel) -> Vec<GeomInfo> {
    (0..model.ffi().ngeom as usize)
        .filter(|&g| model.geom_contype()[g] != 0 || model.geom_conaffinity()[g] != 0)
        .filter_map(|g| {
            named(model, ObjKind::Geom, g).map(|name| GeomInfo {
                name,
                id: g,
                friction: model.geom_friction()[g][0],
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Scene;

    #[test]
    fn gap_push_elements_are_listed_with_their_nominal_values() {
        let scene = Scene::load("gap_push_v1").expect("scene");
        let m = &scene.model;
        let j: Vec<String> = joints(m).into_iter().map(|j| j.name).collect();
        assert_eq!(j, ["shoulder", "elbow", "puck_x", "puck_y", "puck_z"]);
        let a = actuators(m);
        assert_eq!(a.len(), 2);
        assert_eq!(a[1].joint, Some(1));
        assert_eq!((a[1].gear, a[1].gain), (1.0, 1.0));
        assert!((joints(m)[0].damping - 0.1).abs() < 1e-12);
        let g: Vec<String> = colliding_geoms(m).into_iter().map(|g| g.name).collect();
        assert_eq!(g, ["table", "tip", "puck"]);
        let b: Vec<String> = bodies(m).into_iter().map(|b| b.name).collect();
        assert_eq!(b, ["link1", "link2", "puck"]);
    }
}
