//! A diagnostic of the Fig. 2.7 pipelines without vision: the same demonstrations,
//! PD-feedback TVLGs, 2 MDGPS-PI2 initialisation iterations and 5 (door) or 20
//! (pick-and-place) global-sampling or more local iterations, but the global policy is
//! closedloop-rl's full-state MLP (robot state and the object's state and pose: everything
//! the camera would have to supply) and the seven arm torques are its only outputs (the
//! gripper follows the demonstrations' schedule, as in the visuomotor run). No curriculum
//! and the door's learning rate for both. It separates what the trajectory-centric machinery achieves
//! from what the 80×64 feature points lose, in seconds rather than the 20 minutes of the
//! rendered run. Run with
//! `cargo test -p closedloop-repro --lib state_probe -- --ignored --nocapture`.

use closedloop_core::{BoxSpace, CoreError, Env, EnvSpec, EnvState, ResolvedCost, SeedSeq, Step};
use closedloop_rl::global_policy::{MlpGlobalConfig, MlpGlobalPolicy};
use closedloop_sim::{MujocoEnv, Scene};
use closedloop_traj::eval::{EvalSummary, evaluate};
use closedloop_traj::pi2::Pi2Config;
use closedloop_traj::policy::{GlobalPolicy, NoisyGlobal};
use closedloop_traj::{Algo, Condition, NoisyPolicy, Scheme, TrainConfig, Trainer, Tvlg};
use closedloop_visuomotor::demos;
use nalgebra::{DMatrix, DVector};

/// The door env with its last action (the gripper) taken off the action space and played
/// from a schedule.
struct ArmOnly {
    env: MujocoEnv,
    spec: EnvSpec,
    gripper: Vec<f64>,
    t: usize,
}

impl Env for ArmOnly {
    fn spec(&self) -> &EnvSpec {
        &self.spec
    }
    fn reset(&mut self, seed: u64) -> Result<Vec<f64>, CoreError> {
        self.t = 0;
        self.env.reset(seed)
    }
    fn step(&mut self, a: &[f64]) -> Result<Step, CoreError> {
        let mut u = a.to_vec();
        u.push(self.gripper[self.t.min(self.gripper.len() - 1)]);
        self.t += 1;
        self.env.step(&u)
    }
    fn get_state(&self) -> EnvState {
        self.env.get_state()
    }
    fn set_state(&mut self, s: &EnvState) -> Result<(), CoreError> {
        self.t = 0;
        self.env.set_state(s)
    }
    fn observe(&self) -> Vec<f64> {
        self.env.observe()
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

/// Test and demonstrated-instance success after every iteration on `scene` (2 + `after`
/// iterations).
fn run(scene: &str, global: bool, after: usize) -> Vec<(f64, f64, f64)> {
    let scene = Scene::load(scene).expect("scene");
    let (ds, _) = demos::record(&scene, 5, 20, 0).expect("demos");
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
    let mut envs: Vec<ArmOnly> = (0..2)
        .map(|_| ArmOnly {
            env: MujocoEnv::new(&scene, &[]).expect("env"),
            spec: spec.clone(),
            gripper: gripper.clone(),
            t: 0,
        })
        .collect();
    let dx = spec.observation.dim();
    let cost = ResolvedCost::resolve(&base.task().cost(), &spec.observation.names).expect("cost");
    let var: Vec<Vec<f64>> = ds
        .iter()
        .map(|d| demos::exploration_variance(&mut base, d.seed, 1.0, 1e-4).expect("variance"))
        .collect();
    let train = TrainConfig {
        algo: Algo::Pi2,
        scheme: Scheme::Mdgps,
        samples: 10,
        init_variance: var[0][..du].iter().sum::<f64>() / du as f64,
        init_variance_per_action: Some(var[0][..du].to_vec()),
        pi2: Pi2Config {
            kl_step: 1.0,
            ..Pi2Config::default()
        },
        policy_cost_weight: 0.01,
        seed: 0,
        ..TrainConfig::default()
    };
    let conds = ds.iter().map(|d| Condition::from_seed(d.seed)).collect();
    let horizon = spec.max_episode_steps;
    let mut tr = Trainer::new(train, conds, horizon, dx, &vec![0.0; du]).expect("trainer");
    for ((l, d), v) in tr.locals.iter_mut().zip(&ds).zip(&var) {
        l.controller = arm_rows(&demos::tvlg(d, &mut base, dx, v).expect("tvlg"), du);
    }
    let mut pi = MlpGlobalPolicy::new(MlpGlobalConfig::default(), dx, du, 1.0);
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
        if k == 2 && global {
            let c = pi.covariance() * 2.0;
            pi.set_covariance(c);
            tr.config.scheme = Scheme::GlobalSampling;
        }
        let stats = tr
            .iterate(&mut envs, &cost, Some(&mut pi))
            .expect("iteration");
        let sampled = stats.success_rate.iter().sum::<f64>() / stats.success_rate.len() as f64;
        let noisy = NoisyGlobal::new(&pi);
        let mut success = |c: &[Condition]| {
            let p: Vec<&dyn NoisyPolicy> = vec![&noisy; c.len()];
            EvalSummary::of(&evaluate(&mut envs, &p, c, horizon, &cost).expect("eval")).success_rate
        };
        let (t, d) = (success(&tests), success(&demo_conds));
        eprintln!(
            "{} {} iteration {k}: samples {:.0} %, test {:.0} %, demonstrated {:.0} %",
            spec.name,
            if global { "global" } else { "local" },
            100.0 * sampled,
            100.0 * t,
            100.0 * d
        );
        out.push((sampled, t, d));
    }
    out
}

#[test]
#[ignore = "diagnostic, about 25 s"]
fn door_state_probe() {
    for global in [true, false] {
        let r = run("arm7_door_v1", global, 5);
        // The initialisation imitates the demonstrations: at least 3 of the 5 instances.
        assert!(r[1].2 >= 0.6, "{r:?}");
    }
}

#[test]
#[ignore = "diagnostic, about a minute"]
fn pickplace_state_probe() {
    for global in [true, false] {
        let r = run("arm7_pickplace_v1", global, 20);
        // The demonstrations' controllers place the bottle in most of their noisy rollouts.
        assert!(r[0].0 >= 0.5, "{r:?}");
    }
}
