//! Throughput measurements of the simulator and the renderer, for `closedloop bench`.
//! The workloads match `bench/reference.py` (Python `mujoco`) step for step, so their
//! ratio is meaningful: B rollouts of T steps from the model's initial state with a fixed
//! pseudo-random control sequence, recording the full physics state after every step as
//! `mujoco.rollout` does.

use crate::render::{CameraSel, OffscreenCamera};
use crate::task::Data;
use crate::{Scene, SimError};
use mujoco_rs::prelude::{MjData, MjtState};
use rayon::prelude::*;
use std::sync::Arc;
use std::time::Instant;

/// One measured throughput.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Throughput {
    /// What was measured.
    pub what: String,
    /// Units of work (simulator steps or frames).
    pub count: u64,
    /// Wall-clock seconds.
    pub seconds: f64,
    /// count / seconds.
    pub per_second: f64,
}

impl Throughput {
    fn new(what: String, count: u64, seconds: f64) -> Self {
        Self {
            what,
            count,
            seconds,
            per_second: count as f64 / seconds.max(1e-12),
        }
    }
}

/// The control of actuator `u` at step `t` of rollout `b` (the reference computes the same).
pub fn bench_control(b: usize, t: usize, u: usize) -> f64 {
    (0.37 * (t as f64) + 1.3 * (u as f64) + 0.11 * (b as f64)).sin() * 0.5
}

fn rollout_into(data: &mut Data, b: usize, steps: usize, out: &mut [f64]) {
    let spec = MjtState::mjSTATE_FULLPHYSICS as u32;
    let n = data.model().state_size(spec);
    let ns = data.model().ffi().nsensordata as usize;
    data.reset();
    let nu = data.model().ffi().nu as usize;
    for t in 0..steps {
        for u in 0..nu {
            data.ctrl_mut()[u] = bench_control(b, t, u);
        }
        data.step();
        let row = &mut out[t * (n + ns)..(t + 1) * (n + ns)];
        data.read_state_into(spec, &mut row[..n]);
        row[n..].copy_from_slice(data.sensordata());
    }
}

/// Steps per second of `rollouts` rollouts of `steps` steps on `threads` threads (one
/// `MjData` per rollout worker), state and sensordata recorded after every step.
pub fn sim_throughput(
    scene: &Scene,
    rollouts: usize,
    steps: usize,
    threads: usize,
) -> Result<Throughput, SimError> {
    let model = Arc::clone(&scene.model);
    let n =
        model.state_size(MjtState::mjSTATE_FULLPHYSICS as u32) + model.ffi().nsensordata as usize;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| SimError::InvalidValue {
            target: "threads".into(),
            reason: e.to_string(),
        })?;
    let mut out = vec![0.0; rollouts * steps * n];
    let start = Instant::now();
    pool.install(|| {
        out.par_chunks_mut(steps * n).enumerate().for_each_init(
            || MjData::new(Arc::clone(&model)),
            |data, (b, chunk)| rollout_into(data, b, steps, chunk),
        );
    });
    let secs = start.elapsed().as_secs_f64();
    if out.iter().any(|v| !v.is_finite()) {
        return Err(SimError::Diverged {
            time_s: steps as f64 * model.opt().timestep,
        });
    }
    Ok(Throughput::new(
        format!(
            "{}: {rollouts}x{steps} steps, {threads} thread(s)",
            scene.name
        ),
        (rollouts * steps) as u64,
        secs,
    ))
}

/// Frames per second rendering `frames` frames of `width × height` from `camera`, stepping
/// the simulation between frames.
pub fn render_throughput(
    scene: &Scene,
    camera: &str,
    width: usize,
    height: usize,
    frames: usize,
) -> Result<Throughput, SimError> {
    let mut cam = OffscreenCamera::new(&scene.model, width, height, false)?;
    let sel = CameraSel::by_name(&scene.model, camera)?;
    let mut data: Data = MjData::new(Arc::clone(&scene.model));
    data.forward();
    cam.render(&mut data, sel)?; // warm-up: context and texture upload
    let start = Instant::now();
    let mut checksum = 0u64;
    for t in 0..frames {
        let nu = data.model().ffi().nu as usize;
        for u in 0..nu {
            data.ctrl_mut()[u] = bench_control(0, t, u);
        }
        data.step();
        let img = cam.render(&mut data, sel)?;
        checksum = checksum.wrapping_add(img.rgb[img.rgb.len() / 2] as u64);
    }
    let secs = start.elapsed().as_secs_f64();
    std::hint::black_box(checksum);
    Ok(Throughput::new(
        format!("{}: {width}x{height} from '{camera}'", scene.name),
        frames as u64,
        secs,
    ))
}
