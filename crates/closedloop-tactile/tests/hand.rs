//! The simulated hand's grasp trials in real MuJoCo (scene `hand3_tactile_v1`).

use closedloop_sim::Scene;
use closedloop_tactile::dataset::{read_trials, write_trials};
use closedloop_tactile::hand::{
    CollectSpec, FINGERS, GraspObject, HandSim, STATE_DIMS, TrialConfig, collect, trial,
};
use closedloop_tactile::image::ELECTRODES;

fn scene() -> Scene {
    Scene::load("hand3_tactile_v1").expect("scene")
}

/// The noise-free top grasp of the cylinder holds through the shake; its window is
/// 65 + 65 frames of 57 electrodes and 13 state values, with contact on two fingertips at least
/// at the lift and the object's weight on the wrist after it.
#[test]
fn the_nominal_grasp_holds_and_records_its_window() {
    let cfg = TrialConfig::default();
    let mut sim = HandSim::new(&scene(), GraspObject::Cylinder, cfg.clone()).expect("hand");
    let rec = sim
        .grasp(cfg.nominal_pose(GraspObject::Cylinder))
        .expect("grasp");
    let w = cfg.window_frames();
    assert_eq!(w, 65);
    assert_eq!(rec.sequence.len(), 2 * w);
    assert!(
        rec.sequence
            .tactile
            .iter()
            .all(|f| f.len() == FINGERS * ELECTRODES)
    );
    assert!(rec.sequence.state.iter().all(|f| f.len() == STATE_DIMS));
    let at_lift = &rec.sequence.tactile[w];
    let touching = (0..FINGERS)
        .filter(|f| {
            at_lift[f * ELECTRODES..(f + 1) * ELECTRODES]
                .iter()
                .sum::<f64>()
                > 0.5
        })
        .count();
    assert!(
        touching >= 2,
        "{touching} fingertips feel the cylinder at the lift"
    );
    let before: f64 = rec.sequence.tactile[0].iter().sum();
    assert!(before < 1e-6, "no contact 650 ms before the lift: {before}");
    assert!(
        sim.object_height() > cfg.held_above_m,
        "lifted to {}",
        sim.object_height()
    );
    assert!(
        sim.shake().expect("shake"),
        "the nominal cylinder grasp holds"
    );
}

/// A trial is a function of its seed; grasping far off the object fails the shake; a
/// regrasp moves the last pose by the (clamped) adjustment.
#[test]
fn trials_are_deterministic_and_regrasps_move_the_pose() {
    let cfg = TrialConfig::default();
    let mut sim = HandSim::new(&scene(), GraspObject::Box, cfg.clone()).expect("hand");
    let a = trial(&mut sim, 1.0, 7).expect("trial");
    let b = trial(&mut sim, 1.0, 7).expect("trial");
    assert_eq!(a, b);
    let mut off = cfg.nominal_pose(GraspObject::Box);
    off[1] += 0.12;
    sim.grasp(off).expect("grasp");
    assert!(
        !sim.shake().expect("shake"),
        "a grasp 12 cm beside the box holds nothing"
    );
    let (rec, made) = sim
        .regrasp(&[0.0, -0.5, 0.0, 0.0, 0.0, 0.1])
        .expect("regrasp");
    assert_eq!(made, [0.0, -cfg.max_adjustment[1], 0.0, 0.0, 0.0, 0.1]);
    assert!((rec.pose[1] - (off[1] - cfg.max_adjustment[1])).abs() < 1e-12);
    assert_eq!(rec.sequence.len(), 2 * cfg.window_frames());
}

/// Collected sets do not depend on the thread count and survive the dataset round trip.
#[test]
fn collected_trials_round_trip_through_a_lerobot_dataset() {
    let cfg = TrialConfig::default();
    let spec = |threads| CollectSpec {
        objects: vec![GraspObject::Ball, GraspObject::Novel],
        trials: 2,
        noise_scale: 1.0,
        seed: 3,
        threads,
    };
    let one = collect(&scene(), &cfg, &spec(1), &|_, _| {}).expect("collect");
    let two = collect(&scene(), &cfg, &spec(2), &|_, _| {}).expect("collect");
    assert_eq!(one, two);
    assert_eq!(one.len(), 4);
    assert_eq!(one[2].object, GraspObject::Novel);
    let dir = std::env::temp_dir().join(format!("closedloop-grasps-{}", std::process::id()));
    write_trials(&dir, &one, true).expect("write");
    let back = read_trials(&dir).expect("read");
    assert_eq!(back.len(), one.len());
    for (a, b) in back.iter().zip(&one) {
        assert_eq!((a.object, a.held), (b.object, b.held));
        // Stored as float32, as LeRobot's float features are.
        assert!(
            a.pose
                .iter()
                .zip(&b.pose)
                .all(|(x, y)| (x - y).abs() < 1e-6)
        );
        for (x, y) in a
            .sequence
            .tactile
            .iter()
            .flatten()
            .zip(b.sequence.tactile.iter().flatten())
        {
            assert!((x - y).abs() <= 1e-6 * (1.0 + y.abs()), "{x} vs {y}");
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
