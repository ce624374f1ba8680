//! [`MujocoEnv`]: the env contract of `closedloop-core` over one MJCF scene and one task.
//!
//! Each env owns its `MjData`; it shares the scene's compiled model unless parameter
//! overrides are given, in which case it gets a private copy with the overrides applied.
//! A control step holds the action for `frame_skip` simulator steps. Actions are clipped to
//! the actuators' `ctrlrange`; a non-finite state after a step is an error, not NaNs.

use crate::overrides::Override;
use crate::probe::Probe;
use crate::task::{Data, Task, TaskKind};
use crate::{Scene, SimError};
use closedloop_core::env::validate_action;
use closedloop_core::{
    BoxSpace, CoreError, CostSpec, Env, EnvSpec, EnvState, Outcome, ResolvedCost, Step, StepInfo,
    rng_from_seed,
};
use mujoco_rs::mujoco_c::mjtWarning;
use mujoco_rs::prelude::{MjData, MjModel, MjtState};

const STATE_SPEC: u32 = MjtState::mjSTATE_INTEGRATION as u32;

/// A MuJoCo environment.
pub struct MujocoEnv {
    data: Data,
    task: Box<dyn Task>,
    spec: EnvSpec,
    probes: Vec<Probe>,
    fd: crate::finite_diff::FiniteDiffs,
    cost: ResolvedCost,
    cost_spec: CostSpec,
    frame_skip: usize,
    step_index: usize,
    running: bool,
    overrides: Vec<Override>,
}

impl std::fmt::Debug for MujocoEnv {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MujocoEnv")
            .field("spec", &self.spec)
            .field("overrides", &self.overrides)
            .finish()
    }
}

/// The action space of a model: one `ctrl:<actuator>` dimension per actuator, bounded by
/// `ctrlrange` where the actuator is control-limited.
pub fn action_space(model: &MjModel) -> BoxSpace {
    let nu = model.ffi().nu as usize;
    let names = crate::probe::names(model, crate::probe::ObjKind::Actuator);
    let names = if names.len() == nu {
        names
    } else {
        (0..nu).map(|i| format!("actuator{i}")).collect()
    };
    let (mut low, mut high) = (vec![f64::NEG_INFINITY; nu], vec![f64::INFINITY; nu]);
    for i in 0..nu {
        if model.actuator_ctrllimited()[i] {
            let [l, h] = model.actuator_ctrlrange()[i];
            low[i] = l;
            high[i] = h;
        }
    }
    BoxSpace::new(
        low,
        high,
        names.into_iter().map(|n| format!("ctrl:{n}")).collect(),
    )
}

impl MujocoEnv {
    /// An env of the scene's own task (matched by scene name), with `overrides` applied.
    pub fn new(scene: &Scene, overrides: &[Override]) -> Result<Self, SimError> {
        Self::with_task(scene, TaskKind::for_scene(&scene.name), overrides)
    }

    /// An env of a given task kind.
    pub fn with_task(
        scene: &Scene,
        kind: TaskKind,
        overrides: &[Override],
    ) -> Result<Self, SimError> {
        let model = scene.model_with(overrides)?;
        let task = kind.build(&scene.name, &model)?;
        let obs_names = task.observation_names();
        let (base_names, fd) = crate::finite_diff::FiniteDiffs::parse(&obs_names);
        let probes = Probe::parse_all(&model, &base_names)?;
        let cost_spec = task.cost();
        let cost =
            ResolvedCost::resolve(&cost_spec, &obs_names).map_err(|e| SimError::InvalidValue {
                target: format!("task {} cost", task.name()),
                reason: e.to_string(),
            })?;
        let frame_skip = task.frame_skip().max(1);
        let spec = EnvSpec {
            name: scene.name.clone(),
            observation: BoxSpace::unbounded(obs_names),
            action: action_space(&model),
            dt_s: model.opt().timestep * frame_skip as f64,
            max_episode_steps: task.max_episode_steps(),
        };
        let data = MjData::try_new(model)
            .map_err(|e| SimError::Render(format!("MjData allocation: {e}")))?;
        Ok(Self {
            data,
            task,
            spec,
            probes,
            fd,
            cost,
            cost_spec,
            frame_skip,
            step_index: 0,
            running: false,
            overrides: overrides.to_vec(),
        })
    }

    /// The state of hand-placed condition `index` of the task (reset, then placed), for
    /// restoring with `set_state`; an error if the task has no such condition.
    pub fn condition_state(&mut self, index: usize) -> Result<EnvState, SimError> {
        let n = self.task.fixed_conditions();
        if index >= n {
            return Err(SimError::InvalidValue {
                target: format!("condition {index} of {}", self.task.name()),
                reason: format!("the task has {n} hand-placed conditions"),
            });
        }
        self.reset(0)?;
        self.task.apply_condition(&mut self.data, index);
        self.data.forward();
        Ok(self.get_state())
    }

