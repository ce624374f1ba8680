//! Tests of the visuomotor net: shapes, input checks, frozen trunk, checkpoint round trip.

use super::*;
use crate::NetsError;
use crate::checkpoint::{load_named, named_tensors};
use crate::convert::values;
use burn::tensor::{Device, Distribution, Tensor};

fn small() -> VisuomotorConfig {
    VisuomotorConfig::small()
}

#[test]
fn small_preset_forward_shapes() {
    let device = Device::flex();
    let net = small().init(&device).expect("net");
    let img = Tensor::<4>::random([2, 3, 64, 80], Distribution::Default, &device);
    let state = Tensor::<2>::zeros([2, 33], &device);
    assert_eq!(net.feature_points(img.clone()).dims(), [2, 64]);
    assert_eq!(net.pose(img.clone()).dims(), [2, 18]);
    let u = net.forward(img.clone(), img, state).expect("forward");
    assert_eq!(u.dims(), [2, 7]);
    let fp = values(net.feature_points(Tensor::zeros([1, 3, 64, 80], &device))).expect("v");
    assert!(fp.iter().all(|v| (-1.0..=1.0).contains(v)));
}

#[test]
fn wrong_image_size_channels_or_state_are_clear_errors() {
    let device = Device::flex();
    let net = small().init(&device).expect("net");
    let good = Tensor::<4>::zeros([1, 3, 64, 80], &device);
    let state = Tensor::<2>::zeros([1, 33], &device);
    for (bad, what) in [
        (Tensor::<4>::zeros([1, 1, 64, 80], &device), "channels"),
        (Tensor::<4>::zeros([1, 3, 60, 80], &device), "height"),
    ] {
        let e = net.forward(bad, good.clone(), state.clone());
        match e {
            Err(NetsError::Shape { what: w, .. }) => assert_eq!(w, "image", "{what}"),
            other => panic!("{what}: expected a shape error, got {other:?}"),
        }
    }
    let e = net.forward(good.clone(), good, Tensor::<2>::zeros([1, 30], &device));
    assert!(matches!(e, Err(NetsError::Shape { .. })));
}

#[test]
fn frozen_trunk_takes_no_gradient_but_the_head_does() {
    let device = Device::flex().autodiff();
    let net = small().init(&device).expect("net").freeze_trunk();
    let img = Tensor::<4>::random([1, 3, 64, 80], Distribution::Default, &device);
    let state = Tensor::<2>::ones([1, 33], &device);
    let grads = net
        .forward(img.clone(), img, state)
        .expect("forward")
        .sum()
        .backward();
    assert!(net.conv1.weight.val().grad(&grads).is_none());
    assert!(net.policy[0].weight.val().grad(&grads).is_some());
}

#[test]
fn checkpoint_round_trip_and_mismatches() {
    let device = Device::flex();
    let a = small().init(&device).expect("net");
    let b = small().init(&device).expect("net");
    let tensors = named_tensors(&a).expect("named");
    // PyTorch layouts: Linear [out, in], conv [out, in, kh, kw].
    assert_eq!(tensors["policy.0.weight"].0, vec![40, 64 + 64 + 33]);
    assert_eq!(tensors["conv1.weight"].0, vec![16, 3, 3, 3]);
    assert!(tensors.contains_key("softmax.log_temperature"));
    let b = load_named(b, &tensors).expect("load");
    let img = Tensor::<4>::random([1, 3, 64, 80], Distribution::Default, &device);
    let pa = values(a.pose(img.clone())).expect("v");
    let pb = values(b.pose(img)).expect("v");
    assert_eq!(pa, pb);

    let mut bad = tensors.clone();
    bad.remove("taps.0.bias");
    bad.insert("extra.weight".into(), (vec![1], vec![0.0]));
    let w = bad.get_mut("pose_head.weight").expect("w");
    w.0 = vec![18, 60];
    w.1.truncate(18 * 60);
    let msg = load_named(small().init(&device).expect("net"), &bad)
        .expect_err("mismatch")
        .to_string();
    for needle in [
        "missing tensor 'taps.0.bias'",
        "unexpected tensor 'extra.weight'",
        "pose_head.weight",
    ] {
        assert!(msg.contains(needle), "{needle} not in: {msg}");
    }
    let mut nan = tensors;
    nan.get_mut("conv1.bias").expect("b").1[0] = f32::NAN;
    assert!(matches!(
        load_named(small().init(&device).expect("net"), &nan),
        Err(NetsError::NonFinite(_))
    ));
}
