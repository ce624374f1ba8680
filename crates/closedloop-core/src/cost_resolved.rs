//! A [`CostSpec`] bound to an observation layout: term values per step (the env's reward
//! terms), and the state part's value, gradient and Hessian — analytic, since z is linear
//! in the observation and l(z) (Eq. A.1) has closed-form derivatives. Costs are separable
//! into a state part and an action part (w_t Σ c_i u_i², c_i = 1 unless per-dimension).

use crate::LossTerm;
use crate::cost_spec::{CostSpec, Schedule, TermKind};

/// Error binding a spec to observation names.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("cost term {term}: observation {name:?} does not exist")]
pub struct UnknownObservation {
    /// The term that named it.
    pub term: String,
    /// The missing observation name.
    pub name: String,
}

/// z_i = Σ_j c_ij x[n_ij] − offset_i, one entry per component.
type Comps = Vec<(Vec<(usize, f64)>, f64)>;

#[derive(Debug, Clone)]
struct StatePart {
    loss: LossTerm,
    comps: Comps,
    // s_t of a scaled term: l(s_t z).
    scale: Option<Schedule>,
}

#[derive(Debug, Clone)]
struct ResolvedTerm {
    name: String,
    weight: Schedule,
    // None for action terms.
    state: Option<StatePart>,
    // Per-dimension c_i of an action term (None: all 1).
    action: Option<Vec<f64>>,
}

impl ResolvedTerm {
    /// c_i of an action term: 1 without per-dimension weights, 0 past their end.
    fn action_coef(&self, i: usize) -> f64 {
        self.action
            .as_ref()
            .map_or(1.0, |c| c.get(i).copied().unwrap_or(0.0))
    }

    /// Σ c_i u_i² of an action term.
    fn action_value(&self, u: &[f64]) -> f64 {
        u.iter()
            .enumerate()
            .map(|(i, a)| self.action_coef(i) * a * a)
            .sum()
    }
}

/// A [`CostSpec`] bound to an observation layout.
#[derive(Debug, Clone)]
pub struct ResolvedCost {
    terms: Vec<ResolvedTerm>,
    dx: usize,
}

/// Second-order expansion of the state part at one x: value, gradient, Hessian (row-major).
#[derive(Debug, Clone, PartialEq)]
pub struct StateExpansion {
    /// Value.
    pub value: f64,
    /// ∂/∂x, length dx.
    pub grad: Vec<f64>,
    /// ∂²/∂x², dx×dx row-major.
    pub hess: Vec<f64>,
}

impl ResolvedCost {
    /// Binds `spec` to `names` (the observation layout, length dx).
    pub fn resolve(spec: &CostSpec, names: &[String]) -> Result<Self, UnknownObservation> {
        let find = |term: &str, n: &str| {
            names
                .iter()
                .position(|m| m == n)
                .ok_or_else(|| UnknownObservation {
                    term: term.into(),
                    name: n.into(),
                })
        };
        let mut terms = Vec::with_capacity(spec.terms.len());
        for t in &spec.terms {
            let (loss, z, scale) = match &t.kind {
                TermKind::Action | TermKind::WeightedAction { .. } => {
                    let action = match &t.kind {
                        TermKind::WeightedAction { weights } => Some(weights.clone()),
                        _ => None,
                    };
                    terms.push(ResolvedTerm {
                        name: t.name.clone(),
                        weight: t.weight,
                        state: None,
                        action,
                    });
                    continue;
                }
                TermKind::State { loss, z } => (loss, z, None),
                TermKind::ScaledState { loss, z, scale } => (loss, z, Some(*scale)),
            };
            let mut comps = Vec::with_capacity(z.len());
            for c in z {
                let mut lin = vec![(find(&t.name, &c.plus)?, 1.0)];
                if let Some(m) = &c.minus {
                    lin.push((find(&t.name, m)?, -1.0));
                }
                for (n, k) in &c.extra {
                    lin.push((find(&t.name, n)?, *k));
                }
                comps.push((lin, c.offset));
            }
            let state = Some(StatePart {
                loss: *loss,
                comps,
                scale,
            });
            terms.push(ResolvedTerm {
                name: t.name.clone(),
                weight: t.weight,
                state,
                action: None,
            });
        }
        Ok(Self {
            terms,
            dx: names.len(),
        })
    }

    /// Observation dimension this cost was bound to.
    pub fn dx(&self) -> usize {
        self.dx
    }

