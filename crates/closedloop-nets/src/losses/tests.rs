//! Properties of the metric losses (the values themselves are checked against NumPy in the
//! workspace's `nets_reference` test).

use super::*;
use crate::convert::{tensor, values};
use burn::tensor::{Device, Distribution, Tensor};

#[test]
fn well_separated_clusters_have_zero_triplet_and_lifted_loss() {
    let device = Device::flex();
    // Two tight clusters 10 apart.
    let e = tensor(
        vec![0.0, 0.0, 0.01, 0.0, 10.0, 0.0, 10.01, 0.0],
        [4, 2],
        &device,
    )
    .expect("t");
    let labels = [0, 0, 1, 1];
    let t =
        values(triplet_semihard_loss(e.clone(), &labels, TRIPLET_MARGIN).expect("l")).expect("v");
    let l = values(lifted_structured_loss(e, &labels, LIFTED_MARGIN).expect("l")).expect("v");
    assert!(t[0].abs() < 1e-6 && l[0].abs() < 1e-6, "{t:?} {l:?}");
}

#[test]
fn a_gradient_step_lowers_each_loss() {
    let device = Device::flex().autodiff();
    let labels = [0, 1, 2, 0, 1, 2];
    for which in 0..3 {
        // Seeded inputs: the semi-hard mining makes the triplet loss piecewise, so a fixed
        // draw and a small step keep the check about the gradient, not about luck.
        let (x, p) = crate::device::seeded_draws(&device, 40 + which, || {
            (
                Tensor::<2>::random([6, 4], Distribution::Default, &device),
                Tensor::<2>::random([6, 4], Distribution::Default, &device),
            )
        });
        let x = x.require_grad();
        let loss = |x: Tensor<2>| {
            match which {
                0 => triplet_semihard_loss(x, &labels, TRIPLET_MARGIN),
                1 => npairs_loss(x, p.clone(), &labels, NPAIRS_REG),
                _ => lifted_structured_loss(x, &labels, LIFTED_MARGIN),
            }
            .expect("loss")
        };
        let l0 = loss(x.clone());
        let g = x.grad(&l0.clone().backward()).expect("grad");
        let x1 = (x.clone().inner() - g.mul_scalar(0.01)).autodiff();
        let before = values(l0.inner()).expect("v")[0];
        let after = values(loss(x1).inner()).expect("v")[0];
        assert!(
            after < before || before == 0.0,
            "loss {which}: {before} -> {after}"
        );
    }
}

#[test]
fn batches_without_pairs_are_errors() {
    let device = Device::flex();
    let e = Tensor::<2>::zeros([3, 2], &device);
    assert!(triplet_semihard_loss(e.clone(), &[0, 1, 2], 0.2).is_err());
    assert!(lifted_structured_loss(e.clone(), &[1, 1, 1], 1.0).is_err());
    assert!(triplet_semihard_loss(e, &[0, 1], 0.2).is_err());
}

#[test]
fn margin_loss_is_zero_when_negatives_are_far_and_counts_the_margin_otherwise() {
    let device = Device::flex();
    let t = |v: Vec<f32>| tensor(v, [2, 2], &device).expect("t");
    let a = t(vec![0.0, 0.0, 1.0, 1.0]);
    let far = values(
        triplet_margin_loss(a.clone(), a.clone(), t(vec![3.0, 0.0, 1.0, -2.0]), 0.2).expect("l"),
    )
    .expect("v");
    assert!(far[0].abs() < 1e-7, "{far:?}");
    // Negatives equal to the anchors: every row costs exactly the margin.
    let same =
        values(triplet_margin_loss(a.clone(), a.clone(), a.clone(), 0.2).expect("l")).expect("v");
    assert!((same[0] - 0.2).abs() < 1e-6, "{same:?}");
    assert!(
        triplet_margin_loss(
            a.clone(),
            a.clone(),
            tensor(vec![0.0; 3], [1, 3], &device).expect("t"),
            0.2
        )
        .is_err()
    );
}
