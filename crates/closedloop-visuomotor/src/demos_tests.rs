//! Demonstrations: recorded, stored, read back, refused by the wrong scene, and replayed by
//! their TVLG to the same outcome.

use crate::demos;
use closedloop_core::Env;
use closedloop_sim::{MujocoEnv, Scene};

#[test]
fn demonstrations_round_trip_and_their_tvlg_replays_them() {
    let scene = Scene::load("arm7_door_v1").expect("scene");
    let (demos, tried) = demos::record(&scene, 2, 10, 7).expect("record");
    assert_eq!(demos.len(), 2);
    assert!(tried >= 2);
    let mut env = MujocoEnv::new(&scene, &[]).expect("env");
    let dir = tempfile::tempdir().expect("tmp");
    let path = dir.path().join("demos");
    demos::write(&demos, &env, &path, false).expect("write");
    let back = demos::read(&path, &env).expect("read");
    assert_eq!(back.len(), 2);
    assert_eq!(back[0].seed, demos[0].seed);
    assert!(back.iter().all(|d| d.success));
    for (a, b) in back[1].states.iter().zip(&demos[1].states) {
        for (p, q) in a.iter().zip(b) {
            assert!((p - q).abs() < 1e-5 * (1.0 + q.abs()), "{p} vs {q}");
        }
    }
    // Noise-free replay of the TVLG on the demonstrated instance solves it again.
    let dx = env.spec().observation.dim();
    let c = demos::tvlg(&back[0], &mut env, dx, &[0.01; 8]).expect("tvlg");
    let mut x = env.reset(back[0].seed).expect("reset");
    for t in 0..back[0].actions.len() {
        let u = c.mean_action(t, &x);
        x = env.step(u.as_slice()).expect("step").obs;
    }
    assert!(env.task().success(env.data()), "the TVLG replay failed");

    // The pick-and-place task refuses door demonstrations, naming both scenes and the fix.
    let other =
        MujocoEnv::new(&Scene::load("arm7_pickplace_v1").expect("scene"), &[]).expect("env");
    let e = demos::read(&path, &other)
        .expect_err("wrong scene")
        .to_string();
    assert!(
        e.contains("demonstrations of arm7_door_v1, not arm7_pickplace_v1")
            && e.contains("--scene arm7_pickplace_v1")
            && !e.contains('\n'),
        "{e}"
    );
}

/// Under exploration noise the TVLG's feedback keeps the arm near the demonstrated
/// velocities: a mis-damped mode would show as a sampling-rate oscillation (it reached
/// ±20 rad/s with per-joint diagonal gains).
#[test]
fn noisy_tvlg_rollouts_stay_near_the_demonstration() {
    use closedloop_core::seed::{rng_from_seed, standard_normal};
    let scene = Scene::load("arm7_door_v1").expect("scene");
    let (demos, _) = demos::record(&scene, 3, 10, 0).expect("record");
    let mut env = MujocoEnv::new(&scene, &[]).expect("env");
    let dx = env.spec().observation.dim();
    let names = env.spec().observation.names.clone();
    let vel: Vec<usize> = (0..names.len())
        .filter(|&i| names[i].starts_with("qvel:joint"))
        .collect();
    assert_eq!(vel.len(), 7);
    let mut rng = rng_from_seed(3);
    for demo in &demos {
        let var = demos::exploration_variance(&mut env, demo.seed, 1.0, 1e-4).expect("var");
        let c = demos::tvlg(demo, &mut env, dx, &var).expect("tvlg");
        let mut worst = 0.0f64;
        let mut x = env.reset(demo.seed).expect("reset");
        for t in 0..demo.actions.len() {
            let mut u = c.mean_action(t, &x);
            for (ui, v) in u.iter_mut().zip(&var) {
                *ui += v.sqrt() * standard_normal(&mut rng);
            }
            x = env.step(u.as_slice()).expect("step").obs;
            if let Some(next) = demo.states.get(t + 1) {
                for &i in &vel {
                    worst = worst.max((x[i] - next[i]).abs());
                }
            }
        }
        assert!(
            worst < 1.5,
            "seed {}: a joint velocity strayed {worst:.2} rad/s from the demonstration",
            demo.seed
        );
    }
}
