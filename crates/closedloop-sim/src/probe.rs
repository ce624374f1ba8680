//! Named reads of the simulator state. A probe name says which MJCF object and coordinate a
//! number comes from; the same names label dataset features and env observations:
//!
//! | name | value |
//! |---|---|
//! | `qpos:<joint>` / `qpos:<joint>:<i>` | joint position (i-th coordinate for free/ball joints) |
//! | `qvel:<joint>` / `qvel:<joint>:<i>` | joint velocity |
//! | `sensor:<sensor>` / `sensor:<sensor>:<i>` | sensor output (component i of a multi-d sensor) |
//! | `body:<body>:x\|y\|z` | body frame position in the world (mocap bodies included) |
//! | `site:<site>:x\|y\|z` | site position in the world |
//! | `ctrl:<actuator>` | actuator control |
//! | `rel:<body\|site>:<a>:<body\|site>:<b>:x\|y\|z` | position of `a` minus position of `b` (Gym's fingertip − target) |
//! | `cos:qpos:<joint>` / `sin:qpos:<joint>` | cosine / sine of a joint position (Gym's unbounded angles) |
//! | `fd:<probe>` | the probe's change over the last control step / dt (env observations only; 0 at reset) |

use crate::SimError;
use derived::{Point, parse_rel, parse_trig};
use mujoco_rs::mujoco_c::mjtJoint;
use mujoco_rs::prelude::{MjData, MjModel, MjtObjBase};
use mujoco_rs::wrappers::mj_model::traits::ModelType;

/// The kinds of named MJCF objects the probes and overrides refer to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ObjKind {
    /// `<joint>`
    Joint,
    /// `<body>`
    Body,
    /// `<site>`
    Site,
    /// `<geom>`
    Geom,
    /// `<camera>`
    Camera,
    /// `<sensor>` children
    Sensor,
    /// `<actuator>` children
    Actuator,
    /// `<equality>` children
    Equality,
    /// `<light>`
    Light,
    /// `<material>`
    Material,
}

impl ObjKind {
    pub(crate) fn obj(self) -> MjtObjBase {
        match self {
            ObjKind::Joint => MjtObjBase::mjOBJ_JOINT,
            ObjKind::Body => MjtObjBase::mjOBJ_BODY,
            ObjKind::Site => MjtObjBase::mjOBJ_SITE,
            ObjKind::Geom => MjtObjBase::mjOBJ_GEOM,
            ObjKind::Camera => MjtObjBase::mjOBJ_CAMERA,
            ObjKind::Sensor => MjtObjBase::mjOBJ_SENSOR,
            ObjKind::Actuator => MjtObjBase::mjOBJ_ACTUATOR,
            ObjKind::Equality => MjtObjBase::mjOBJ_EQUALITY,
            ObjKind::Light => MjtObjBase::mjOBJ_LIGHT,
            ObjKind::Material => MjtObjBase::mjOBJ_MATERIAL,
        }
    }

    /// The MJCF element name.
    pub fn label(self) -> &'static str {
        match self {
            ObjKind::Joint => "joint",
            ObjKind::Body => "body",
            ObjKind::Site => "site",
            ObjKind::Geom => "geom",
            ObjKind::Camera => "camera",
            ObjKind::Sensor => "sensor",
            ObjKind::Actuator => "actuator",
            ObjKind::Equality => "equality",
            ObjKind::Light => "light",
            ObjKind::Material => "material",
        }
    }

    fn count(self, m: &MjModel) -> usize {
        let f = m.ffi();
        (match self {
            ObjKind::Joint => f.njnt,
            ObjKind::Body => f.nbody,
            ObjKind::Site => f.nsite,
            ObjKind::Geom => f.ngeom,
            ObjKind::Camera => f.ncam,
            ObjKind::Sensor => f.nsensor,
            ObjKind::Actuator => f.nu,
            ObjKind::Equality => f.neq,
            ObjKind::Light => f.nlight,
            ObjKind::Material => f.nmat,
        }) as usize
    }
}

/// All names of objects of `kind` in the model, in id order (unnamed objects skipped).
pub fn names(model: &MjModel, kind: ObjKind) -> Vec<String> {
    (0..kind.count(model))
        .filter_map(|i| {
            model
                .id_to_name(kind.obj(), i)
                .filter(|n| !n.is_empty())
                .map(str::to_string)
        })
        .collect()
}

