//! Derived probes: `rel:` (one body/site position minus another, per axis) and
//! `cos:`/`sin:` of a joint position — the entries of Gymnasium's Reacher observation
//! (fingertip − target, cos/sin of the unbounded base angle) as named reads.

use super::{ObjKind, Probe, Source, axis, lookup};
use crate::SimError;
use mujoco_rs::prelude::{MjData, MjModel};
use mujoco_rs::wrappers::mj_model::traits::ModelType;

/// A world position a `rel:` probe subtracts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Point {
    Body(usize),
    Site(usize),
}

impl Point {
    fn parse(model: &MjModel, spec: &str, kind: &str, name: &str) -> Result<Self, SimError> {
        match kind {
            "body" => Ok(Point::Body(lookup(model, ObjKind::Body, name)?)),
            "site" => Ok(Point::Site(lookup(model, ObjKind::Site, name)?)),
            other => Err(SimError::BadSpec {
                what: "probe",
                spec: spec.into(),
                reason: format!("rel: takes body or site points, not '{other}'"),
            }),
        }
    }

    pub(super) fn at<M: ModelType>(self, data: &MjData<M>, k: usize) -> f64 {
        match self {
            Point::Body(b) => data.xpos()[b][k],
            Point::Site(s) => data.site_xpos()[s][k],
        }
    }
}

/// `rel:<kind>:<a>:<kind>:<b>:<axis>`.
pub(super) fn parse_rel(model: &MjModel, spec: &str, rest: &str) -> Result<Source, SimError> {
    let p: Vec<&str> = rest.split(':').collect();
    if p.len() != 5 || p.iter().any(|s| s.is_empty()) {
        return Err(SimError::BadSpec {
            what: "probe",
            spec: spec.into(),
            reason: "expected rel:<body|site>:<a>:<body|site>:<b>:<x|y|z>".into(),
        });
    }
    Ok(Source::Rel(
        Point::parse(model, spec, p[0], p[1])?,
        Point::parse(model, spec, p[2], p[3])?,
        axis(spec, Some(p[4]))?,
    ))
}

/// `cos:qpos:<joint>` / `sin:qpos:<joint>`.
pub(super) fn parse_trig(
    model: &MjModel,
    spec: &str,
    sin: bool,
    inner: &str,
) -> Result<Source, SimError> {
    match Probe::parse(model, inner)?.source {
        Source::Qpos(a) => Ok(Source::Trig(sin, a)),
        _ => Err(SimError::BadSpec {
            what: "probe",
            spec: spec.into(),
            reason: "cos:/sin: take a qpos: probe".into(),
        }),
    }
}

#[cfg(test)]
mod tests {
    use crate::probe::Probe;
    use crate::{MujocoEnv, Scene};
    use closedloop_core::Env;

    #[test]
    fn derived_probes_match_their_parts_and_bad_ones_are_refused() {
        let mut env = MujocoEnv::new(&Scene::load("reacher_v1").expect("scene"), &[]).expect("env");
        env.reset(3).expect("reset");
        env.step(&[0.7, -0.4]).expect("step");
        let m = env.model();
        let read = |s: &str| Probe::parse(m, s).expect(s).read(env.data());
        for ax in ["x", "y", "z"] {
            let rel = read(&format!("rel:site:fingertip:body:target:{ax}"));
            let parts = read(&format!("site:fingertip:{ax}")) - read(&format!("body:target:{ax}"));
            assert!((rel - parts).abs() < 1e-15, "{ax}: {rel} vs {parts}");
        }
        let q = read("qpos:joint0");
        assert!(q.abs() > 1e-3, "the arm moved");
        assert_eq!(read("cos:qpos:joint0"), q.cos());
        assert_eq!(read("sin:qpos:joint0"), q.sin());
        for bad in [
            "rel:site:fingertip:body:target",
            "rel:geom:link0:body:target:x",
            "rel:site:nope:body:target:x",
            "rel:site:fingertip:body:target:w",
            "cos:qvel:joint0",
            "sin:body:target:x",
        ] {
            assert!(Probe::parse(m, bad).is_err(), "{bad} accepted");
        }
    }
}
