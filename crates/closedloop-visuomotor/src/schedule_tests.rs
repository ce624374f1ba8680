//! The gripper schedule: taken from the demonstrations' open-loop actuator only, and
//! applied by the env whatever the policy commands.

use crate::demos;
use crate::schedule::ActionSchedule;
use crate::visual_env::{Timers, VisualEnv};
use crate::visual_env_tests::small_trunk;
use closedloop_core::Env;
use closedloop_sim::{MujocoEnv, Scene};
use std::sync::Arc;

#[test]
fn the_schedule_covers_the_gripper_and_the_env_obeys_it() {
    let scene = Scene::load("arm7_door_v1").expect("scene");
    let (demos, _) = demos::record(&scene, 2, 10, 4).expect("record");
    let base = MujocoEnv::new(&scene, &[]).expect("env");
    let s = ActionSchedule::from_demonstrations(&demos, &base).expect("schedule");
    assert_eq!(s.names, vec!["ctrl:gripper".to_string()]);
    assert_eq!(s.dims.len(), 1);
    assert_eq!(s.values.len(), demos[0].actions.len());
    // The demonstrator opens, then closes on the handle.
    let g: Vec<f64> = s.values.iter().map(|r| r[0]).collect();
    assert!(g[0] > 0.5 && g[g.len() - 1] < -0.5, "{g:?}");
    let mut u = vec![0.0; base.spec().action.dim()];
    s.apply(g.len() + 5, &mut u);
    assert_eq!(
        u[s.dims[0]],
        g[g.len() - 1],
        "the last row holds past the end"
    );

    // A policy that keeps commanding "open": the env closes the gripper on schedule.
    let mut env = VisualEnv::new(
        &scene,
        "shoulder",
        small_trunk(25, 8),
        Arc::new(Timers::default()),
    )
    .expect("env");
    let finger = env
        .spec()
        .observation
        .names
        .iter()
        .position(|n| n == "qpos:finger_l")
        .expect("finger");
    let finger_after = |env: &mut VisualEnv| {
        env.reset(demos[0].seed).expect("reset");
        let mut open = vec![0.0; 8];
        open[s.dims[0]] = 1.0;
        let mut x = Vec::new();
        for _ in 0..g.len() {
            x = env.step(&open).expect("step").obs;
        }
        x[finger]
    };
    let unscheduled = finger_after(&mut env);
    env.set_schedule(s.clone());
    let scheduled = finger_after(&mut env);
    assert!(
        scheduled < 0.5 * unscheduled,
        "finger {scheduled:.4} m with the schedule vs {unscheduled:.4} m without"
    );
}