    /// Term costs (positive) of step `t`: state terms on `x_next` (the observation after
    /// the step), action terms on `u`.
    pub fn terms(&self, x_next: &[f64], u: &[f64], t: usize) -> Vec<(String, f64)> {
        self.terms
            .iter()
            .map(|term| {
                let w = term.weight.at(t);
                let v = match &term.state {
                    None => term.action_value(u),
                    Some(p) => p.loss.value(&p.z(x_next, t)),
                };
                (term.name.clone(), w * v)
            })
            .collect()
    }

    /// Total state cost at `x` for step `t`.
    pub fn state_value(&self, x: &[f64], t: usize) -> f64 {
        self.state_terms()
            .map(|(w, p)| w.at(t) * p.loss.value(&p.z(x, t)))
            .sum()
    }

    /// ‖z‖ of the first state term at `x` — the task's headline distance (fingertip to
    /// target, block to goal); `None` if the cost has no state term.
    pub fn distance(&self, x: &[f64]) -> Option<f64> {
        self.state_terms()
            .next()
            .map(|(_, p)| z_of(&p.comps, x).iter().map(|v| v * v).sum::<f64>().sqrt())
    }

    /// Name of the term [`ResolvedCost::distance`] measures.
    pub fn distance_name(&self) -> Option<&str> {
        self.terms
            .iter()
            .find(|t| t.state.is_some())
            .map(|t| t.name.as_str())
    }

    /// The action part's weight of each u_i² at step `t` (sum over action terms): the
    /// cost's action part is Σ_i d_i u_i² with d = this, length `du`.
    pub fn action_diag(&self, t: usize, du: usize) -> Vec<f64> {
        let mut d = vec![0.0; du];
        for term in self.terms.iter().filter(|term| term.state.is_none()) {
            let w = term.weight.at(t);
            for (i, di) in d.iter_mut().enumerate() {
                *di += w * term.action_coef(i);
            }
        }
        d
    }

    /// Value, gradient and Hessian of the state cost at `x` for step `t`.
    pub fn state_expansion(&self, x: &[f64], t: usize) -> StateExpansion {
        let dx = self.dx;
        let mut out = StateExpansion {
            value: 0.0,
            grad: vec![0.0; dx],
            hess: vec![0.0; dx * dx],
        };
        for (w, p) in self.state_terms() {
            let w = w.at(t);
            if w == 0.0 {
                continue;
            }
            let s = p.scale.map_or(1.0, |s| s.at(t));
            let z = p.z(x, t);
            out.value += w * p.loss.value(&z);
            let g = p.loss.gradient(&z);
            let h = p.loss.hessian(&z);
            let n = z.len();
            // x enters z linearly: z_i = s Σ_j c_ij x[n_ij] − …, so ∂z_i/∂x[n_ij] = s c_ij.
            for i in 0..n {
                for &(a, ca) in &p.comps[i].0 {
                    out.grad[a] += w * s * ca * g[i];
                    for j in 0..n {
                        for &(b, cb) in &p.comps[j].0 {
                            out.hess[a * dx + b] += w * s * s * ca * cb * h[i * n + j];
                        }
                    }
                }
            }
        }
        out
    }

    fn state_terms(&self) -> impl Iterator<Item = (&Schedule, &StatePart)> {
        self.terms
            .iter()
            .filter_map(|term| term.state.as_ref().map(|p| (&term.weight, p)))
    }
}

impl StatePart {
    /// s_t z(x).
    fn z(&self, x: &[f64], t: usize) -> Vec<f64> {
        let mut z = z_of(&self.comps, x);
        if let Some(s) = self.scale {
            let s = s.at(t);
            z.iter_mut().for_each(|v| *v *= s);
        }
        z
    }
}

