//! Parameter overrides ("effects"): named changes to an MJCF model's physical parameters,
//! applied to one env instance's private copy of the model. Domain randomisation (SimOpt,
//! thesis ch. 7) and sim-to-real gap diagnosis build on these. Four appearance parameters
//! (geom and material colours, light colour, camera placement) change only what a camera
//! sees; the multi-view TCN data generator (closedloop-tcn) randomises nuisance factors
//! with them.
//!
//! Text form, as on the command line: `<param>:<object>=<value>[,<value>...]`, e.g.
//! `joint.damping:joint0=0.05`, `geom.friction:block=0.5,0.005,0.0001`,
//! `actuator.gain:gripper=80`. Values are absolute and in SI units (N·s/m or N·m·s/rad for
//! damping, N or N·m for frictionloss, kg or kg·m² for armature, kg for mass, MuJoCo's
//! (timeconst s, dampratio) for solref, m for a body position in its parent frame).
//!
//! What it does not do: change sizes or topology (add bodies, joints or contacts).

use crate::SimError;
use crate::probe::{ObjKind, lookup};
use mujoco_rs::mujoco_c::mjtBias;
use mujoco_rs::prelude::{MjData, MjModel};
use serde::{Deserialize, Serialize};
use std::fmt;

/// Which physical parameter an override sets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Param {
    /// Viscous damping of every dof of a joint.
    #[serde(rename = "joint.damping")]
    JointDamping,
    /// Dry (Coulomb) friction loss of every dof of a joint.
    #[serde(rename = "joint.frictionloss")]
    JointFrictionloss,
    /// Armature (reflected rotor inertia) of every dof of a joint.
    #[serde(rename = "joint.armature")]
    JointArmature,
    /// Spring stiffness of a joint.
    #[serde(rename = "joint.stiffness")]
    JointStiffness,
    /// Actuator gain `gainprm[0]` (for position servos the matching bias term moves with it).
    #[serde(rename = "actuator.gain")]
    ActuatorGain,
    /// Symmetric limit |force| ≤ v of an actuator's force (in the actuator's own units,
    /// before the gear), turning its force limiting on (a saturating motor).
    #[serde(rename = "actuator.forcelimit")]
    ActuatorForceLimit,
    /// Body mass; the inertia tensor is scaled by the same ratio (same shape, new density).
    #[serde(rename = "body.mass")]
    BodyMass,
    /// Geom friction (sliding[, torsional[, rolling]]).
    #[serde(rename = "geom.friction")]
    GeomFriction,
    /// Geom contact solref (timeconst, dampratio).
    #[serde(rename = "geom.solref")]
    GeomSolref,
    /// Body position in its parent's frame (x, y, z in m), e.g. where a cabinet stands.
    #[serde(rename = "body.pos")]
    BodyPos,
    /// Geom colour (r, g, b, a in [0, 1]); shown where the geom has no material.
    #[serde(rename = "geom.rgba")]
    GeomRgba,
    /// Material colour (r, g, b, a in [0, 1]), multiplying its texture.
    #[serde(rename = "material.rgba")]
    MaterialRgba,
    /// Diffuse colour of a light (r, g, b ≥ 0).
    #[serde(rename = "light.diffuse")]
    LightDiffuse,
    /// Camera position in its body's frame (x, y, z in m).
    #[serde(rename = "camera.pos")]
    CameraPos,
}

impl Param {
    /// Every parameter, in a fixed order.
    pub const ALL: [Param; 14] = [
        Param::JointDamping,
        Param::JointFrictionloss,
        Param::JointArmature,
        Param::JointStiffness,
        Param::ActuatorGain,
        Param::ActuatorForceLimit,
        Param::BodyMass,
        Param::GeomFriction,
        Param::GeomSolref,
        Param::BodyPos,
        Param::GeomRgba,
        Param::MaterialRgba,
        Param::LightDiffuse,
        Param::CameraPos,
    ];

