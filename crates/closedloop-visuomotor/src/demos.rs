//! Demonstrations (thesis Sec. 2.5.1): the thesis recorded 5 kinesthetic demonstrations per
//! task on 5 object poses; here a privileged, full-state scripted demonstrator (the task's
//! scripted controller) plays the teacher. An instance whose demonstration fails is skipped
//! and the next seed tried — as a person would redo a failed demonstration. Demonstrations
//! are stored as a LeRobot dataset (`observation.state` with the task's observation names,
//! `action`, `next.reward`, `next.success`, and `instance.seed`, the reset seed that
//! recreates the object pose), and turn into the initial TVLG controllers of PI-GPS:
//! feed-forward = the demonstrated torques plus a joint-space PD law around the demonstrated
//! arm trajectory, u_t = ū_t + K_p (q̄_t − q) + K_d (q̄̇_t − q̇), with matrix gains from the
//! arm's inertia block M(q̄_t) so that every mode of the loop is damped alike at the control
//! rate. (Diagonal gains from M's diagonal made the nearly aligned shoulder-yaw / upper-arm
//! axes' difference mode — a small inertia under the sum of two joints' damping — oscillate
//! at the sampling rate with ±20 rad/s under exploration noise.)
//!
//! Not here: how the demonstrator works (`closedloop-sim`'s tasks) and what PI2 does with
//! the controllers (`closedloop-traj`).

use crate::VisuomotorError;
use closedloop_core::{Env, SeedSeq};
use closedloop_data::{Column, Dataset, DatasetWriter, Dtype, Feature, FeatureValue};
use closedloop_sim::{MujocoEnv, Scene};
use closedloop_traj::Tvlg;
use nalgebra::{DMatrix, DVector};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// One demonstrated episode.
#[derive(Debug, Clone, PartialEq)]
pub struct Demonstration {
    /// Reset seed of the instance.
    pub seed: u64,
    /// Observations x_0 .. x_{T−1} (the state each action was taken in).
    pub states: Vec<Vec<f64>>,
    /// Actions u_0 .. u_{T−1}.
    pub actions: Vec<Vec<f64>>,
    /// Whether the task was solved at the end.
    pub success: bool,
}

/// Runs the scripted demonstrator on instance seeds drawn from `seed` until `count`
/// demonstrations succeeded (or `max_attempts` were tried); returns the successful ones and
/// the number of attempts.
pub fn record(
    scene: &Scene,
    count: usize,
    max_attempts: usize,
    seed: u64,
) -> Result<(Vec<Demonstration>, usize), VisuomotorError> {
    let mut env = MujocoEnv::new(scene, &[])?;
    let seeds = SeedSeq::new(seed);
    record_on(
        &mut env,
        (0..max_attempts as u64).map(|i| seeds.child(i)),
        count,
    )
}

/// Demonstrates the instances `seeds` in order until `count` succeeded; returns the
/// successful ones and the number tried, or an error naming how many of how many succeeded.
pub fn record_on(
    env: &mut MujocoEnv,
    seeds: impl IntoIterator<Item = u64>,
    count: usize,
) -> Result<(Vec<Demonstration>, usize), VisuomotorError> {
    let mut out = Vec::new();
    let mut tried = 0;
    for s in seeds {
        if out.len() == count {
            break;
        }
        tried += 1;
        let demo = demonstrate(env, s)?;
        if demo.success {
            out.push(demo);
        }
    }
    if out.len() < count {
        return Err(VisuomotorError::Config(format!(
            "the scripted demonstrator solved {} of {tried} instances of {}; {count} were asked for",
            out.len(),
            env.spec().name
        )));
    }
    Ok((out, tried))
}

/// One scripted episode on instance `seed`.
pub fn demonstrate(env: &mut MujocoEnv, seed: u64) -> Result<Demonstration, VisuomotorError> {
    let mut x = env.reset(seed)?;
    let (mut states, mut actions) = (Vec::new(), Vec::new());
    for _ in 0..env.spec().max_episode_steps {
        let mut u = env.scripted_action();
        env.spec().action.clip(&mut u);
        let step = env.step(&u)?;
        states.push(std::mem::replace(&mut x, step.obs));
        actions.push(u);
    }
    Ok(Demonstration {
        seed,
        states,
        actions,
        success: env.task().success(env.data()),
    })
}