fn z_of(comps: &Comps, x: &[f64]) -> Vec<f64> {
    comps
        .iter()
        .map(|(lin, c)| lin.iter().map(|&(i, k)| k * x[i]).sum::<f64>() - c)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cost_spec::{Component, CostTerm};
    use proptest::prelude::*;

    fn spec() -> CostSpec {
        CostSpec {
            terms: vec![
                CostTerm {
                    name: "dist".into(),
                    kind: TermKind::State {
                        loss: LossTerm::new(10.0, 0.1),
                        z: vec![Component::diff("a", "b"), Component::minus_const("c", 0.3)],
                    },
                    weight: Schedule::QuadraticRamp {
                        scale: 5.0,
                        horizon: 10,
                    },
                },
                CostTerm {
                    name: "torque".into(),
                    kind: TermKind::Action,
                    weight: Schedule::Constant(1e-3),
                },
                CostTerm {
                    name: "mid_log".into(),
                    kind: TermKind::ScaledState {
                        loss: LossTerm::log(0.0, 0.1, 1e-2),
                        z: vec![Component::midpoint_minus("a", "b", "c")],
                        scale: Schedule::QuadraticRamp {
                            scale: 1.0,
                            horizon: 10,
                        },
                    },
                    weight: Schedule::Constant(4.0),
                },
            ],
        }
    }

    fn names() -> Vec<String> {
        ["b", "a", "c"].map(String::from).to_vec()
    }

    #[test]
    fn unknown_names_are_errors() {
        let err = ResolvedCost::resolve(&spec(), &["a".to_string()]).expect_err("must be rejected");
        assert_eq!(err.name, "b");
    }

    #[test]
    fn per_dimension_action_weights_add_to_the_uniform_ones() {
        let mut s = spec();
        s.terms.push(CostTerm {
            name: "joint_torque".into(),
            kind: TermKind::WeightedAction {
                weights: vec![2.0, 0.5],
            },
            weight: Schedule::Constant(0.1),
        });
        let c = ResolvedCost::resolve(&s, &names()).expect("resolve");
        let d = c.action_diag(3, 3);
        assert_eq!(d, vec![1e-3 + 0.2, 1e-3 + 0.05, 1e-3]);
        let u = [1.0, -2.0, 3.0];
        let terms = c.terms(&[0.0; 3], &u, 3);
        let torque = |n: &str| terms.iter().find(|(m, _)| m == n).expect(n).1;
        assert!((torque("joint_torque") - 0.1 * (2.0 + 0.5 * 4.0)).abs() < 1e-12);
        assert!((torque("torque") - 1e-3 * 14.0).abs() < 1e-12);
    }

    #[test]
    fn schedules() {
        assert_eq!(
            Schedule::Window {
                weight: 2.0,
                from: 0,
                to: 25
            }
            .at(24),
            2.0
        );
        assert_eq!(
            Schedule::Window {
                weight: 2.0,
                from: 0,
                to: 25
            }
            .at(25),
            0.0
        );
        let r = Schedule::QuadraticRamp {
            scale: 5.0,
            horizon: 100,
        };
        assert!((r.at(99) - 5.0).abs() < 1e-12);
    }

    proptest! {
        #[test]
        fn expansion_matches_finite_differences(
            x in proptest::collection::vec(-1.0f64..1.0, 3), t in 0usize..10
        ) {
            let c = ResolvedCost::resolve(&spec(), &names()).expect("names exist");
            let e = c.state_expansion(&x, t);
            prop_assert!((e.value - c.state_value(&x, t)).abs() < 1e-12);
            let h = 1e-5;
            for i in 0..3 {
                let mut xp = x.clone();
                xp[i] += h;
                let mut xm = x.clone();
                xm[i] -= h;
                let fd = (c.state_value(&xp, t) - c.state_value(&xm, t)) / (2.0 * h);
                prop_assert!((fd - e.grad[i]).abs() < 1e-4 * (1.0 + fd.abs()));
                let ep = c.state_expansion(&xp, t);
                let em = c.state_expansion(&xm, t);
                for j in 0..3 {
                    let fd = (ep.grad[j] - em.grad[j]) / (2.0 * h);
                    prop_assert!((fd - e.hess[i * 3 + j]).abs() < 1e-2 * (1.0 + fd.abs()));
                }
            }
        }
    }

    #[test]
    fn terms_sum_state_and_action() {
        let c = ResolvedCost::resolve(&spec(), &names()).expect("names exist");
        let x = [0.1, 0.4, 0.2];
        let terms = c.terms(&x, &[1.0, 2.0], 4);
        assert_eq!(terms.len(), 3);
        assert!((terms[0].1 + terms[2].1 - c.state_value(&x, 4)).abs() < 1e-12);
        // mid_log: 4 · ½ · 0.1 · log(γ + (s·(½(a + b) − c))²), s = (5/10)², a = 0.4, b = 0.1.
        let z: f64 = 0.25 * (0.5 * (0.4 + 0.1) - 0.2);
        assert!((terms[2].1 - 4.0 * 0.05 * (1e-2 + z * z).ln()).abs() < 1e-12);
        assert!((terms[1].1 - 5e-3).abs() < 1e-15);
        assert!((c.action_diag(4, 1)[0] - 1e-3).abs() < 1e-15);
    }
}
