//! The pose-imitation metric and its refusals: exact predictions score zero, the mean pose
//! about one; a row without anything to regress on is refused.

use crate::dataset::{Sequence, SequenceSet, ViewFrames};
use crate::pose_imitation::{Supervision, joint_error, train_pose};
use crate::train::TrainConfig;
use closedloop_nets::Backend;

fn set(poses: Vec<Vec<[f64; 4]>>) -> SequenceSet {
    let sequences = poses
        .into_iter()
        .enumerate()
        .map(|(i, p)| {
            let v = |c: &str| ViewFrames {
                camera: c.into(),
                fps: 10,
                frames: vec![vec![0; 3 * 96 * 96]; p.len()],
            };
            let mut s = Sequence::from_views(i, vec![v("a"), v("b")]).expect("views");
            s.pose = Some(p);
            s
        })
        .collect();
    SequenceSet {
        views: vec!["a".into(), "b".into()],
        fps: 10,
        width: 96,
        height: 96,
        sequences,
    }
}

#[test]
fn exact_predictions_score_zero_and_the_mean_pose_about_one() {
    let poses: Vec<Vec<[f64; 4]>> = (0..3)
        .map(|s| {
            (0..20)
                .map(|t| {
                    [
                        0.01 * t as f64,
                        -0.02 * s as f64,
                        0.2,
                        0.05 * t as f64 - 0.5,
                    ]
                })
                .collect()
        })
        .collect();
    let test = set(poses.clone());
    let e = joint_error(&test, &poses).expect("error");
    assert!(
        e.position_cm < 1e-9 && e.roll_deg < 1e-9 && e.normalised < 1e-9,
        "{e:?}"
    );
    let n = 60.0;
    let mean = [0, 1, 2, 3].map(|j| poses.iter().flatten().map(|p| p[j]).sum::<f64>() / n);
    let constant: Vec<Vec<[f64; 4]>> = poses.iter().map(|p| vec![mean; p.len()]).collect();
    let m = joint_error(&test, &constant).expect("error");
    assert!((0.6..1.2).contains(&m.normalised), "{m:?}");
    assert!(m.position_cm > 1.0 && m.roll_deg > 5.0);
}

#[test]
fn a_row_with_nothing_to_regress_on_is_refused() {
    let s = set(vec![vec![[0.0; 4]; 10]; 2]);
    // Neither sequence has a spec saying it is the robot, and no human one is labelled.
    let e = train_pose(
        &s,
        &[],
        Supervision::Human,
        &TrainConfig::default(),
        Backend::Flex,
    )
    .err()
    .expect("refused")
    .to_string();
    assert!(e.contains("no sequence to regress on"), "{e}");
}
