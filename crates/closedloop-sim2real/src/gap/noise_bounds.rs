//! What the data allow the noise model to be, whatever model it is fitted under: the lag
//! fit of [`super::noise_model`] cannot tell a missed effect from noise, and left alone
//! it holds a missing spring as process noise and then accepts the model that misses it.
//!
//! - Measurement noise per dimension lies within [`LOW`]× the smaller and [`HIGH`]× the
//!   larger of two direct estimates: the model-free one ([`super::score::noise_levels`],
//!   high-order differences — noise plus whatever of the signal is not smooth) and the
//!   corrected model's one-frame one. On an encoder's grid ([`super::quantise`]) both are
//!   medians of whole steps, so there it is only bounded below, by the rounding.
//! - White process noise (a velocity increment `w` per frame) shows in the model-free
//!   estimate as well: a k-th difference of a velocity holds the (k−1)-th difference of
//!   `w`, so σ_mf² ≥ s_w² · C(2k−2, k−1) / C(2k, k) ≥ 0.273 s_w² for orders up to 6, and
//!   s_w ≤ [`VELOCITY_BOUND`] σ_mf; observed by position only, Δᵏq holds Δt Δᵏ⁻²w and
//!   s_w ≤ [`POSITION_BOUND`] σ_mf / Δt. The force bound is M_jj s_w / Δt.
//!
//! It does not fit anything.

use super::evaluate::Evaluator;
use super::noise_model;
use super::quantise::{self, Grid};

/// Lower bound on a dimension's measurement noise, relative to the smaller direct estimate.
pub const LOW: f64 = 0.7;
/// Upper bound, relative to the larger direct estimate.
pub const HIGH: f64 = 1.2;
/// s_w ≤ this × a velocity's model-free level: 1 / √(C(10, 5) / C(12, 6)) = 1.91, rounded up.
pub const VELOCITY_BOUND: f64 = 2.0;
/// s_w ≤ this × a position's model-free level / Δt: 1 / √(C(8, 4) / C(12, 6)) = 3.63,
/// rounded up.
pub const POSITION_BOUND: f64 = 3.7;

/// Bounds of the noise model's levels.
#[derive(Debug, Clone, PartialEq)]
pub struct NoiseBounds {
    /// Per observed dimension: (lowest, highest) measurement σ.
    pub measurement: Vec<(f64, f64)>,
    /// Per dof: the largest process-noise force (N or N·m).
    pub process: Vec<f64>,
    /// Per observed dimension: the grid its readings sit on, if any.
    pub grid: Vec<Option<Grid>>,
}

/// The bounds from the model-free levels `model_free` and the one-frame levels
/// `one_step` (both per observed dimension); `None` if the scene cannot be loaded.
pub fn bounds(ev: &Evaluator<'_>, model_free: &[f64], one_step: &[f64]) -> Option<NoiseBounds> {
    let data = ev.data;
    // On an encoder's grid the direct estimates are medians of whole steps, not levels:
    // such a dimension's noise is bounded below by the rounding alone and not above, and
    // its process bound is taken from the step.
    let grids = quantise::detect(data);
    let measurement = model_free
        .iter()
        .zip(one_step)
        .zip(&grids)
        .map(|((a, b), g)| match g {
            Some(g) => (g.variance().sqrt(), f64::INFINITY),
            None => (LOW * a.min(*b), HIGH * a.max(*b)),
        })
        .collect();
    let level: Vec<f64> = model_free
        .iter()
        .zip(&grids)
        .map(|(a, g)| g.map_or(*a, |g| a.max(g.step)))
        .collect();
    let sim = noise_model::started(ev, 0)?;
    let nv = sim.nv();
    let m = sim.mass_matrix();
    let frame_s = 1.0 / data.fps;
    // Per dof: the tightest velocity-increment bound its observed dimensions give.
    let mut increment: Vec<Option<f64>> = vec![None; nv];
    let tighten = |slot: &mut Option<f64>, v: f64| *slot = Some(slot.map_or(v, |s| s.min(v)));
    for (k, d) in sim.velocity_dofs().into_iter().enumerate() {
        if let Some(d) = d.filter(|&d| d < nv) {
            tighten(&mut increment[d], VELOCITY_BOUND * level[k]);
        }
    }
    for (k, d) in sim.position_dofs().into_iter().enumerate() {
        if let Some(d) = d.filter(|&d| d < nv) {
            tighten(&mut increment[d], POSITION_BOUND * level[k] / frame_s);
        }
    }
    // Dofs no dimension observes: the loosest bound of the others.
    let loosest = increment.iter().flatten().copied().fold(0.0f64, f64::max);
    let process = (0..nv)
        .map(|j| m[j * nv + j].max(0.0) * increment[j].unwrap_or(loosest) / frame_s)
        .collect();
    Some(NoiseBounds {
        measurement,
        process,
        grid: grids,
    })
}