    /// The task's cost over the observation (the reward is minus its terms).
    pub fn cost_spec(&self) -> &CostSpec {
        &self.cost_spec
    }

    /// The simulator data (read-only).
    pub fn data(&self) -> &Data {
        &self.data
    }

    /// The simulator data, for tools that perturb the state directly.
    pub fn data_mut(&mut self) -> &mut Data {
        &mut self.data
    }

    /// Places named single-coordinate (hinge / slide) joints at the given positions at rest
    /// and recomputes the kinematics (`mj_forward`), leaving the episode's step count alone:
    /// how tools teleport a robot, e.g. to render pose-labelled images.
    pub fn place_joints(&mut self, joints: &[(&str, f64)]) -> Result<(), SimError> {
        let mut at = Vec::with_capacity(joints.len());
        for (name, value) in joints {
            let id = crate::probe::lookup(self.model(), crate::probe::ObjKind::Joint, name)?;
            if crate::probe::joint_width(self.model(), id, false) != 1 {
                return Err(SimError::InvalidValue {
                    target: format!("joint {name}"),
                    reason: "only hinge and slide joints can be placed by one value".into(),
                });
            }
            let (q, v) = (
                self.model().jnt_qposadr()[id] as usize,
                self.model().jnt_dofadr()[id] as usize,
            );
            at.push((q, v, *value));
        }
        for (q, v, value) in at {
            self.data.qpos_mut()[q] = value;
            self.data.qvel_mut()[v] = 0.0;
        }
        self.data.forward();
        Ok(())
    }

    /// The diagonal entry of the joint-space inertia M(q) for a hinge / slide joint at the
    /// current state (kg·m² or kg), armature included.
    pub fn joint_inertia(&self, joint: &str) -> Result<f64, SimError> {
        Ok(self.inertia_matrix(&[joint])?[0])
    }

    /// The block of the joint-space inertia M(q) coupling the named hinge / slide joints at
    /// the current state, row-major n × n in the given order (armature included). Joint-space
    /// feedback gains need the whole block: a diagonal one mis-damps coupled modes (two
    /// aligned axes, e.g.) by the ratio of the diagonal to the mode's inertia.
    pub fn inertia_matrix(&self, joints: &[&str]) -> Result<Vec<f64>, SimError> {
        let m = self.model();
        let dofs = joints
            .iter()
            .map(|j| {
                let id = crate::probe::lookup(m, crate::probe::ObjKind::Joint, j)?;
                if crate::probe::joint_width(m, id, false) != 1 {
                    return Err(SimError::InvalidValue {
                        target: format!("joint {j}"),
                        reason: "only hinge and slide joints have a scalar inertia".into(),
                    });
                }
                Ok(m.jnt_dofadr()[id] as usize)
            })
            .collect::<Result<Vec<_>, _>>()?;
        let nv = m.ffi().nv as usize;
        let mut full = vec![0.0; nv * nv];
        // full_m only fails on a wrongly sized buffer, which this one is not.
        let _ = self.data.full_m(&mut full);
        Ok(dofs
            .iter()
            .flat_map(|&a| dofs.iter().map(move |&b| (a, b)))
            .map(|(a, b)| full[a * nv + b])
            .collect())
    }

    /// The joint a named actuator drives when it is a plain motor — force = gear · control,
    /// no bias (position / velocity servos and tendon, site or body actuators give `None`).
    pub fn motor_joint(&self, actuator: &str) -> Result<Option<String>, SimError> {
        let m = self.model();
        let id = crate::probe::lookup(m, crate::probe::ObjKind::Actuator, actuator)?;
        if m.actuator_trntype()[id] != mujoco_rs::mujoco_c::mjtTrn::mjTRN_JOINT
            || m.actuator_biastype()[id] != mujoco_rs::mujoco_c::mjtBias::mjBIAS_NONE
        {
            return Ok(None);
        }
        let j = m.actuator_trnid()[id][0] as usize;
        Ok(m.id_to_name(crate::probe::ObjKind::Joint.obj(), j)
            .filter(|n| !n.is_empty())
            .map(str::to_string))
    }

    /// The first gear ratio of a named actuator (force or torque per unit control).
    pub fn actuator_gear(&self, actuator: &str) -> Result<f64, SimError> {
        let id = crate::probe::lookup(self.model(), crate::probe::ObjKind::Actuator, actuator)?;
        Ok(self.model().actuator_gear()[id][0])
    }

    /// The compiled model this env steps (with its overrides applied).
    pub fn model(&self) -> &MjModel {
        self.data.model()
    }

    /// The task.
    pub fn task(&self) -> &dyn Task {
        self.task.as_ref()
    }