/// A mocap body by name: (body id, mocap index); an error if the body is not mocap (tasks
/// move their targets, goals and robot bases as mocap bodies).
pub fn lookup_mocap(model: &MjModel, name: &str) -> Result<(usize, usize), SimError> {
    let body = lookup(model, ObjKind::Body, name)?;
    let mocap = model.body_mocapid()[body];
    if mocap < 0 {
        return Err(SimError::InvalidValue {
            target: format!("body {name}"),
            reason: "must be a mocap body".into(),
        });
    }
    Ok((body, mocap as usize))
}

/// The id of the object of `kind` called `name`, or an error listing the names there are.
pub fn lookup(model: &MjModel, kind: ObjKind, name: &str) -> Result<usize, SimError> {
    if name.contains('\0') {
        return Err(SimError::BadSpec {
            what: "name",
            spec: name.escape_debug().to_string(),
            reason: "contains NUL".into(),
        });
    }
    model
        .name_to_id(kind.obj(), name)
        .ok_or_else(|| SimError::UnknownName {
            kind: kind.label(),
            name: name.to_string(),
            model: model_name(model),
            available: {
                let all = names(model, kind);
                if all.is_empty() {
                    "none".into()
                } else {
                    all.join(", ")
                }
            },
        })
}

/// The model's name (`<mujoco model=..>`): the first entry of MuJoCo's names blob.
pub fn model_name(model: &MjModel) -> String {
    let bytes: Vec<u8> = model
        .names()
        .iter()
        .take_while(|c| **c != 0)
        .map(|c| *c as u8)
        .collect();
    String::from_utf8_lossy(&bytes).into_owned()
}

mod derived;

/// Where a probe reads from.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Source {
    Qpos(usize),
    Qvel(usize),
    Sensor(usize),
    BodyPos(usize, usize),
    SitePos(usize, usize),
    Ctrl(usize),
    /// Point `a` minus point `b` along an axis.
    Rel(Point, Point, usize),
    /// cos (false) or sin (true) of a qpos address.
    Trig(bool, usize),
}

/// A resolved, named read of one scalar of the simulator state.
#[derive(Debug, Clone, PartialEq)]
pub struct Probe {
    /// The probe's name (`qpos:joint0`).
    pub name: String,
    source: Source,
}

fn axis(spec: &str, s: Option<&str>) -> Result<usize, SimError> {
    match s {
        Some("x") => Ok(0),
        Some("y") => Ok(1),
        Some("z") => Ok(2),
        _ => Err(SimError::BadSpec {
            what: "probe",
            spec: spec.into(),
            reason: "expected a coordinate :x, :y or :z".into(),
        }),
    }
}

fn index(spec: &str, s: Option<&str>, len: usize) -> Result<usize, SimError> {
    let i = match s {
        None if len == 1 => 0,
        None => {
            return Err(SimError::BadSpec {
                what: "probe",
                spec: spec.into(),
                reason: format!("object has {len} components; add :<index>"),
            });
        }
        Some(t) => t.parse::<usize>().map_err(|_| SimError::BadSpec {
            what: "probe",
            spec: spec.into(),
            reason: format!("'{t}' is not an index"),
        })?,
    };
    if i >= len {
        return Err(SimError::BadSpec {
            what: "probe",
            spec: spec.into(),
            reason: format!("index {i} out of range 0..{len}"),
        });
    }
    Ok(i)
}

pub(crate) fn joint_width(model: &MjModel, j: usize, vel: bool) -> usize {
    match model.jnt_type()[j] {
        mjtJoint::mjJNT_FREE => {
            if vel {
                6
            } else {
                7
            }
        }
        mjtJoint::mjJNT_BALL => {
            if vel {
                3
            } else {
                4
            }
        }
        _ => 1,
    }
}

