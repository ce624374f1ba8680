//! Where a missing force acts: the nominal model's one-frame velocity errors mapped to
//! generalised forces, τ = M(q)·Δv / Δt, per joint dof, against what measurement noise
//! alone would give: the noise on the predicted frame (Σ_j M_ij² σ_j² / Δt²) plus the
//! anchor's noise carried over the frame, measured by re-predicting from a perturbed
//! anchor. Residual *observations* spread along the
//! kinematic chain (a spring at the shoulder also moves the elbow); the force residual
//! stays on the joint where the unmodelled effect sits.
//!
//! It needs observed joint velocities (`qvel:` dimensions); without them it reports
//! nothing. It replays the recorded commands with the nominal model and no runtime effects.

use crate::recorded::RealData;
use closedloop_core::seed::{rng_from_seed, standard_normal};
use closedloop_sim::{Scene, Shooter, elements};
use rayon::prelude::*;
use serde::Serialize;

/// One joint's share of the excess generalised-force residual.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct JointShare {
    /// Joint name.
    pub name: String,
    /// Share of the excess over noise, summed over joints (sums to 1 when any).
    pub share: f64,
    /// Mean squared force residual over its noise-only expectation, minus one.
    pub excess: f64,
}

/// Force-residual shares of every named hinge/slide joint, largest first; empty when the
/// data has no joint velocities or the scene diverges.
pub fn force_shares(
    scene: &Scene,
    data: &RealData,
    sigma: &[f64],
    episodes: &[usize],
) -> Vec<JointShare> {
    let joints = elements::joints(&scene.model);
    let nv = scene.model.ffi().nv as usize;
    let frame_s = 1.0 / data.fps;
    let parts: Vec<Option<(Vec<f64>, Vec<f64>)>> = episodes
        .par_iter()
        .map(|&e| {
            let ep = &data.episodes[e];
            let mut sim = Shooter::new(scene, &[], &data.names).ok()?;
            let vd = sim.velocity_dofs();
            if vd.iter().all(Option::is_none) {
                return None;
            }
            let (mut tau2, mut noise2) = (vec![0.0; nv], vec![0.0; nv]);
            let mut rng = rng_from_seed(0xF0 ^ e as u64);
            // One frame of the recorded command from the current (anchored) state.
            let one_frame = |sim: &mut Shooter, f: usize| -> Option<Vec<f64>> {
                for _ in 0..data.frame_skip {
                    sim.step(&ep.actions[f]).ok()?;
                }
                Some(sim.read())
            };
            for f in 0..ep.obs.len().saturating_sub(1) {
                if f == 0 {
                    sim.start(
                        ep.initial_qpos.as_deref(),
                        ep.initial_qvel.as_deref(),
                        &ep.obs[0],
                    )
                    .ok()?;
                }
                // Noise alone, by a perturbed anchor: what the same frame predicts from the
                // observation plus fresh noise of the estimated levels (contacts turn
                // position noise into large velocity changes; this counts them).
                let noisy: Vec<f64> = ep.obs[f]
                    .iter()
                    .zip(sigma)
                    .map(|(v, s)| v + s * standard_normal(&mut rng))
                    .collect();
                sim.anchor(&noisy, true);
                let moved = one_frame(&mut sim, f)?;
                sim.anchor(&ep.obs[f], true);
                let m = sim.mass_matrix();
                let pred = one_frame(&mut sim, f)?;
                for i in 0..nv {
                    let (mut t, mut carried, mut fresh) = (0.0, 0.0, 0.0);
                    for (k, d) in vd.iter().enumerate() {
                        if let Some(j) = *d {
                            let mij = m[i * nv + j];
                            t += mij * (ep.obs[f + 1][k] - pred[k]);
                            carried += mij * (moved[k] - pred[k]);
                            fresh += mij * mij * sigma[k] * sigma[k];
                        }
                    }
                    tau2[i] += (t / frame_s).powi(2);
                    noise2[i] += (carried * carried + fresh) / (frame_s * frame_s);
                }
            }
            Some((tau2, noise2))
        })
        .collect();
    let (mut tau2, mut noise2) = (vec![0.0; nv], vec![0.0; nv]);
    for p in parts {
        let Some((t, n)) = p else { return vec![] };
        tau2.iter_mut().zip(t).for_each(|(a, b)| *a += b);
        noise2.iter_mut().zip(n).for_each(|(a, b)| *a += b);
    }
    let excess: Vec<f64> = joints
        .iter()
        .map(|j| {
            let n = noise2[j.dof];
            if n > 0.0 {
                (tau2[j.dof] / n - 1.0).max(0.0)
            } else {
                0.0
            }
        })
        .collect();
    let total: f64 = excess.iter().sum();
    let mut out: Vec<JointShare> = joints
        .iter()
        .zip(&excess)
        .map(|(j, &x)| JointShare {
            name: j.name.clone(),
            share: if total > 0.0 { x / total } else { 0.0 },
            excess: x,
        })
        .collect();
    out.sort_by(|a, b| b.share.total_cmp(&a.share));
    out
}
