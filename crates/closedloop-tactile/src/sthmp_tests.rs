use super::*;
use crate::omp::normalise_columns;
use closedloop_core::seed::{rng_from_seed, standard_normal};
use proptest::prelude::*;

fn coder(p: usize, m: usize, seed: u64) -> OmpCoder {
    let mut rng = rng_from_seed(seed);
    let mut d = DMatrix::from_fn(p * p, m, |_, _| standard_normal(&mut rng));
    normalise_columns(&mut d);
    OmpCoder::new(&d).expect("unit columns")
}

fn sequence(frames: usize, sensors: usize, seed: u64) -> Vec<Vec<Vec<f64>>> {
    let mut rng = rng_from_seed(seed);
    (0..frames)
        .map(|_| {
            (0..sensors)
                .map(|_| {
                    (0..SIDE * SIDE)
                        .map(|_| standard_normal(&mut rng))
                        .collect()
                })
                .collect()
        })
        .collect()
}

#[test]
fn the_descriptor_has_sensors_times_s_times_t_times_m_values() {
    let x = StHmp::new(coder(3, 8, 1), StHmpConfig::default()).expect("extractor");
    assert_eq!((x.spatial_cells(), x.temporal_cells()), (5, 7));
    let d = x.describe(&sequence(10, 3, 2)).expect("descriptor");
    assert_eq!(d.len(), 3 * 5 * 7 * 8);
    assert_eq!(d.len(), x.descriptor_len(3));
    assert!(d.iter().all(|v| *v >= 0.0), "max-pooled magnitudes");
}

/// With 1 × 1 patches and the one-codeword dictionary [1], a patch's code is its value, so
/// the coarsest spatial cell is the image's largest magnitude and the finest cells are the
/// pixels' magnitudes.
#[test]
fn pooling_takes_the_largest_magnitude_per_cell() {
    let one = OmpCoder::new(&DMatrix::from_element(1, 1, 1.0)).expect("unit");
    let cfg = StHmpConfig {
        patch: 1,
        sparsity: 1,
        spatial_levels: vec![1, 5],
        temporal_levels: vec![1],
    };
    let x = StHmp::new(one, cfg).expect("extractor");
    let mut img = vec![0.5; 25];
    img[7] = -3.0;
    let h = x.hmp(&img).expect("hmp");
    assert_eq!(h.len(), 26);
    assert_eq!(h[0], 3.0);
    assert_eq!(h[1 + 7], 3.0);
    assert_eq!(h[1 + 8], 0.5);
}

#[test]
fn temporal_pyramid_pools_each_sub_sequence() {
    let frames = vec![vec![1.0], vec![3.0], vec![2.0], vec![5.0]];
    assert_eq!(
        temporal_pool(&[1, 2], &frames).expect("pooled"),
        vec![5.0, 3.0, 5.0]
    );
    assert_eq!(
        temporal_pool(&[1, 2, 4], &frames[..3]),
        Err(TactileError::SequenceTooShort {
            frames: 3,
            cells: 4
        })
    );
    assert!(temporal_pool(&[1], &[vec![1.0], vec![1.0, 2.0]]).is_err());
}

#[test]
fn refuses_a_dictionary_of_another_patch_size_and_bad_pyramids() {
    let err = StHmp::new(coder(2, 8, 3), StHmpConfig::default()).expect_err("4 ≠ 9");
    assert_eq!(
        err,
        TactileError::PatchSize {
            dictionary: 4,
            patches: 9
        }
    );
    let too_fine = StHmpConfig {
        spatial_levels: vec![4],
        ..StHmpConfig::default()
    };
    assert!(StHmp::new(coder(3, 8, 3), too_fine).is_err());
    let x = StHmp::new(coder(3, 8, 3), StHmpConfig::default()).expect("extractor");
    assert!(matches!(
        x.describe(&sequence(3, 3, 4)),
        Err(TactileError::SequenceTooShort {
            frames: 3,
            cells: 4
        })
    ));
    let mut ragged = sequence(8, 3, 5);
    ragged[4].pop();
    assert!(matches!(x.describe(&ragged), Err(TactileError::Shape(_))));
}

#[test]
fn training_patches_collects_every_patch_of_every_image() {
    let s1 = sequence(4, 3, 6);
    let s2 = sequence(2, 3, 7);
    let y = training_patches(&[&s1, &s2], 3).expect("patches");
    assert_eq!(y.shape(), (9, (4 + 2) * 3 * 9));
    assert_eq!(y[(0, 0)], s1[0][0][0]);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Max-pooling makes the descriptor invariant to reordering frames inside one cell of
    /// the finest temporal level.
    #[test]
    fn reordering_frames_within_a_finest_cell_changes_nothing(seed in 0u64..1000, swap in 0usize..3) {
        let x = StHmp::new(coder(3, 6, seed), StHmpConfig::default()).expect("extractor");
        // 16 frames, finest level 4: cells of 4 frames; swap two frames in cell 1.
        let seq = sequence(16, 2, seed ^ 9);
        let mut moved = seq.clone();
        moved.swap(4 + swap, 4 + swap + 1);
        prop_assert_eq!(x.describe(&seq).expect("d"), x.describe(&moved).expect("d"));
    }
}
