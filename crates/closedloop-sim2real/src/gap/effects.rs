//! The effect library of the gap diagnosis: eleven named unmodelled effects, the elements
//! of a scene each can sit on (one element or `all`), and each candidate's search space.
//!
//! Values are in SI units. `actuator_gain` and `body_mass` are scales (real = value ×
//! nominal); `joint_friction`, `joint_damping`, `joint_armature`, `actuator_saturation`
//! (|gear × force| ≤ value) and `contact_friction` (sliding coefficient) are the real
//! system's totals; `actuator_deadzone` is in command units (|u| ≤ d gives 0, otherwise
//! u − sign(u)·d); delays are in seconds; `sensor_bias` in the observation's unit.
//!
//! Each candidate also carries its search space — bounds, linear or log coordinate and a
//! coarse screening grid — scaled from the scene's nominal values and from the recorded
//! data itself (command sizes, joint speeds, observation spreads), never from a table of
//! known scenes. See [`super::scales`] for those statistics, and [`super::hypothesis`] for
//! how candidates with values become overrides and runtime effects.

use super::scales::DataScales;
use closedloop_sim::Scene;
use closedloop_sim::elements::{self, ActuatorInfo};
use serde::{Deserialize, Serialize};

/// One effect of the library.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Effect {
    /// Commands take effect this many seconds late.
    ActuatorDelay,
    /// The actuator's gain is this scale of the nominal.
    ActuatorGain,
    /// Commands with |u| ≤ value do nothing; larger ones lose value.
    ActuatorDeadzone,
    /// |gear × actuator force| is limited to value.
    ActuatorSaturation,
    /// Total Coulomb friction loss of a joint.
    JointFriction,
    /// Total viscous damping of a joint.
    JointDamping,
    /// Total armature of a joint.
    JointArmature,
    /// Body mass (and inertia) scale.
    BodyMass,
    /// Total sliding friction coefficient of a geom.
    ContactFriction,
    /// The sensor reads this much too high.
    SensorBias,
    /// The sensor reads its value from this many seconds ago.
    SensorDelay,
}

impl Effect {
    /// Every effect, in the library's order.
    pub const ALL: [Effect; 11] = [
        Effect::ActuatorDelay,
        Effect::ActuatorGain,
        Effect::ActuatorDeadzone,
        Effect::ActuatorSaturation,
        Effect::JointFriction,
        Effect::JointDamping,
        Effect::JointArmature,
        Effect::BodyMass,
        Effect::ContactFriction,
        Effect::SensorBias,
        Effect::SensorDelay,
    ];

    /// The library name (`joint_friction`).
    pub fn name(self) -> &'static str {
        match self {
            Effect::ActuatorDelay => "actuator_delay",
            Effect::ActuatorGain => "actuator_gain",
            Effect::ActuatorDeadzone => "actuator_deadzone",
            Effect::ActuatorSaturation => "actuator_saturation",
            Effect::JointFriction => "joint_friction",
            Effect::JointDamping => "joint_damping",
            Effect::JointArmature => "joint_armature",
            Effect::BodyMass => "body_mass",
            Effect::ContactFriction => "contact_friction",
            Effect::SensorBias => "sensor_bias",
            Effect::SensorDelay => "sensor_delay",
        }
    }

    /// Parses a library name.
    pub fn parse(name: &str) -> Option<Effect> {
        Effect::ALL.into_iter().find(|e| e.name() == name)
    }

    /// Whether the effect lives outside the MJCF model (command delay and deadzone,
    /// sensor bias and delay): a patched scene cannot hold it.
    pub fn is_runtime(self) -> bool {
        matches!(
            self,
            Effect::ActuatorDelay
                | Effect::ActuatorDeadzone
                | Effect::SensorBias
                | Effect::SensorDelay
        )
    }

    /// The value's unit, for reports.
    pub fn unit(self) -> &'static str {
        match self {
            Effect::ActuatorDelay | Effect::SensorDelay => "s",
            Effect::ActuatorGain | Effect::BodyMass => "× nominal",
            Effect::ActuatorDeadzone => "command units",
            Effect::ActuatorSaturation | Effect::JointFriction => "N·m (N on slides)",
            Effect::JointDamping => "N·m·s/rad (N·s/m on slides)",
            Effect::JointArmature => "kg·m² (kg on slides)",
            Effect::ContactFriction => "1",
            Effect::SensorBias => "observation unit",
        }
    }
}