    /// The text name (`joint.damping`).
    pub fn label(self) -> &'static str {
        match self {
            Param::JointDamping => "joint.damping",
            Param::JointFrictionloss => "joint.frictionloss",
            Param::JointArmature => "joint.armature",
            Param::JointStiffness => "joint.stiffness",
            Param::ActuatorGain => "actuator.gain",
            Param::ActuatorForceLimit => "actuator.forcelimit",
            Param::BodyMass => "body.mass",
            Param::GeomFriction => "geom.friction",
            Param::GeomSolref => "geom.solref",
            Param::BodyPos => "body.pos",
            Param::GeomRgba => "geom.rgba",
            Param::MaterialRgba => "material.rgba",
            Param::LightDiffuse => "light.diffuse",
            Param::CameraPos => "camera.pos",
        }
    }

    /// The kind of MJCF object the parameter belongs to.
    pub fn object_kind(self) -> ObjKind {
        match self {
            Param::JointDamping
            | Param::JointFrictionloss
            | Param::JointArmature
            | Param::JointStiffness => ObjKind::Joint,
            Param::ActuatorGain | Param::ActuatorForceLimit => ObjKind::Actuator,
            Param::BodyMass | Param::BodyPos => ObjKind::Body,
            Param::GeomFriction | Param::GeomSolref | Param::GeomRgba => ObjKind::Geom,
            Param::MaterialRgba => ObjKind::Material,
            Param::LightDiffuse => ObjKind::Light,
            Param::CameraPos => ObjKind::Camera,
        }
    }

    fn arity(self) -> std::ops::RangeInclusive<usize> {
        match self {
            Param::GeomFriction => 1..=3,
            Param::GeomSolref => 2..=2,
            Param::BodyPos | Param::LightDiffuse | Param::CameraPos => 3..=3,
            Param::GeomRgba | Param::MaterialRgba => 4..=4,
            _ => 1..=1,
        }
    }
}

/// One parameter change on one named object.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Override {
    /// The parameter.
    pub param: Param,
    /// The MJCF name of the joint, actuator, body or geom.
    pub object: String,
    /// The new value(s).
    pub value: Vec<f64>,
}

impl fmt::Display for Override {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let v: Vec<String> = self.value.iter().map(|x| format!("{x}")).collect();
        write!(f, "{}:{}={}", self.param.label(), self.object, v.join(","))
    }
}

impl std::str::FromStr for Override {
    type Err = SimError;

    fn from_str(spec: &str) -> Result<Self, SimError> {
        let bad = |reason: String| SimError::BadSpec {
            what: "override",
            spec: spec.into(),
            reason,
        };
        let (lhs, rhs) = spec
            .split_once('=')
            .ok_or_else(|| bad("expected <param>:<object>=<value>".into()))?;
        let (p, object) = lhs
            .split_once(':')
            .ok_or_else(|| bad("expected <param>:<object> before '='".into()))?;
        let param = Param::ALL
            .into_iter()
            .find(|x| x.label() == p)
            .ok_or_else(|| {
                bad(format!(
                    "unknown parameter '{p}' (known: {})",
                    Param::ALL.map(Param::label).join(", ")
                ))
            })?;
        let value = rhs
            .split(',')
            .map(|t| {
                t.trim()
                    .parse::<f64>()
                    .map_err(|_| bad(format!("'{t}' is not a number")))
            })
            .collect::<Result<Vec<_>, _>>()?;
        if object.is_empty() {
            return Err(bad("empty object name".into()));
        }
        Ok(Self {
            param,
            object: object.to_string(),
            value,
        })
    }
}

impl Override {
    /// Checks the value's arity and range, independent of any model.
    pub fn validate(&self) -> Result<(), SimError> {
        let target = self.to_string();
        let invalid = |reason: String| SimError::InvalidValue {
            target: target.clone(),
            reason,
        };
        if !self.param.arity().contains(&self.value.len()) {
            return Err(invalid(format!(
                "expects {:?} values, got {}",
                self.param.arity(),
                self.value.len()
            )));
        }
        if let Some(v) = self.value.iter().find(|v| !v.is_finite()) {
            return Err(invalid(format!("{v} is not finite")));
        }
        let nonneg = self.value.iter().all(|v| *v >= 0.0);
        match self.param {
            Param::BodyMass if self.value[0] <= 0.0 => Err(invalid("mass must be positive".into())),
            Param::ActuatorForceLimit if self.value[0] <= 0.0 => {
                Err(invalid("a force limit must be positive".into()))
            }
            Param::GeomSolref if self.value[0] <= 0.0 => {
                Err(invalid("solref timeconst must be positive".into()))
            }
            Param::ActuatorGain | Param::BodyPos | Param::CameraPos => Ok(()),
            Param::GeomRgba | Param::MaterialRgba if self.value.iter().any(|v| *v > 1.0) => {
                Err(invalid("colour components must lie in [0, 1]".into()))
            }
            _ if !nonneg => Err(invalid("must be non-negative".into())),
            _ => Ok(()),
        }
    }

