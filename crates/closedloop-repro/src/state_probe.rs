//! A diagnostic of the Fig. 2.7 pipelines without vision: the same demonstrations,
//! PD-feedback TVLGs, 2 MDGPS-PI2 initialisation iterations and 5 (door) or 20
//! (pick-and-place) global-sampling or more local iterations, but the global policy is
//! closedloop-rl's full-state MLP (robot state and the object's state and pose: everything
//! the camera would have to supply) and the seven arm torques are its only outputs (the
//! gripper follows the demonstrations' schedule, as in the visuomotor run). It separates
//! what the trajectory-centric machinery achieves from what the 80×64 feature points lose,
//! in seconds rather than the 20 minutes of the rendered run.
//!
//! [`Variant`] holds one setting of every knob issue 33 asks about (initial controllers,
//! noise, PI2's step and temperature, instances per iteration, the policy's training and
//! replay, curriculum, demonstration placement); the default is the pipeline as it was
//! before that issue, [`Variant::issue33`] the settings it adopted. Run
//! `cargo test -p closedloop-repro --lib door_state_probe -- --ignored --nocapture`
//! for the table of the variants in [`table::variants`], or choose with `PROBE` (names),
//! `PROBE_SET` (ad-hoc variants, see [`table::parsed_variants`]), `PROBE_ARMS`
//! (`global`, `local`), `PROBE_AFTER` (iterations after the initialisation); `PROBE_FAILS`
//! and `PROBE_TRACK` print where the final policy misses the handle and how far it strays
//! from the local controllers ([`diag`]).

#[path = "state_probe_diag.rs"]
mod diag;
#[path = "state_probe_table.rs"]
mod table;

use closedloop_core::{BoxSpace, CoreError, Env, EnvSpec, EnvState, ResolvedCost, SeedSeq, Step};
use closedloop_rl::global_policy::{MlpGlobalConfig, MlpGlobalPolicy};
use closedloop_sim::{MujocoEnv, Scene};
use closedloop_traj::eval::{EvalSummary, evaluate};
use closedloop_traj::pi2::Pi2Config;
use closedloop_traj::policy::{GlobalPolicy, NoisyGlobal};
use closedloop_traj::{
    Algo, Condition, GlobalTargets, Noise, NoisyPolicy, PolicyWeights, Scheme, TrainConfig,
    Trainer, Tvlg,
};
use closedloop_visuomotor::demos;
use nalgebra::{DMatrix, DVector};

/// The door env with its last action (the gripper) taken off the action space and played
/// from a schedule.
struct ArmOnly {
    env: MujocoEnv,
    spec: EnvSpec,
    gripper: Vec<f64>,
    t: usize,
    /// Append t/T to the observation (a phase diagnostic).
    time: bool,
}

impl ArmOnly {
    fn with_time(&self, mut x: Vec<f64>) -> Vec<f64> {
        if self.time {
            x.push(self.t as f64 / self.gripper.len() as f64);
        }
        x
    }
}

impl Env for ArmOnly {
    fn spec(&self) -> &EnvSpec {
        &self.spec
    }
    fn reset(&mut self, seed: u64) -> Result<Vec<f64>, CoreError> {
        self.t = 0;
        let x = self.env.reset(seed)?;
        Ok(self.with_time(x))
    }
    fn step(&mut self, a: &[f64]) -> Result<Step, CoreError> {
        let mut u = a.to_vec();
        u.push(self.gripper[self.t.min(self.gripper.len() - 1)]);
        self.t += 1;
        let mut step = self.env.step(&u)?;
        step.obs = self.with_time(std::mem::take(&mut step.obs));
        Ok(step)
    }
    fn get_state(&self) -> EnvState {
        self.env.get_state()
    }
    fn set_state(&mut self, s: &EnvState) -> Result<(), CoreError> {
        self.t = 0;
        self.env.set_state(s)
    }
    fn observe(&self) -> Vec<f64> {
        self.with_time(self.env.observe())
    }
}