    /// The overrides applied to this env's model.
    pub fn overrides(&self) -> &[Override] {
        &self.overrides
    }

    /// The task's scripted controller at the current state.
    pub fn scripted_action(&self) -> Vec<f64> {
        self.task.scripted_action(&self.data, self.step_index)
    }

    /// Steps in the current episode.
    pub fn step_index(&self) -> usize {
        self.step_index
    }

    /// Simulator time in seconds.
    pub fn time_s(&self) -> f64 {
        self.data.time()
    }
}

/// MuJoCo's count of bad-acceleration warnings so far.
pub(crate) fn bad_acceleration_warnings(data: &Data) -> i32 {
    data.ffi().warning[mjtWarning::mjWARN_BADQACC as usize].number
}

/// Whether steps taken since the warning count was `before` blew up: MuJoCo answers a
/// NaN/huge acceleration by silently resetting mjData to qpos0 (auto-reset), so a blown-up
/// step looks finite and only its warning counter tells.
pub(crate) fn diverged(data: &Data, before: i32) -> bool {
    let finite = data.qpos().iter().chain(data.qvel()).all(|v| v.is_finite());
    !finite || bad_acceleration_warnings(data) != before
}

impl Env for MujocoEnv {
    fn spec(&self) -> &EnvSpec {
        &self.spec
    }

    fn reset(&mut self, seed: u64) -> Result<Vec<f64>, CoreError> {
        self.data.reset();
        let mut rng = rng_from_seed(seed);
        self.task.reset(&mut self.data, &mut rng);
        self.data.forward();
        self.fd.clear();
        self.step_index = 0;
        self.running = true;
        Ok(self.observe())
    }

    fn step(&mut self, action: &[f64]) -> Result<Step, CoreError> {
        validate_action(&self.spec.action, action)?;
        if !self.running {
            return Err(CoreError::NotRunning(if self.step_index == 0 {
                "not started"
            } else {
                "over"
            }));
        }
        let mut a = action.to_vec();
        self.spec.action.clip(&mut a);
        self.data.ctrl_mut().copy_from_slice(&a);
        let bad_before = bad_acceleration_warnings(&self.data);
        self.fd.before_step(&self.probes, &self.data);
        for _ in 0..self.frame_skip {
            self.data.step();
        }
        if self.fd.active() {
            // mj_step leaves positions from the start of its last substep; reset and
            // set_state leave them current. Differences need one convention on both paths
            // (set_state(get_state()) must reproduce the next step), so envs with `fd:`
            // observations recompute the kinematics here — mj_forward is idempotent for the
            // next mj_step, so the dynamics are unchanged.
            self.data.forward();
        }
        self.fd.after_step(&self.probes, &self.data, self.spec.dt_s);
        if diverged(&self.data, bad_before) {
            self.running = false;
            return Err(SimError::Diverged {
                time_s: self.data.time(),
            }
            .into());
        }
        self.step_index += 1;
        let obs = self.observe();
        let reward_terms: Vec<(String, f64)> = self
            .cost
            .terms(&obs, &a, self.step_index - 1)
            .into_iter()
            .map(|(n, c)| (n, -c))
            .collect();
        let reward = reward_terms.iter().map(|(_, v)| v).sum();
        let success = self.task.success(&self.data);
        let outcome = if self.task.terminated(&self.data) {
            Outcome::Terminated
        } else if self.step_index >= self.spec.max_episode_steps {
            Outcome::Truncated
        } else {
            Outcome::Running
        };
        self.running = !outcome.is_done();
        Ok(Step {
            obs,
            reward,
            outcome,
            info: StepInfo {
                reward_terms,
                success,
            },
        })
    }

    fn get_state(&self) -> EnvState {
        EnvState {
            values: self.data.state(STATE_SPEC).into_vec(),
            step_index: self.step_index,
        }
    }

    fn set_state(&mut self, state: &EnvState) -> Result<(), CoreError> {
        let expected = self.model().state_size(STATE_SPEC);
        if state.values.len() != expected {
            return Err(CoreError::StateDim {
                expected,
                got: state.values.len(),
            });
        }
        self.data
            .set_state(&state.values, STATE_SPEC)
            .map_err(|e| CoreError::Simulator(e.to_string()))?;
        self.data.forward();
        self.fd.clear();
        self.step_index = state.step_index;
        self.running = self.step_index < self.spec.max_episode_steps;
        Ok(())
    }

    fn observe(&self) -> Vec<f64> {
        let mut obs: Vec<f64> = self.probes.iter().map(|p| p.read(&self.data)).collect();
        self.fd.fill(&mut obs);
        obs
    }
}

#[cfg(test)]
#[path = "env_tests.rs"]
mod tests;