    /// Applies the override to `model` (call [`apply_all`] to also refresh derived constants).
    pub fn apply(&self, model: &mut MjModel) -> Result<(), SimError> {
        self.validate()?;
        let id = lookup(model, self.param.object_kind(), &self.object)?;
        let v = &self.value;
        match self.param {
            Param::JointDamping | Param::JointFrictionloss | Param::JointArmature => {
                let (adr, n) = joint_dofs(model, id);
                let field = match self.param {
                    Param::JointDamping => model.dof_damping_mut(),
                    Param::JointFrictionloss => model.dof_frictionloss_mut(),
                    _ => model.dof_armature_mut(),
                };
                field[adr..adr + n].iter_mut().for_each(|x| *x = v[0]);
            }
            Param::JointStiffness => model.jnt_stiffness_mut()[id] = v[0],
            Param::ActuatorGain => set_actuator_gain(model, id, v[0]),
            Param::ActuatorForceLimit => {
                model.actuator_forcelimited_mut()[id] = true;
                model.actuator_forcerange_mut()[id] = [-v[0], v[0]];
            }
            Param::BodyMass => {
                let old = model.body_mass()[id];
                let ratio = if old > 0.0 { v[0] / old } else { 1.0 };
                model.body_mass_mut()[id] = v[0];
                model.body_inertia_mut()[id]
                    .iter_mut()
                    .for_each(|x| *x *= ratio);
            }
            Param::GeomFriction => {
                let f = &mut model.geom_friction_mut()[id];
                f[..v.len()].copy_from_slice(v);
            }
            Param::GeomSolref => model.geom_solref_mut()[id].copy_from_slice(v),
            Param::BodyPos => model.body_pos_mut()[id].copy_from_slice(v),
            Param::GeomRgba => model.geom_rgba_mut()[id] = [0, 1, 2, 3].map(|i| v[i] as f32),
            Param::MaterialRgba => model.mat_rgba_mut()[id] = [0, 1, 2, 3].map(|i| v[i] as f32),
            Param::LightDiffuse => model.light_diffuse_mut()[id] = [0, 1, 2].map(|i| v[i] as f32),
            Param::CameraPos => model.cam_pos_mut()[id].copy_from_slice(v),
        }
        Ok(())
    }

    /// Reads the model's current value of this override's parameter and object.
    pub fn current(&self, model: &MjModel) -> Result<Vec<f64>, SimError> {
        let id = lookup(model, self.param.object_kind(), &self.object)?;
        Ok(match self.param {
            Param::JointDamping => vec![model.dof_damping()[joint_dofs(model, id).0]],
            Param::JointFrictionloss => vec![model.dof_frictionloss()[joint_dofs(model, id).0]],
            Param::JointArmature => vec![model.dof_armature()[joint_dofs(model, id).0]],
            Param::JointStiffness => vec![model.jnt_stiffness()[id]],
            Param::ActuatorGain => vec![model.actuator_gainprm()[id][0]],
            // The largest magnitude the range allows; infinite when not force-limited.
            Param::ActuatorForceLimit => vec![if model.actuator_forcelimited()[id] {
                let r = model.actuator_forcerange()[id];
                r[0].abs().max(r[1].abs())
            } else {
                f64::INFINITY
            }],
            Param::BodyMass => vec![model.body_mass()[id]],
            Param::GeomFriction => model.geom_friction()[id].to_vec(),
            Param::GeomSolref => model.geom_solref()[id].to_vec(),
            Param::BodyPos => model.body_pos()[id].to_vec(),
            Param::GeomRgba => model.geom_rgba()[id].map(f64::from).to_vec(),
            Param::MaterialRgba => model.mat_rgba()[id].map(f64::from).to_vec(),
            Param::LightDiffuse => model.light_diffuse()[id].map(f64::from).to_vec(),
            Param::CameraPos => model.cam_pos()[id].to_vec(),
        })
    }
}

fn joint_dofs(model: &MjModel, joint: usize) -> (usize, usize) {
    let adr = model.jnt_dofadr()[joint] as usize;
    let end = (0..model.ffi().njnt as usize)
        .map(|j| model.jnt_dofadr()[j] as usize)
        .filter(|a| *a > adr)
        .min()
        .unwrap_or(model.ffi().nv as usize);
    (adr, end - adr)
}

#[allow(unsafe_code)]
fn set_actuator_gain(model: &mut MjModel, id: usize, gain: f64) {
    let old = model.actuator_gainprm()[id][0];
    let servo = model.actuator_biastype()[id] == mjtBias::mjBIAS_AFFINE
        && model.actuator_biasprm()[id][1] == -old;
    // SAFETY: this writes one finite float into the gain-parameter table; it changes no size,
    // address or type, so every MuJoCo invariant on the model is kept.
    unsafe { model.actuator_gainprm_mut()[id][0] = gain };
    if servo {
        model.actuator_biasprm_mut()[id][1] = -gain;
    }
}

/// Applies every override in order, then recomputes MuJoCo's derived constants
/// (`mj_setConst`), so that masses and inertias stay consistent.
pub fn apply_all(model: &mut MjModel, overrides: &[Override]) -> Result<(), SimError> {
    if overrides.is_empty() {
        return Ok(());
    }
    for o in overrides {
        o.apply(model)?;
    }
    MjData::new(&mut *model).set_const();
    Ok(())
}

#[cfg(test)]
mod tests;