/// How a candidate's value is searched.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Coord {
    /// The value itself.
    Linear,
    /// Its natural logarithm (positive values spanning decades).
    Log,
}

impl Coord {
    /// Value → search coordinate.
    pub fn to_x(self, v: f64) -> f64 {
        match self {
            Coord::Linear => v,
            Coord::Log => v.max(1e-300).ln(),
        }
    }

    /// Search coordinate → value.
    pub fn to_v(self, x: f64) -> f64 {
        match self {
            Coord::Linear => x,
            Coord::Log => x.exp(),
        }
    }
}

/// One element a candidate acts on.
#[derive(Debug, Clone, PartialEq)]
pub struct Element {
    /// Joint, actuator, body or geom id, or observation index.
    pub index: usize,
    /// Its MJCF (or observation) name.
    pub name: String,
    /// The nominal quantity a scale or limit is taken against: the actuator's gain
    /// (`actuator_gain`), |gear| (`actuator_saturation`), the body's mass (`body_mass`);
    /// unused (1) otherwise.
    pub base: f64,
}

/// One effect on one target, with its search space.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Candidate {
    /// The effect.
    pub effect: Effect,
    /// MJCF element name, observation name, or `all`.
    pub target: String,
    /// The elements it acts on (one, or all of `all`'s).
    #[serde(skip)]
    pub elements: Vec<Element>,
    /// The value that reproduces the nominal model (mean over `all`'s elements).
    pub nominal: f64,
    /// Smallest and largest value searched.
    pub bounds: (f64, f64),
    /// Search coordinate.
    pub coord: Coord,
    /// Screening values.
    pub grid: Vec<f64>,
}

impl Candidate {
    /// `effect:target`, as in reports.
    pub fn label(&self) -> String {
        format!("{}:{}", self.effect.name(), self.target)
    }