impl Probe {
    /// Parses and resolves a probe name against `model`.
    pub fn parse(model: &MjModel, spec: &str) -> Result<Self, SimError> {
        let derived = if let Some(rest) = spec.strip_prefix("rel:") {
            Some(parse_rel(model, spec, rest)?)
        } else if let Some(inner) = spec.strip_prefix("cos:") {
            Some(parse_trig(model, spec, false, inner)?)
        } else if let Some(inner) = spec.strip_prefix("sin:") {
            Some(parse_trig(model, spec, true, inner)?)
        } else {
            None
        };
        if let Some(source) = derived {
            return Ok(Self {
                name: spec.to_string(),
                source,
            });
        }
        let mut parts = spec.splitn(3, ':');
        let (kind, name, rest) = (parts.next().unwrap_or(""), parts.next(), parts.next());
        let name = name
            .filter(|n| !n.is_empty())
            .ok_or_else(|| SimError::BadSpec {
                what: "probe",
                spec: spec.into(),
                reason: "expected <kind>:<name>[:<component>]".into(),
            })?;
        let source = match kind {
            "qpos" | "qvel" => {
                let j = lookup(model, ObjKind::Joint, name)?;
                let vel = kind == "qvel";
                let i = index(spec, rest, joint_width(model, j, vel))?;
                if vel {
                    Source::Qvel(model.jnt_dofadr()[j] as usize + i)
                } else {
                    Source::Qpos(model.jnt_qposadr()[j] as usize + i)
                }
            }
            "sensor" => {
                let s = lookup(model, ObjKind::Sensor, name)?;
                let i = index(spec, rest, model.sensor_dim()[s] as usize)?;
                Source::Sensor(model.sensor_adr()[s] as usize + i)
            }
            "body" => Source::BodyPos(lookup(model, ObjKind::Body, name)?, axis(spec, rest)?),
            "site" => Source::SitePos(lookup(model, ObjKind::Site, name)?, axis(spec, rest)?),
            "ctrl" => Source::Ctrl(lookup(model, ObjKind::Actuator, name)?),
            other => {
                return Err(SimError::BadSpec {
                    what: "probe",
                    spec: spec.into(),
                    reason: format!(
                        "unknown kind '{other}' (qpos, qvel, sensor, body, site, ctrl, rel, cos, sin)"
                    ),
                });
            }
        };
        Ok(Self {
            name: spec.to_string(),
            source,
        })
    }

    /// Parses a list of probe names.
    pub fn parse_all<S: AsRef<str>>(model: &MjModel, specs: &[S]) -> Result<Vec<Self>, SimError> {
        specs
            .iter()
            .map(|s| Self::parse(model, s.as_ref()))
            .collect()
    }

    /// The `qpos` address this probe reads, if it is a `qpos:` probe (for setting a state
    /// from observed joint positions).
    pub fn qpos_address(&self) -> Option<usize> {
        match self.source {
            Source::Qpos(a) => Some(a),
            _ => None,
        }
    }

    /// The `qvel` address this probe reads, if it is a `qvel:` probe.
    pub fn qvel_address(&self) -> Option<usize> {
        match self.source {
            Source::Qvel(a) => Some(a),
            _ => None,
        }
    }

    /// Reads the probe's value (positions need `mj_forward`/`mj_step` to be current).
    pub fn read<M: ModelType>(&self, data: &MjData<M>) -> f64 {
        match self.source {
            Source::Qpos(a) => data.qpos()[a],
            Source::Qvel(a) => data.qvel()[a],
            Source::Sensor(a) => data.sensordata()[a],
            Source::BodyPos(b, k) => data.xpos()[b][k],
            Source::SitePos(s, k) => data.site_xpos()[s][k],
            Source::Ctrl(u) => data.ctrl()[u],
            Source::Rel(a, b, k) => a.at(data, k) - b.at(data, k),
            Source::Trig(false, a) => data.qpos()[a].cos(),
            Source::Trig(true, a) => data.qpos()[a].sin(),
        }
    }
}

/// The default observation names of a model: every joint's qpos and qvel coordinates.
pub fn default_observation_names(model: &MjModel) -> Vec<String> {
    let mut out = Vec::new();
    for vel in [false, true] {
        let kind = if vel { "qvel" } else { "qpos" };
        for j in 0..model.ffi().njnt as usize {
            let name = model.id_to_name(MjtObjBase::mjOBJ_JOINT, j).unwrap_or("");
            if name.is_empty() {
                continue;
            }
            let w = joint_width(model, j, vel);
            if w == 1 {
                out.push(format!("{kind}:{name}"));
            } else {
                out.extend((0..w).map(|i| format!("{kind}:{name}:{i}")));
            }
        }
    }
    out
}
