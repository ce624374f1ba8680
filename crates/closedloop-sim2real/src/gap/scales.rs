//! Physical scales read off the recorded data, so that every candidate's search space fits
//! the robot at hand without a table of known scenes: command and actuator-force sizes per
//! actuator, force, speed and acceleration sizes per joint, the spread of every observed
//! dimension. It estimates sizes only; nothing here is fitted.

use crate::recorded::RealData;
use closedloop_sim::Scene;
use closedloop_sim::elements;

/// Sizes per actuator (by actuator id), per joint (in [`elements::joints`] order) and per
/// observed dimension.
#[derive(Debug, Clone, PartialEq)]
pub struct DataScales {
    /// RMS recorded command per actuator (command units).
    pub command_rms: Vec<f64>,
    /// Largest |gear × actuator force| per actuator over the data (N·m or N).
    pub force_max: Vec<f64>,
    /// RMS actuator force on each joint (N·m or N); the median of the driven joints' for
    /// joints nothing drives.
    pub joint_force: Vec<f64>,
    /// RMS speed of each joint (rad/s or m/s); 1 where the joint is not observed.
    pub joint_speed: Vec<f64>,
    /// RMS acceleration of each joint (rad/s² or m/s²); 10 where not observed.
    pub joint_accel: Vec<f64>,
    /// Standard deviation of each observed dimension over the data.
    pub obs_spread: Vec<f64>,
}

fn rms(v: &[f64]) -> f64 {
    (v.iter().map(|x| x * x).sum::<f64>() / v.len().max(1) as f64).sqrt()
}

fn median(mut v: Vec<f64>) -> Option<f64> {
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied()
}

impl DataScales {
    /// Measures `data` (recorded on `scene`).
    pub fn measure(scene: &Scene, data: &RealData) -> Self {
        let m = &scene.model;
        let nu = m.ffi().nu as usize;
        let joints = elements::joints(m);
        let acts = elements::actuators(m);
        let frame_s = 1.0 / data.fps;
        let col = |prefix: &str, joint: &str| {
            data.names
                .iter()
                .position(|n| *n == format!("{prefix}:{joint}"))
        };
        // Per joint: observed speeds (qvel, else differenced qpos) and accelerations.
        let mut speed = Vec::new();
        let mut accel = Vec::new();
        let mut q_of: Vec<Option<usize>> = Vec::new();
        let mut v_of: Vec<Option<usize>> = Vec::new();
        for j in &joints {
            let (qc, vc) = (col("qpos", &j.name), col("qvel", &j.name));
            q_of.push(qc);
            v_of.push(vc);
            let mut vs = Vec::new();
            let mut acc = Vec::new();
            for ep in &data.episodes {
                let v: Vec<f64> = match (vc, qc) {
                    (Some(c), _) => ep.obs.iter().map(|o| o[c]).collect(),
                    (None, Some(c)) => ep
                        .obs
                        .windows(2)
                        .map(|w| (w[1][c] - w[0][c]) / frame_s)
                        .collect(),
                    _ => vec![],
                };
                acc.extend(v.windows(2).map(|w| (w[1] - w[0]) / frame_s));
                vs.extend(v);
            }
            speed.push(if vs.is_empty() {
                1.0
            } else {
                rms(&vs).max(1e-6)
            });
            accel.push(if acc.is_empty() {
                10.0
            } else {
                rms(&acc).max(1e-6)
            });
        }
        let mut command_rms = vec![1.0; nu];
        let mut force_max = vec![1.0; nu];
        let mut per_joint: Vec<Vec<f64>> = vec![Vec::new(); joints.len()];
        for a in &acts {
            let k = a.joint.and_then(|j| joints.iter().position(|x| x.id == j));
            let (mut us, mut fs) = (Vec::new(), Vec::new());
            for ep in &data.episodes {
                for (o, u) in ep.obs.iter().zip(&ep.actions) {
                    let q = k.and_then(|k| q_of[k]).map_or(0.0, |c| o[c]);
                    let qd = k.and_then(|k| v_of[k]).map_or(0.0, |c| o[c]);
                    let f = a.gain * u[a.id] + a.bias[0] + a.bias[1] * q + a.bias[2] * qd;
                    us.push(u[a.id]);
                    fs.push(a.gear * f);
                }
            }
            command_rms[a.id] = rms(&us).max(1e-9);
            force_max[a.id] = fs.iter().fold(0.0f64, |x, f| x.max(f.abs())).max(1e-9);
            if let Some(k) = k {
                per_joint[k].extend(fs);
            }
        }
        let driven: Vec<f64> = per_joint
            .iter()
            .filter(|f| !f.is_empty())
            .map(|f| rms(f))
            .collect();
        let fallback = median(driven).unwrap_or(1.0);
        let joint_force = per_joint
            .iter()
            .map(|f| if f.is_empty() { fallback } else { rms(f) }.max(1e-9))
            .collect();
        let obs_spread = (0..data.names.len())
            .map(|k| {
                let all: Vec<f64> = data
                    .episodes
                    .iter()
                    .flat_map(|e| e.obs.iter().map(move |o| o[k]))
                    .collect();
                let mean = all.iter().sum::<f64>() / all.len().max(1) as f64;
                let c: Vec<f64> = all.iter().map(|x| x - mean).collect();
                rms(&c).max(1e-9)
            })
            .collect();
        Self {
            command_rms,
            force_max,
            joint_force,
            joint_speed: speed,
            joint_accel: accel,
            obs_spread,
        }
    }
}