/// The first `n` actions of a TVLG.
fn arm_rows(c: &Tvlg, n: usize) -> Tvlg {
    Tvlg::new(
        c.gains.iter().map(|k| k.rows(0, n).into_owned()).collect(),
        c.offsets
            .iter()
            .map(|k| k.rows(0, n).into_owned())
            .collect(),
        c.covs()
            .iter()
            .map(|k| k.view((0, 0), (n, n)).into_owned())
            .collect(),
        0.0,
    )
}

/// One probe setting: the visuomotor run's defaults (Sec. 2.5.3) with one thing changed.
#[derive(Debug, Clone)]
pub(crate) struct Variant {
    pub(crate) name: &'static str,
    /// Initial arm exploration as an angular acceleration, rad/s².
    pub(crate) accel_std: f64,
    /// Factor on Σ_π when global sampling starts.
    pub(crate) global_noise_scale: f64,
    pub(crate) noise: Noise,
    pub(crate) kl_step: f64,
    pub(crate) policy_cost_weight: f64,
    /// Policy (MLP) training: epochs, minibatch, learning rate in the initialisation and
    /// in the second phase.
    pub(crate) epochs: usize,
    pub(crate) batch: usize,
    pub(crate) lr_init: f64,
    pub(crate) lr_after: f64,
    /// Fresh instances per global-sampling iteration.
    pub(crate) instances: usize,
    /// The supervised step's weighting.
    pub(crate) weights: PolicyWeights,
    /// The MLP's hidden widths.
    pub(crate) hidden: Vec<usize>,
    /// Give the policy the time step (not in the thesis: a diagnostic of phase ambiguity).
    pub(crate) time_input: bool,
    /// The demonstration PD loop's bandwidth relative to ωn = 1/(4 dt).
    pub(crate) pd_bandwidth: f64,
    /// Earlier fits replayed in each policy fit.
    pub(crate) replay: usize,
    pub(crate) targets: GlobalTargets,
    /// Curriculum start: global instances this far from the demonstrated poses towards
    /// fresh ones, reaching 1 at the last iteration (`None`: the whole area at once).
    pub(crate) curriculum: Option<f64>,
    /// Seed of the demonstrations' instances, the sampling noise and the MLP's weights
    /// (the 30 test poses stay the same).
    pub(crate) seed: u64,
    /// Demonstrations on instances spread over the area ([`closedloop_visuomotor::placement::record_spread`]).
    pub(crate) spread: bool,
    /// PI2's smallest temperature.
    pub(crate) min_temperature: f64,
}

impl Default for Variant {
    fn default() -> Self {
        let mlp = MlpGlobalConfig::default();
        Self {
            name: "baseline",
            accel_std: 1.0,
            global_noise_scale: 2.0,
            noise: Noise::White,
            kl_step: 1.0,
            policy_cost_weight: 0.01,
            epochs: mlp.epochs,
            batch: mlp.batch,
            lr_init: mlp.learning_rate,
            lr_after: mlp.learning_rate,
            instances: 5,
            weights: PolicyWeights::Precision,
            hidden: mlp.hidden,
            time_input: false,
            pd_bandwidth: 1.0,
            replay: 0,
            targets: GlobalTargets::Linearization,
            curriculum: None,
            seed: 0,
            spread: false,
            min_temperature: Pi2Config::default().min_temperature,
        }
    }
}

impl Variant {
    /// The settings issue 33 adopted for the visuomotor runs: smoothed noise (the
    /// reference's), 2 rad/s² of it, a 0.5-nat PI2 step, 6 replayed fits and spread
    /// demonstrations.
    pub(crate) fn issue33() -> Self {
        Self {
            name: "issue-33",
            noise: Noise::REFERENCE,
            accel_std: 2.0,
            kl_step: 0.5,
            replay: 6,
            spread: true,
            ..Self::default()
        }
    }

    /// The issue-33 settings as the pick-and-place preset takes them: half the arm noise
    /// (2 rad/s² smoothed left the demonstrations' controllers placing the bottle in
    /// 32-40 % of their rollouts) and the thesis' 1e-4 learning rate after initialisation.
    pub(crate) fn issue33_pickplace() -> Self {
        Self {
            name: "issue-33-pickplace",
            accel_std: 1.0,
            lr_after: 1e-4,
            ..Self::issue33()
        }
    }
}

