//! Hypotheses of the gap diagnosis — effect candidates with values — and how one becomes
//! the model overrides plus the [`Runtime`] effects that [`super::shoot`] applies. It
//! does not choose or score hypotheses ([`super::fit`], [`super::select`] do).

use super::effects::{Candidate, Effect};
use super::shoot::Runtime;
use closedloop_sim::overrides::Param;
use closedloop_sim::{Override, Scene};

/// A hypothesis: candidates with values.
pub type Hypothesis<'a> = [(&'a Candidate, f64)];

/// The model overrides and runtime effects of a hypothesis, for a scene with `nobs`
/// observed dimensions.
pub fn realize(scene: &Scene, nobs: usize, h: &Hypothesis<'_>) -> (Vec<Override>, Runtime) {
    let mut rt = Runtime::none(scene.model.ffi().nu as usize, nobs);
    let mut ov = Vec::new();
    for (c, v) in h {
        let v = *v;
        for e in &c.elements {
            let (param, value) = match c.effect {
                Effect::ActuatorDelay => {
                    rt.actuator_delay_s[e.index] = v.max(0.0);
                    continue;
                }
                Effect::ActuatorDeadzone => {
                    rt.deadzone[e.index] = v.max(0.0);
                    continue;
                }
                Effect::SensorBias => {
                    rt.sensor_bias[e.index] = v;
                    continue;
                }
                Effect::SensorDelay => {
                    rt.sensor_delay_s[e.index] = v.max(0.0);
                    continue;
                }
                Effect::ActuatorGain => (Param::ActuatorGain, e.base * v),
                Effect::ActuatorSaturation => (Param::ActuatorForceLimit, v / e.base),
                Effect::JointFriction => (Param::JointFrictionloss, v),
                Effect::JointDamping => (Param::JointDamping, v),
                Effect::JointArmature => (Param::JointArmature, v),
                Effect::BodyMass => (Param::BodyMass, e.base * v),
                Effect::ContactFriction => (Param::GeomFriction, v),
            };
            ov.push(Override {
                param,
                object: e.name.clone(),
                value: vec![value],
            });
        }
    }
    (ov, rt)
}