    /// `v` clamped to the bounds.
    pub fn clamp(&self, v: f64) -> f64 {
        v.clamp(self.bounds.0, self.bounds.1)
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return 1.0;
    }
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// An element with the nominal value and physical scale its search space is built from.
struct Item {
    element: Element,
    nominal: f64,
    scale: f64,
}

fn item(index: usize, name: &str, base: f64, nominal: f64, scale: f64) -> Item {
    Item {
        element: Element {
            index,
            name: name.to_string(),
            base,
        },
        nominal,
        scale,
    }
}

/// Adds one candidate per element and one for `all` (when there are several elements).
fn per_element(
    out: &mut Vec<Candidate>,
    effect: Effect,
    items: &[Item],
    make: &dyn Fn(f64, f64) -> ((f64, f64), Coord, Vec<f64>),
) {
    let mut push = |target: String, elements: Vec<Element>, nominal: f64, scale: f64| {
        let (bounds, coord, grid) = make(nominal, scale);
        out.push(Candidate {
            effect,
            target,
            elements,
            nominal,
            bounds,
            coord,
            grid,
        });
    };
    for i in items {
        push(
            i.element.name.clone(),
            vec![i.element.clone()],
            i.nominal,
            i.scale,
        );
    }
    if items.len() > 1 {
        let nominal = items.iter().map(|i| i.nominal).sum::<f64>() / items.len() as f64;
        let scale = median(items.iter().map(|i| i.scale).collect());
        let all = items.iter().map(|i| i.element.clone()).collect();
        push("all".into(), all, nominal, scale);
    }
}

/// Every candidate the scene and data admit, in library order.
pub fn catalog(scene: &Scene, names: &[String], sc: &DataScales) -> Vec<Candidate> {
    let m = &scene.model;
    let acts = elements::actuators(m);
    let joints = elements::joints(m);
    let mut out = Vec::new();
    // (base, nominal, scale) per actuator.
    let a_items = |f: &dyn Fn(&ActuatorInfo) -> (f64, f64, f64)| -> Vec<Item> {
        acts.iter()
            .map(|a| {
                let (b, n, s) = f(a);
                item(a.id, &a.name, b, n, s)
            })
            .collect()
    };
    let delay = |_: f64, _: f64| ((0.0, 0.25), Coord::Linear, vec![0.01, 0.02, 0.04, 0.08]);
    let scale = |_: f64, _: f64| ((0.1, 10.0), Coord::Log, vec![0.5, 0.7, 1.4, 2.0]);
    per_element(
        &mut out,
        Effect::ActuatorDelay,
        &a_items(&|_| (1.0, 0.0, 1.0)),
        &delay,
    );
    per_element(
        &mut out,
        Effect::ActuatorGain,
        &a_items(&|a| (a.gain, 1.0, 1.0)),
        &scale,
    );
    per_element(
        &mut out,
        Effect::ActuatorDeadzone,
        &a_items(&|a| (1.0, 0.0, sc.command_rms[a.id])),
        &|_, s| {
            let g = [0.05, 0.15, 0.4, 0.8].map(|k| k * s).to_vec();
            ((1e-4 * s, 2.0 * s), Coord::Log, g)
        },
    );
    per_element(
        &mut out,
        Effect::ActuatorSaturation,
        &a_items(&|a| (a.gear.abs().max(1e-12), f64::INFINITY, sc.force_max[a.id])),
        &|_, s| {
            let g = [0.9, 0.7, 0.5, 0.3].map(|k| k * s).to_vec();
            ((0.02 * s, 1.5 * s), Coord::Log, g)
        },
    );
    // (nominal, scale) per joint.
    let j_items = |f: &dyn Fn(usize) -> (f64, f64)| -> Vec<Item> {
        joints
            .iter()
            .enumerate()
            .map(|(k, j)| {
                let (n, s) = f(k);
                item(j.id, &j.name, 1.0, n, s)
            })
            .collect()
    };
    // Totals: the nominal plus multiples of a physical scale, searched in log space.
    let total = |n: f64, s: f64| {
        let mut g: Vec<f64> = if n > 0.0 { vec![0.3 * n] } else { vec![] };
        g.extend([0.01, 0.03, 0.1, 0.3, 1.0].map(|k| n + k * s));
        ((1e-4 * s, 10.0 * (n + s)), Coord::Log, g)
    };
    let (tau, vel, acc) = (&sc.joint_force, &sc.joint_speed, &sc.joint_accel);
    per_element(
        &mut out,
        Effect::JointFriction,
        &j_items(&|k| (joints[k].frictionloss, tau[k])),
        &total,
    );
    per_element(
        &mut out,
        Effect::JointDamping,
        &j_items(&|k| (joints[k].damping, tau[k] / vel[k])),
        &total,
    );
    per_element(
        &mut out,
        Effect::JointArmature,
        &j_items(&|k| (joints[k].armature, tau[k] / acc[k])),
        &total,
    );
    let bodies: Vec<Item> = elements::bodies(m)
        .iter()
        .map(|b| item(b.id, &b.name, b.mass, 1.0, 1.0))
        .collect();
    per_element(&mut out, Effect::BodyMass, &bodies, &scale);
    let geoms: Vec<Item> = elements::colliding_geoms(m)
        .iter()
        .map(|g| item(g.id, &g.name, 1.0, g.friction, g.friction))
        .collect();
    per_element(&mut out, Effect::ContactFriction, &geoms, &|n, _| {
        let g = [0.3, 0.6, 1.6, 2.5].map(|k| k * n.max(0.05)).to_vec();
        ((0.01, 3.0), Coord::Log, g)
    });
    let dims: Vec<Item> = names
        .iter()
        .enumerate()
        .map(|(k, n)| item(k, n, 1.0, 0.0, sc.obs_spread[k]))
        .collect();
    per_element(&mut out, Effect::SensorBias, &dims, &|_, s| {
        let g = [-0.1, -0.03, 0.03, 0.1].map(|k| k * s).to_vec();
        ((-0.5 * s, 0.5 * s), Coord::Linear, g)
    });
    per_element(&mut out, Effect::SensorDelay, &dims, &delay);
    out
}

/// The candidate for `effect` on `target` in `cands`.
pub fn find<'c>(cands: &'c [Candidate], effect: Effect, target: &str) -> Option<&'c Candidate> {
    cands
        .iter()
        .find(|c| c.effect == effect && c.target == target)
}
