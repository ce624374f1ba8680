//! The simulation-parameter space ξ of SimOpt (thesis Sec. 7.3, Tables A.1–A.2): named scalar
//! parameters, each one component of an MJCF quantity reached through the foundation's
//! overrides (`closedloop_sim::Override`), with a unit, a valid range and a scale (linear,
//! or log10 for quantities that span decades, as the thesis' compliances do).
//!
//! What it does not do: choose distributions (see [`crate::distribution`]) or run anything.

use crate::Sim2RealError;
use closedloop_sim::overrides::Param;
use closedloop_sim::{Override, Scene};
use serde::{Deserialize, Serialize};

/// How a parameter's value ξ maps to the MJCF number.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Scale {
    /// MJCF value = ξ.
    #[default]
    Linear,
    /// MJCF value = 10^ξ.
    Log10,
}

/// One scalar simulation parameter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ParamSpec {
    /// Name used in reports (`cabinet_x`, `joint1_damping`).
    pub name: String,
    /// Which override parameter it sets.
    pub param: Param,
    /// The MJCF object (joint, actuator, body or geom name); a trailing `*` matches every
    /// object of that kind whose name starts with the rest (`rope_bend*`: one parameter
    /// setting all of them to the same value).
    pub object: String,
    /// Which component of a multi-valued parameter (body.pos x = 0, geom.friction sliding = 0).
    #[serde(default)]
    pub component: usize,
    /// Linear or log10.
    #[serde(default)]
    pub scale: Scale,
    /// Unit of the MJCF value (`m`, `N·m·s/rad`, ...).
    pub unit: String,
    /// Valid range of ξ (in its scale), inclusive.
    pub range: [f64; 2],
}

impl ParamSpec {
    /// The MJCF value for ξ.
    pub fn to_mjcf(&self, xi: f64) -> f64 {
        match self.scale {
            Scale::Linear => xi,
            Scale::Log10 => 10f64.powf(xi),
        }
    }

    /// ξ for an MJCF value (the inverse of [`ParamSpec::to_mjcf`]).
    pub fn from_mjcf(&self, v: f64) -> f64 {
        match self.scale {
            Scale::Linear => v,
            Scale::Log10 => v.max(f64::MIN_POSITIVE).log10(),
        }
    }
}

/// An ordered set of parameters bound to a model: the base values of every quantity they
/// touch, so that ξ becomes a full list of overrides.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ParamSpace {
    /// The parameters, in ξ order.
    pub specs: Vec<ParamSpec>,
    /// Per parameter: every matched object with the model's full value of its quantity.
    base: Vec<Vec<(String, Vec<f64>)>>,
}

/// The objects a (possibly wildcard) name stands for.
fn matches(scene: &Scene, param: Param, object: &str) -> Vec<String> {
    match object.strip_suffix('*') {
        None => vec![object.to_string()],
        Some(prefix) => closedloop_sim::probe::names(&scene.model, param.object_kind())
            .into_iter()
            .filter(|n| n.starts_with(prefix))
            .collect(),
    }
}

impl ParamSpace {
    /// Binds `specs` to the scene's model: checks names, components, ranges and duplicates.
    pub fn new(specs: Vec<ParamSpec>, scene: &Scene) -> Result<Self, Sim2RealError> {
        let mut base = Vec::with_capacity(specs.len());
        for (i, s) in specs.iter().enumerate() {
            let bad = |reason: String| Sim2RealError::Param {
                name: s.name.clone(),
                reason,
            };
            if !(s.range[0].is_finite() && s.range[1].is_finite() && s.range[0] < s.range[1]) {
                return Err(bad(format!("invalid range {:?}", s.range)));
            }
            if specs[..i].iter().any(|o| {
                o.name == s.name
                    || (o.param, &o.object, o.component) == (s.param, &s.object, s.component)
            }) {
                return Err(bad("appears twice".into()));
            }
            let objects = matches(scene, s.param, &s.object);
            if objects.is_empty() {
                return Err(bad(format!(
                    "'{}' matches no {}",
                    s.object,
                    s.param.label()
                )));
            }
            let mut values = Vec::new();
            for object in objects {
                let probe = Override {
                    param: s.param,
                    object: object.clone(),
                    value: vec![0.0],
                };
                let value = probe
                    .current(&scene.model)
                    .map_err(|e| bad(e.to_string()))?;
                if s.component >= value.len() {
                    return Err(bad(format!(
                        "component {} of {} which has {} values",
                        s.component,
                        s.param.label(),
                        value.len()
                    )));
                }
                values.push((object, value));
            }
            base.push(values);
        }
        Ok(Self { specs, base })
    }

    /// Number of parameters.
    pub fn dim(&self) -> usize {
        self.specs.len()
    }

    /// The parameter names, in ξ order.
    pub fn names(&self) -> Vec<String> {
        self.specs.iter().map(|s| s.name.clone()).collect()
    }

    /// ξ of the bound model (its nominal values).
    pub fn nominal(&self) -> Vec<f64> {
        self.specs
            .iter()
            .zip(&self.base)
            .map(|(s, b)| s.from_mjcf(b[0].1[s.component]))
            .collect()
    }

