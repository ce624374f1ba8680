use super::*;

/// Descriptors of a 3-value "tactile" part of huge variance and a 2-value "state" part
/// whose first value varies on a tiny scale and whose second is constant.
fn descriptors() -> Vec<Vec<f64>> {
    (0..40)
        .map(|i| {
            let t = i as f64;
            vec![
                100.0 * (t * 0.7).sin(),
                50.0 * (t * 1.3).cos(),
                80.0 * (t * 0.3).sin(),
                1e-3 * (t - 20.0),
                7.0,
            ]
        })
        .collect()
}

#[test]
fn descriptor_source_reads_the_whole_descriptor() {
    let x = descriptors();
    let cfg = PolicyInputConfig {
        source: InputSource::Descriptor,
        components: 2,
    };
    let p = PolicyInputs::fit(&x, 2, &cfg).expect("fit");
    assert_eq!((p.offset, p.dims()), (0, 2));
    // The state values' tiny variance leaves the leading components to the tactile part.
    assert!(p.pca.components.iter().all(|c| c[3].abs() < 1e-3));
}

#[test]
fn state_source_standardises_the_trailing_values() {
    let x = descriptors();
    let cfg = PolicyInputConfig {
        source: InputSource::State,
        components: 1,
    };
    let p = PolicyInputs::fit(&x, 2, &cfg).expect("fit");
    assert_eq!(p.offset, 3);
    // The tiny-scale value becomes the one component; the constant one is centred to 0.
    let c = &p.pca.components[0];
    assert!(
        (c[0].abs() - 1.0).abs() < 1e-9 && c[1].abs() < 1e-9,
        "{c:?}"
    );
    let z: Vec<f64> = x
        .iter()
        .map(|r| p.components(r).expect("components")[0])
        .collect();
    let var = z.iter().map(|v| v * v).sum::<f64>() / (z.len() - 1) as f64;
    assert!((var - 1.0).abs() < 1e-6, "whitened variance {var}");
    // The component follows the state value, not the tactile ones.
    let mut moved = x[0].clone();
    moved[0] += 1e3;
    assert!((p.components(&moved).expect("components")[0] - z[0]).abs() < 1e-9);
}

#[test]
fn state_source_needs_state_values_and_matching_descriptors() {
    let x = descriptors();
    let cfg = PolicyInputConfig {
        source: InputSource::State,
        components: 1,
    };
    let e = PolicyInputs::fit(&x, 0, &cfg).expect_err("no state values");
    assert!(e.to_string().contains("non-tactile"), "{e}");
    let p = PolicyInputs::fit(&x, 2, &cfg).expect("fit");
    assert!(matches!(
        p.components(&[1.0, 2.0]),
        Err(TactileError::Shape(_))
    ));
    assert_eq!(InputSource::parse("state"), Some(InputSource::State));
    assert_eq!(InputSource::parse("tactile"), None);
}