/// Writes demonstrations of `env`'s task as a LeRobot dataset.
pub fn write(
    demos: &[Demonstration],
    env: &MujocoEnv,
    out: &Path,
    overwrite: bool,
) -> Result<PathBuf, VisuomotorError> {
    let spec = env.spec();
    let mut features = BTreeMap::new();
    features.insert(
        "observation.state".to_string(),
        Feature::vector(spec.observation.names.clone()),
    );
    features.insert(
        "action".to_string(),
        Feature::vector(spec.action.names.clone()),
    );
    features.insert("next.success".to_string(), Feature::scalar(Dtype::Bool));
    features.insert("instance.seed".to_string(), Feature::scalar(Dtype::Int64));
    let fps = (1.0 / spec.dt_s).round() as u32;
    let mut w = DatasetWriter::create(out, fps, Some(spec.name.clone()), features, overwrite)?;
    let task = format!("{}: scripted full-state demonstration", spec.name);
    for d in demos {
        let seed = [d.seed as i64];
        for (t, (x, u)) in d.states.iter().zip(&d.actions).enumerate() {
            let success = [d.success && t + 1 == d.states.len()];
            w.add_frame(
                &[
                    ("observation.state", FeatureValue::Floats(x)),
                    ("action", FeatureValue::Floats(u)),
                    ("next.success", FeatureValue::Bools(&success)),
                    ("instance.seed", FeatureValue::Ints(&seed)),
                ],
                &task,
            )?;
        }
        w.end_episode()?;
    }
    Ok(w.finish()?)
}

/// Reads demonstrations written by [`write`], checking them against `env`'s task: the
/// observation and action names (hence the joints and their order) must be the task's, and
/// every episode as long as the task's horizon.
pub fn read(dir: &Path, env: &MujocoEnv) -> Result<Vec<Demonstration>, VisuomotorError> {
    let ds = Dataset::open(dir)?;
    let spec = env.spec();
    let bad = |m: String| VisuomotorError::Mismatch(format!("{}: {m}", dir.display()));
    // [`write`] records the task as the dataset's robot type: one naming another of our
    // scenes is refused by name; one from elsewhere is checked by its features below.
    if let Some(r) = &ds.info.robot_type
        && r != &spec.name
        && closedloop_sim::scene::list_scenes()
            .iter()
            .any(|e| &e.name == r)
    {
        return Err(bad(format!(
            "these are demonstrations of {r}, not {}; record them with `visuomotor demos \
             --scene {}`",
            spec.name, spec.name
        )));
    }
    for (key, want) in [
        ("observation.state", &spec.observation.names),
        ("action", &spec.action.names),
    ] {
        let f = ds
            .info
            .features
            .get(key)
            .ok_or_else(|| bad(format!("no feature '{key}'")))?;
        let have = f.names.clone().unwrap_or_default();
        if &have != want {
            let first = have
                .iter()
                .zip(want.iter())
                .position(|(a, b)| a != b)
                .unwrap_or(have.len().min(want.len()));
            return Err(bad(format!(
                "'{key}' has {} dimensions, {} has {}; they first differ at {first} ({:?} vs {:?})",
                have.len(),
                spec.name,
                want.len(),
                have.get(first),
                want.get(first)
            )));
        }
    }
    let seeds = ds
        .column("instance.seed")
        .and_then(Column::ints)
        .map(<[i64]>::to_vec)
        .ok_or_else(|| bad("no integer 'instance.seed' column".into()))?;
    let (xs, us) = (
        ds.column("observation.state")
            .ok_or_else(|| bad("no states".into()))?,
        ds.column("action")
            .ok_or_else(|| bad("no actions".into()))?,
    );
    let success = match ds.column("next.success") {
        Some(Column::Bool { values, .. }) => Some(values.clone()),
        _ => None,
    };
    let mut out = Vec::new();
    for e in 0..ds.episodes.len() {
        let rows = ds
            .episode_rows(e)
            .ok_or_else(|| bad(format!("episode {e}")))?;
        if rows.len() != spec.max_episode_steps {
            return Err(bad(format!(
                "episode {e} has {} frames, {} episodes last {} steps",
                rows.len(),
                spec.name,
                spec.max_episode_steps
            )));
        }
        let row = |c: &Column, i: usize| {
            c.float_row(i)
                .map(<[f64]>::to_vec)
                .ok_or_else(|| bad(format!("frame {i} is not a float row")))
        };
        out.push(Demonstration {
            seed: seeds[rows.start] as u64,
            states: rows.clone().map(|i| row(xs, i)).collect::<Result<_, _>>()?,
            actions: rows.clone().map(|i| row(us, i)).collect::<Result<_, _>>()?,
            success: success.as_ref().is_some_and(|s| s[rows.end - 1]),
        });
    }
    Ok(out)
}

/// Per-action exploration variances for `env`'s actuators at instance `seed`'s start
/// state: a torque motor on an observed joint gets torque noise of standard deviation
/// M_jj · `accel_std` (so every joint, heavy shoulder or light wrist, is shaken by the same
/// angular acceleration, rad/s²), divided by its gear into control units; other actuators
/// (the gripper's position servo) get `other_variance`.
pub fn exploration_variance(
    env: &mut MujocoEnv,
    seed: u64,
    accel_std: f64,
    other_variance: f64,
) -> Result<Vec<f64>, VisuomotorError> {
    env.reset(seed)?;
    let spec = env.spec().clone();
    let mut out = Vec::with_capacity(spec.action.dim());
    for a in &spec.action.names {
        out.push(match observed_joint(env, a)? {
            Some((_, _, joint, actuator)) => {
                let sd = env.joint_inertia(&joint)? * accel_std / env.actuator_gear(&actuator)?;
                sd * sd
            }
            None => other_variance,
        });
    }
    Ok(out)
}