    /// An error naming the first component of `xi` outside its valid range.
    pub fn check(&self, xi: &[f64]) -> Result<(), Sim2RealError> {
        if xi.len() != self.dim() {
            return Err(Sim2RealError::Config(format!(
                "parameter vector has {} values, the space has {}",
                xi.len(),
                self.dim()
            )));
        }
        for (s, &v) in self.specs.iter().zip(xi) {
            if !(v >= s.range[0] && v <= s.range[1]) {
                return Err(Sim2RealError::Param {
                    name: s.name.clone(),
                    reason: format!(
                        "value {v} is outside its valid range [{}, {}] ({})",
                        s.range[0], s.range[1], s.unit
                    ),
                });
            }
        }
        Ok(())
    }

    /// `xi` with every component clipped into its range.
    pub fn clip(&self, xi: &[f64]) -> Vec<f64> {
        self.specs
            .iter()
            .zip(xi)
            .map(|(s, &v)| v.clamp(s.range[0], s.range[1]))
            .collect()
    }

    /// The overrides that set the model to ξ (components of one quantity are merged into
    /// one override; untouched components keep the model's values).
    pub fn overrides(&self, xi: &[f64]) -> Result<Vec<Override>, Sim2RealError> {
        self.check(xi)?;
        let mut out: Vec<Override> = Vec::new();
        for ((s, objects), &v) in self.specs.iter().zip(&self.base).zip(xi) {
            for (object, b) in objects {
                let slot = match out
                    .iter()
                    .position(|o| o.param == s.param && &o.object == object)
                {
                    Some(i) => i,
                    None => {
                        out.push(Override {
                            param: s.param,
                            object: object.clone(),
                            value: b.clone(),
                        });
                        out.len() - 1
                    }
                };
                out[slot].value[s.component] = s.to_mjcf(v);
            }
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use closedloop_sim::Scene;

    fn cabinet_x() -> ParamSpec {
        ParamSpec {
            name: "cabinet_x".into(),
            param: Param::BodyPos,
            object: "cabinet".into(),
            component: 0,
            scale: Scale::Linear,
            unit: "m".into(),
            range: [-0.4, 0.4],
        }
    }

    #[test]
    fn overrides_merge_components_and_keep_the_rest() {
        let scene = Scene::load("drawer_v1").expect("scene");
        let mut y = cabinet_x();
        y.name = "cabinet_y".into();
        y.component = 1;
        y.range = [0.5, 1.5];
        let damping = ParamSpec {
            name: "drawer_damping".into(),
            param: Param::JointDamping,
            object: "drawer".into(),
            component: 0,
            scale: Scale::Log10,
            unit: "N·s/m".into(),
            range: [-3.0, 2.0],
        };
        let space = ParamSpace::new(vec![cabinet_x(), y, damping], &scene).expect("space");
        let nominal = space.nominal();
        assert!((nominal[1] - 0.85).abs() < 1e-12 && (nominal[2] - 2f64.log10()).abs() < 1e-12);
        let o = space.overrides(&[0.15, 1.0, 1.0]).expect("overrides");
        assert_eq!(o.len(), 2);
        assert_eq!(o[0].value, vec![0.15, 1.0, 0.0]);
        assert!((o[1].value[0] - 10.0).abs() < 1e-12);
    }

    #[test]
    fn a_wildcard_sets_every_matching_object() {
        let scene = Scene::load("drawer_v1").expect("scene");
        let all = ParamSpec {
            name: "arm_damping".into(),
            param: Param::JointDamping,
            object: "joint*".into(),
            component: 0,
            scale: Scale::Linear,
            unit: "N·m·s/rad".into(),
            range: [0.0, 5.0],
        };
        let space = ParamSpace::new(vec![all.clone()], &scene).expect("space");
        let o = space.overrides(&[1.5]).expect("overrides");
        assert_eq!(o.len(), 7);
        assert!(
            o.iter()
                .all(|x| x.value == vec![1.5] && x.object.starts_with("joint"))
        );
        let none = ParamSpec {
            object: "rope*".into(),
            ..all
        };
        let e = ParamSpace::new(vec![none], &scene)
            .expect_err("no match")
            .to_string();
        assert!(e.contains("matches no joint.damping"), "{e}");
    }

    #[test]
    fn bad_specs_and_values_are_named() {
        let scene = Scene::load("drawer_v1").expect("scene");
        let mut wrong = cabinet_x();
        wrong.object = "no_such_body".into();
        let e = ParamSpace::new(vec![wrong], &scene)
            .expect_err("an error")
            .to_string();
        assert!(e.contains("cabinet_x") && e.contains("no_such_body"), "{e}");
        let mut comp = cabinet_x();
        comp.component = 3;
        assert!(ParamSpace::new(vec![comp], &scene).is_err());
        let twice = ParamSpace::new(vec![cabinet_x(), cabinet_x()], &scene);
        assert!(twice.expect_err("an error").to_string().contains("twice"));
        let space = ParamSpace::new(vec![cabinet_x()], &scene).expect("space");
        let e = space.overrides(&[0.9]).expect_err("an error").to_string();
        assert!(e.contains("outside its valid range"), "{e}");
        assert_eq!(space.clip(&[0.9]), vec![0.4]);
    }
}