/// One iteration's measurements: sampled success, noise-free test and demonstrated
/// success, policy loss.
pub(crate) type Row = (f64, f64, f64, f64);

/// Test and demonstrated-instance success after every iteration on `scene` (2 + `after`
/// iterations).
pub(crate) fn run(scene: &str, global: bool, after: usize, v: &Variant) -> Vec<Row> {
    let scene = Scene::load(scene).expect("scene");
    let (ds, _) = if v.spread {
        closedloop_visuomotor::placement::record_spread(&scene, 5, 64, v.seed)
    } else {
        demos::record(&scene, 5, 20, v.seed)
    }
    .expect("demos");
    let mut base = MujocoEnv::new(&scene, &[]).expect("env");
    let du = 7;
    let gripper: Vec<f64> = ds[0].actions.iter().map(|a| a[du]).collect();
    let mut spec = base.spec().clone();
    let a = &spec.action;
    spec.action = BoxSpace::new(
        a.low[..du].to_vec(),
        a.high[..du].to_vec(),
        a.names[..du].to_vec(),
    );
    if v.time_input {
        spec.observation = BoxSpace::new(
            [spec.observation.low.clone(), vec![0.0]].concat(),
            [spec.observation.high.clone(), vec![1.0]].concat(),
            [spec.observation.names.clone(), vec!["time".into()]].concat(),
        );
    }
    let mut envs: Vec<ArmOnly> = (0..2)
        .map(|_| ArmOnly {
            env: MujocoEnv::new(&scene, &[]).expect("env"),
            spec: spec.clone(),
            gripper: gripper.clone(),
            t: 0,
            time: v.time_input,
        })
        .collect();
    let dx = spec.observation.dim();
    let cost = ResolvedCost::resolve(&base.task().cost(), &spec.observation.names).expect("cost");
    let var: Vec<Vec<f64>> = ds
        .iter()
        .map(|d| {
            demos::exploration_variance(&mut base, d.seed, v.accel_std, 1e-4).expect("variance")
        })
        .collect();
    let train = TrainConfig {
        algo: Algo::Pi2,
        scheme: Scheme::Mdgps,
        samples: 10,
        init_variance: var[0][..du].iter().sum::<f64>() / du as f64,
        init_variance_per_action: Some(var[0][..du].to_vec()),
        pi2: Pi2Config {
            kl_step: v.kl_step,
            min_temperature: v.min_temperature,
            ..Pi2Config::default()
        },
        policy_cost_weight: v.policy_cost_weight,
        noise: v.noise,
        policy_weights: v.weights,
        policy_replay: v.replay,
        global_targets: v.targets,
        seed: v.seed,
        ..TrainConfig::default()
    };
    let conds = ds.iter().map(|d| Condition::from_seed(d.seed)).collect();
    let horizon = spec.max_episode_steps;
    let mut tr = Trainer::new(train, conds, horizon, dx, &vec![0.0; du]).expect("trainer");
    for ((l, d), var) in tr.locals.iter_mut().zip(&ds).zip(&var) {
        l.controller = arm_rows(
            &demos::tvlg_with_bandwidth(d, &mut base, dx, var, v.pd_bandwidth).expect("tvlg"),
            du,
        );
    }
    let mlp = |lr: f64| MlpGlobalConfig {
        epochs: v.epochs,
        batch: v.batch,
        learning_rate: lr,
        hidden: v.hidden.clone(),
        seed: v.seed,
        ..MlpGlobalConfig::default()
    };
    let mut pi = MlpGlobalPolicy::new(mlp(v.lr_init), dx, du, 1.0);
    pi.set_covariance(DMatrix::from_diagonal(&DVector::from_column_slice(
        &var[0][..du],
    )));
    let s = SeedSeq::new(0);
    let tests: Vec<Condition> = (0..30)
        .map(|i| Condition::from_seed(s.child(0x7e57_0000_0000 + i)))
        .collect();
    let demo_conds: Vec<Condition> = ds.iter().map(|d| Condition::from_seed(d.seed)).collect();
    let mut out = Vec::new();
    for k in 0..2 + after {
        if k == 2 {
            pi.set_learning_rate(v.lr_after);
            if global {
                let c = pi.covariance() * v.global_noise_scale;
                pi.set_covariance(c);
                tr.config.scheme = Scheme::GlobalSampling;
            }
        }
        let fresh = SeedSeq::new(SeedSeq::new(v.seed).child(0x6e65_0000 + k as u64));
        let mut instances: Vec<Condition> = (0..v.instances as u64)
            .map(|m| Condition::from_seed(fresh.child(m)))
            .collect();
        if let (Some(start), true) = (v.curriculum, k >= 2) {
            let g = (k - 2) as f64 / (after.saturating_sub(1).max(1)) as f64;
            let alpha = (start + (1.0 - start) * g).min(1.0);
            for (m, c) in instances.iter_mut().enumerate() {
                base.reset(ds[m % ds.len()].seed).expect("reset");
                let a = base.get_state();
                base.reset(c.seed).expect("reset");
                let b = base.get_state();
                c.state = Some(base.blend_states(&a, &b, alpha).expect("blend"));
            }
        }
        let stats = if k >= 2 && global {
            tr.iterate_on_instances(&mut envs, &cost, &mut pi, instances.clone())
        } else {
            tr.iterate(&mut envs, &cost, Some(&mut pi))
        }
        .expect("iteration");
        let sampled = stats.success_rate.iter().sum::<f64>() / stats.success_rate.len() as f64;
        let noisy = NoisyGlobal::new(&pi);
        let mut success = |c: &[Condition]| {
            let p: Vec<&dyn NoisyPolicy> = vec![&noisy; c.len()];
            EvalSummary::of(&evaluate(&mut envs, &p, c, horizon, &cost).expect("eval")).success_rate
        };
        let (t, d) = (success(&tests), success(&demo_conds));
        if k >= 2 && global {
            eprintln!(
                "  the policy noise-free on this iteration's instances: {:.0} %",
                100.0 * success(&instances)
            );
        }
        if k + 1 == 2 + after && std::env::var("PROBE_FAILS").is_ok() {
            diag::misses(&mut envs[0], &noisy, &tests, horizon);
        }
        if std::env::var("PROBE_TRACK").is_ok() {
            diag::tracking(&mut envs, &tr, &noisy, &demo_conds, horizon, &cost);
        }
        let loss = stats.policy_loss.unwrap_or(f64::NAN);
        eprintln!(
            "{} {} [{}] iteration {k}: samples {:.0} %, test {:.0} %, demonstrated {:.0} %, policy loss {loss:.3e}",
            spec.name,
            if global { "global" } else { "local" },
            v.name,
            100.0 * sampled,
            100.0 * t,
            100.0 * d
        );
        out.push((sampled, t, d, loss));
    }
    out
}

