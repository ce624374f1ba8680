//! A [`CostSpec`] bound to an observation layout: term values per step (the env's reward
//! terms), and the state part's value, gradient and Hessian — analytic, since z is linear
//! in the observation and l(z) (Eq. A.1) has closed-form derivatives. Costs are separable
//! into a state part and an action part (w_t‖u‖²).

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

#[derive(Debug, Clone)]
struct ResolvedTerm {
    name: String,
    weight: Schedule,
    // None for action terms.
    state: Option<(LossTerm, Vec<(usize, Option<usize>, f64)>)>,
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
            let state = match &t.kind {
                TermKind::Action => None,
                TermKind::State { loss, z } => {
                    let mut comps = Vec::with_capacity(z.len());
                    for c in z {
                        let minus = c.minus.as_deref().map(|m| find(&t.name, m)).transpose()?;
                        comps.push((find(&t.name, &c.plus)?, minus, c.offset));
                    }
                    Some((*loss, comps))
                }
            };
            terms.push(ResolvedTerm {
                name: t.name.clone(),
                weight: t.weight,
                state,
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
                    None => u.iter().map(|a| a * a).sum::<f64>(),
                    Some((loss, comps)) => loss.value(&z_of(comps, x_next)),
                };
                (term.name.clone(), w * v)
            })
            .collect()
    }

    /// Total state cost at `x` for step `t`.
    pub fn state_value(&self, x: &[f64], t: usize) -> f64 {
        self.state_terms()
            .map(|(w, loss, comps)| w.at(t) * loss.value(&z_of(comps, x)))
            .sum()
    }

    /// ‖z‖ of the first state term at `x` — the task's headline distance (fingertip to
    /// target, block to goal); `None` if the cost has no state term.
    pub fn distance(&self, x: &[f64]) -> Option<f64> {
        self.state_terms()
            .next()
            .map(|(_, _, comps)| z_of(comps, x).iter().map(|v| v * v).sum::<f64>().sqrt())
    }

    /// Name of the term [`ResolvedCost::distance`] measures.
    pub fn distance_name(&self) -> Option<&str> {
        self.terms
            .iter()
            .find(|t| t.state.is_some())
            .map(|t| t.name.as_str())
    }

    /// Weight of ‖u‖² at step `t` (sum over action terms).
    pub fn action_weight(&self, t: usize) -> f64 {
        self.terms
            .iter()
            .filter(|term| term.state.is_none())
            .map(|term| term.weight.at(t))
            .sum()
    }

    /// Value, gradient and Hessian of the state cost at `x` for step `t`.
    pub fn state_expansion(&self, x: &[f64], t: usize) -> StateExpansion {
        let dx = self.dx;
        let mut out = StateExpansion {
            value: 0.0,
            grad: vec![0.0; dx],
            hess: vec![0.0; dx * dx],
        };
        for (w, loss, comps) in self.state_terms() {
            let w = w.at(t);
            if w == 0.0 {
                continue;
            }
            let z = z_of(comps, x);
            out.value += w * loss.value(&z);
            let g = loss.gradient(&z);
            let h = loss.hessian(&z);
            let n = z.len();
            // x enters z linearly: z_i = x[p_i] − x[m_i] − c_i, so ∂z_i/∂x = e_p − e_m.
            let sel = |i: usize| -> [(usize, f64); 2] {
                let (p, m, _) = comps[i];
                match m {
                    Some(m) => [(p, 1.0), (m, -1.0)],
                    None => [(p, 1.0), (p, 0.0)],
                }
            };
            for i in 0..n {
                for (a, sa) in sel(i) {
                    out.grad[a] += w * sa * g[i];
                    for j in 0..n {
                        for (b, sb) in sel(j) {
                            out.hess[a * dx + b] += w * sa * sb * h[i * n + j];
                        }
                    }
                }
            }
        }
        out
    }

    fn state_terms(
        &self,
    ) -> impl Iterator<Item = (&Schedule, &LossTerm, &[(usize, Option<usize>, f64)])> {
        self.terms.iter().filter_map(|term| {
            term.state
                .as_ref()
                .map(|(loss, comps)| (&term.weight, loss, comps.as_slice()))
        })
    }
}

fn z_of(comps: &[(usize, Option<usize>, f64)], x: &[f64]) -> Vec<f64> {
    comps
        .iter()
        .map(|&(p, m, c)| x[p] - m.map_or(0.0, |m| x[m]) - c)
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
        assert_eq!(terms.len(), 2);
        assert!((terms[0].1 - c.state_value(&x, 4)).abs() < 1e-12);
        assert!((terms[1].1 - 5e-3).abs() < 1e-15);
        assert!((c.action_weight(4) - 1e-3).abs() < 1e-15);
    }
}
