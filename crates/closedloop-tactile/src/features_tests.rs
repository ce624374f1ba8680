use super::*;
use closedloop_core::seed::{rng_from_seed, standard_normal};

/// A synthetic 3-fingertip grasp whose contact sits at electrode `at` and grows over
/// `frames` frames.
fn grasp(frames: usize, at: usize, seed: u64) -> GraspSequence {
    let mut rng = rng_from_seed(seed);
    let mut g = GraspSequence::default();
    for t in 0..frames {
        let mut row = vec![0.0; 3 * ELECTRODES];
        for f in 0..3 {
            row[f * ELECTRODES + (at + f) % ELECTRODES] = t as f64 / frames as f64;
            row[f * ELECTRODES + (at + f + 1) % ELECTRODES] =
                0.5 * t as f64 / frames as f64 + 0.01 * standard_normal(&mut rng).abs();
        }
        g.tactile.push(row);
        g.state.push((0..13).map(|k| (k * t) as f64).collect());
    }
    g
}

fn small() -> GraspFeatureConfig {
    GraspFeatureConfig {
        ksvd: KsvdConfig {
            atoms: 8,
            iterations: 3,
            ..KsvdConfig::default()
        },
        ..GraspFeatureConfig::default()
    }
}

/// Descriptors have 3 × S × T × M values (+ T × 13 with the state), and a stored
/// extractor describes grasps exactly as the learned one.
#[test]
fn descriptors_have_their_size_and_survive_serialisation() {
    let gs: Vec<GraspSequence> = (0..6).map(|i| grasp(20, i, i as u64)).collect();
    let refs: Vec<&GraspSequence> = gs.iter().collect();
    let f = GraspFeatures::learn(&refs, &small()).expect("learn");
    let d = f.describe(&gs[0]).expect("describe");
    assert_eq!(d.len(), 3 * 5 * 7 * 8);
    assert!(d.iter().any(|v| *v > 0.0));
    let json = serde_json::to_string(&f).expect("serialise");
    let back: GraspFeatures = serde_json::from_str(&json).expect("deserialise");
    assert_eq!(
        back.describe(&gs[3]).expect("describe"),
        f.describe(&gs[3]).expect("describe")
    );

    let with_state = GraspFeatures::learn(
        &refs,
        &GraspFeatureConfig {
            with_state: true,
            ..small()
        },
    )
    .expect("learn");
    let d = with_state.describe(&gs[0]).expect("describe");
    assert_eq!(d.len(), 3 * 5 * 7 * 8 + 7 * 13);
    // The pooled state's first cell is the max over all frames of k·t: value 13 → 12·19.
    assert_eq!(d[3 * 5 * 7 * 8 + 12], (12 * 19) as f64);
    // The extractor knows where the non-tactile part starts, stored or learned, and
    // refuses a grasp whose non-tactile signals are of another width.
    assert_eq!((f.state_len(), with_state.state_len()), (0, 7 * 13));
    let json = serde_json::to_string(&with_state).expect("serialise");
    let back: GraspFeatures = serde_json::from_str(&json).expect("deserialise");
    assert_eq!(back.state_len(), 7 * 13);
    let mut narrow = gs[0].clone();
    narrow.state.iter_mut().for_each(|s| {
        s.pop();
    });
    let e = with_state.describe(&narrow).expect_err("narrow state");
    assert!(e.to_string().contains("pool to 84 values"), "{e}");
}

/// Bad input: frames of the wrong width, sequences shorter than the temporal pyramid,
/// a stored dictionary of a broken shape.
#[test]
fn bad_grasps_are_refused_with_their_reason() {
    let gs: Vec<GraspSequence> = (0..4).map(|i| grasp(20, i, 0)).collect();
    let refs: Vec<&GraspSequence> = gs.iter().collect();
    let f = GraspFeatures::learn(&refs, &small()).expect("learn");
    let mut bad = gs[0].clone();
    bad.tactile[3].pop();
    assert!(matches!(f.describe(&bad), Err(TactileError::Shape(_))));
    assert!(matches!(
        f.describe(&grasp(3, 0, 0)),
        Err(TactileError::SequenceTooShort {
            frames: 3,
            cells: 4
        })
    ));
    assert!(GraspFeatures::learn(&[], &small()).is_err());
    let mut v: serde_json::Value = serde_json::to_value(&f).expect("value");
    v["patch_len"] = serde_json::json!(7);
    assert!(serde_json::from_value::<GraspFeatures>(v).is_err());
}

/// Window means: every electrode's, then every state value's mean over the frames.
#[test]
fn window_means_average_every_value_over_the_frames() {
    let g = grasp(20, 4, 0);
    let m = g.window_means();
    assert_eq!(m.len(), 3 * ELECTRODES + 13);
    // Electrode 4 of fingertip 0 grows as t / 20: mean 19 / 40.
    assert!((m[4] - 19.0 / 40.0).abs() < 1e-12);
    // State value k is k·t: mean 9.5 k.
    assert!((m[3 * ELECTRODES + 2] - 19.0).abs() < 1e-12);
}