/// For an action `ctrl:<actuator>` of a torque motor on a joint whose `qpos:` and `qvel:`
/// are observed:
/// (qpos index, qvel index, joint name, actuator name).
pub(crate) fn observed_joint(
    env: &MujocoEnv,
    action: &str,
) -> Result<Option<(usize, usize, String, String)>, VisuomotorError> {
    let actuator = action.strip_prefix("ctrl:").unwrap_or(action);
    let Some(joint) = env.motor_joint(actuator)? else {
        return Ok(None);
    };
    let names = &env.spec().observation.names;
    let q = names.iter().position(|n| *n == format!("qpos:{joint}"));
    let v = names.iter().position(|n| *n == format!("qvel:{joint}"));
    Ok(match (q, v) {
        (Some(q), Some(v)) => Some((q, v, joint, actuator.to_string())),
        _ => None,
    })
}

/// The TVLG that replays `demo` with joint-space PD feedback, over observations of width
/// `dx` whose first entries are `env`'s task observation (a [`crate::VisualEnv`] appends
/// feature points after them; their gains are zero). `variance` is the initial exploration
/// variance per action. Torque motors on joints whose `qpos:` / `qvel:` are observed get
/// the PD law; other actuators (the gripper's position servo) replay their command.
pub fn tvlg(
    demo: &Demonstration,
    env: &mut MujocoEnv,
    dx: usize,
    variance: &[f64],
) -> Result<Tvlg, VisuomotorError> {
    tvlg_with_bandwidth(demo, env, dx, variance, 1.0)
}

/// [`tvlg`] with the PD loop's natural frequency scaled by `bandwidth` (1: ωn = 1/(4 dt);
/// the loop stays critically damped: Kp = s² M/(16 dt²), Kd = s M/(2 dt)).
pub fn tvlg_with_bandwidth(
    demo: &Demonstration,
    env: &mut MujocoEnv,
    dx: usize,
    variance: &[f64],
    bandwidth: f64,
) -> Result<Tvlg, VisuomotorError> {
    let spec = env.spec().clone();
    let (du, horizon) = (spec.action.dim(), demo.actions.len());
    if variance.len() != du {
        return Err(VisuomotorError::Config(format!(
            "{} variances for {du} actions",
            variance.len()
        )));
    }
    env.reset(demo.seed)?;
    let dt = spec.dt_s;
    // (action index, qpos index, qvel index, joint, gear) of each torque motor on an
    // observed joint.
    let mut pd = Vec::with_capacity(du);
    for (i, a) in spec.action.names.iter().enumerate() {
        if let Some((q, v, joint, actuator)) = observed_joint(env, a)? {
            pd.push((i, q, v, joint, env.actuator_gear(&actuator)?));
        }
    }
    if pd.is_empty() {
        return Err(VisuomotorError::Mismatch(format!(
            "{}: no actuator drives an observed joint, so the TVLG would have no feedback",
            spec.name
        )));
    }
    let joints: Vec<&str> = pd.iter().map(|p| p.3.as_str()).collect();
    let n = pd.len();
    // Kd = M/(2 dt), Kp = M/(16 dt²) with M at each demonstrated pose: every mode of the
    // sampled loop gets kd·dt/m = ½ and critical damping (ωn = 1/(4 dt)).
    let (kd, kp) = (
        0.5 * bandwidth / dt,
        bandwidth * bandwidth / (16.0 * dt * dt),
    );
    let mut gains = Vec::with_capacity(horizon);
    let mut offsets = Vec::with_capacity(horizon);
    for (x, u) in demo.states.iter().zip(&demo.actions) {
        let at: Vec<(&str, f64)> = pd.iter().map(|p| (p.3.as_str(), x[p.1])).collect();
        env.place_joints(&at)?;
        let m = env.inertia_matrix(&joints)?;
        let mut k = DMatrix::zeros(du, dx);
        let mut off = DVector::from_column_slice(u);
        for (a, &(i, _, _, _, gear)) in pd.iter().enumerate() {
            for (b, &(_, q, v, _, _)) in pd.iter().enumerate() {
                let mab = m[a * n + b] / gear;
                k[(i, q)] = -kp * mab;
                k[(i, v)] = -kd * mab;
                off[i] += kp * mab * x[q] + kd * mab * x[v];
            }
        }
        gains.push(k);
        offsets.push(off);
    }
    let cov = DMatrix::from_diagonal(&DVector::from_column_slice(variance));
    Ok(Tvlg::new(gains, offsets, vec![cov; horizon], 0.0))
}
