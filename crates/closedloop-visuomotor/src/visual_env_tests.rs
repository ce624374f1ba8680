//! VisualEnv: the observation carries feature points that follow the scene, envs step in
//! parallel (one EGL camera per worker thread), and bad frames are refused.

use crate::trunk::FrozenTrunk;
use crate::visual_env::{Timers, VisualEnv};
use closedloop_core::Env;
use closedloop_nets::VisuomotorConfig;
use closedloop_sim::Scene;
use closedloop_traj::{Condition, Tvlg, samples::sample};
use nalgebra::{DMatrix, DVector};
use std::sync::Arc;

pub(crate) fn small_trunk(state_dim: usize, action_dim: usize) -> Arc<FrozenTrunk> {
    let cfg = VisuomotorConfig::small()
        .with_feature_maps(8)
        .with_state_dim(state_dim)
        .with_action_dim(action_dim);
    Arc::new(FrozenTrunk::random(&cfg, 3).expect("trunk"))
}

#[test]
fn observation_carries_points_that_move_with_the_scene() {
    let scene = Scene::load("arm7_door_v1").expect("scene");
    let timers = Arc::new(Timers::default());
    let mut env =
        VisualEnv::new(&scene, "shoulder", small_trunk(25, 8), timers.clone()).expect("env");
    let base = env.inner().spec().observation.dim();
    let names = env.spec().observation.names.clone();
    assert_eq!(names.len(), base + 32);
    assert_eq!(names[base], "vision:fp0:x");
    assert_eq!(names[base + 16], "vision0:fp0:x");
    let o0 = env.reset(4).expect("reset");
    assert_eq!(o0.len(), base + 32);
    assert_eq!(o0[base..base + 16], o0[base + 16..]);
    assert!(o0[base..].iter().all(|v| (-1.0..=1.0).contains(v)));
    assert_eq!(env.reset(4).expect("reset"), o0, "same seed, same frame");
    let mut o = o0.clone();
    for _ in 0..10 {
        o = env
            .step(&[1.0, -1.0, 0.5, 1.0, 1.0, 1.0, 1.0, -1.0])
            .expect("step")
            .obs;
    }
    let moved: f64 = (0..16).map(|k| (o[base + k] - o0[base + k]).abs()).sum();
    assert!(moved > 1e-3, "points did not move: {moved}");
    assert_eq!(
        o[base + 16..],
        o0[base + 16..],
        "first-frame points are kept"
    );
    let t = timers.snapshot();
    assert_eq!(t.frames, 12);
    assert!(t.render_s > 0.0 && t.net_s > 0.0 && t.sim_s > 0.0);
}

#[test]
fn rollouts_run_in_parallel_and_do_not_depend_on_the_thread_count() {
    let scene = Scene::load("arm7_door_v1").expect("scene");
    let trunk = small_trunk(25, 8);
    let timers = Arc::new(Timers::default());
    let make = |n: usize| -> Vec<VisualEnv> {
        (0..n)
            .map(|_| {
                VisualEnv::new(&scene, "shoulder", trunk.clone(), timers.clone()).expect("env")
            })
            .collect()
    };
    let mut one = make(1);
    let dx = one[0].spec().observation.dim();
    let horizon = 5;
    let c = Tvlg::new(
        vec![DMatrix::zeros(8, dx); horizon],
        vec![DVector::zeros(8); horizon],
        vec![DMatrix::identity(8, 8) * 0.1; horizon],
        0.0,
    );
    let cost = closedloop_core::ResolvedCost::resolve(
        &one[0].inner().task().cost(),
        &one[0].spec().observation.names,
    )
    .expect("cost");
    let cond = Condition::from_seed(2);
    let a = sample(&mut one, &c, &cond, 4, horizon, &cost, 9).expect("sample");
    let b = sample(&mut make(2), &c, &cond, 4, horizon, &cost, 9).expect("sample");
    assert_eq!(a.x, b.x);
}
