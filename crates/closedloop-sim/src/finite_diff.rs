//! Finite-difference observations: `fd:<probe>` is (value now − value one control step ago)
//! / dt, the reference implementation's end-effector velocities (`agent_mjc.py` differences
//! the site positions over each control step, so they are exactly linear in consecutive
//! states). Zero at reset and after `set_state` (the step before is not part of MuJoCo's
//! state), as the reference's are at t = 0. Only [`crate::MujocoEnv`] computes them: the
//! probe itself ([`crate::probe`]) reads the base value. An env with `fd:` observations
//! recomputes the kinematics after each step, so all its observations are current.

use crate::probe::Probe;
use crate::task::Data;

/// The `fd:` observations of one env.
#[derive(Debug, Clone, Default)]
pub(crate) struct FiniteDiffs {
    /// Observation indices of the `fd:` entries.
    slots: Vec<usize>,
    /// Their current values.
    values: Vec<f64>,
    /// The base values before the step in progress.
    before: Vec<f64>,
}

impl FiniteDiffs {
    /// Splits observation names into the probes to read (an `fd:` name reads its base) and
    /// the finite-difference slots.
    pub(crate) fn parse(names: &[String]) -> (Vec<String>, Self) {
        let mut base = Vec::with_capacity(names.len());
        let mut slots = Vec::new();
        for (i, n) in names.iter().enumerate() {
            match n.strip_prefix("fd:") {
                Some(b) => {
                    slots.push(i);
                    base.push(b.to_string());
                }
                None => base.push(n.clone()),
            }
        }
        let values = vec![0.0; slots.len()];
        (
            base,
            Self {
                before: values.clone(),
                values,
                slots,
            },
        )
    }

    /// Whether there is any `fd:` observation.
    pub(crate) fn active(&self) -> bool {
        !self.slots.is_empty()
    }

    /// Forgets the previous step (reset, set_state).
    pub(crate) fn clear(&mut self) {
        self.values.iter_mut().for_each(|v| *v = 0.0);
    }

    /// Reads the base values before a step.
    pub(crate) fn before_step(&mut self, probes: &[Probe], data: &Data) {
        for (b, &i) in self.before.iter_mut().zip(&self.slots) {
            *b = probes[i].read(data);
        }
    }

    /// The differences after a step of `dt` seconds.
    pub(crate) fn after_step(&mut self, probes: &[Probe], data: &Data, dt: f64) {
        for ((v, b), &i) in self.values.iter_mut().zip(&self.before).zip(&self.slots) {
            *v = (probes[i].read(data) - b) / dt;
        }
    }

    /// Writes the differences into an observation read from the base probes.
    pub(crate) fn fill(&self, obs: &mut [f64]) {
        for (v, &i) in self.values.iter().zip(&self.slots) {
            obs[i] = *v;
        }
    }
}