#[test]
#[ignore = "diagnostic, about 15 s per variant and arm"]
fn door_state_probe() {
    for (name, global, r) in table::table("arm7_door_v1", 5, table::variants()) {
        if name == "issue-33" && global {
            // The adopted settings keep the demonstrated instances solved (3 seeds: 80-100 %).
            let last = r.last().expect("iterations");
            assert!(last.2 >= 0.6, "{r:?}");
        }
    }
}

#[test]
#[ignore = "diagnostic, about a minute per variant and arm (4 minutes in all)"]
fn pickplace_state_probe() {
    // The door's list (PROBE_SET for others) is door-tuned; pick-and-place runs the baseline
    // and its own issue-33 preset (1 seed: test 0-3 % -> 17-33 %, final 20 %).
    let list = vec![Variant::default(), Variant::issue33_pickplace()];
    for (name, global, r) in table::table("arm7_pickplace_v1", 20, list) {
        // The demonstrations' controllers place the bottle in most of their noisy rollouts.
        assert!(r[0].0 >= 0.5, "{r:?}");
        if name == "issue-33-pickplace" && global {
            // ... and the policy keeps most demonstrated instances (measured 80 %).
            assert!(r.last().expect("iterations").2 >= 0.6, "{r:?}");
        }
    }
}
