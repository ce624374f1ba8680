//! Smoke tests of the optional backends: the visuomotor net with the same weights gives the
//! same outputs as on the default `flex` backend (`cargo test -p closedloop-nets --features
//! ndarray|wgpu`; scripts/gpu-check.sh runs the wgpu one on a GPU machine).

#[cfg(any(feature = "ndarray", feature = "wgpu"))]
fn same_outputs_as_flex(backend: crate::Backend) {
    use crate::convert::{tensor, values};
    use crate::{VisuomotorConfig, load_named, named_tensors};
    let flex = crate::Backend::Flex.device().expect("flex");
    let other = backend.device().expect("backend");
    let cfg = VisuomotorConfig::small();
    let a = cfg.init(&flex).expect("net");
    let b = load_named(
        cfg.init(&other).expect("net"),
        &named_tensors(&a).expect("named"),
    )
    .expect("load");
    let n = 3 * cfg.height * cfg.width;
    let img: Vec<f32> = (0..n)
        .map(|i| ((i * 7919) % 1000) as f32 / 1000.0)
        .collect();
    let pa = values(a.pose(tensor(img.clone(), [1, 3, cfg.height, cfg.width], &flex).expect("t")))
        .expect("v");
    let pb =
        values(b.pose(tensor(img, [1, 3, cfg.height, cfg.width], &other).expect("t"))).expect("v");
    let diff = pa
        .iter()
        .zip(&pb)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0f32, f32::max);
    eprintln!("{backend:?} vs flex: max abs difference {diff:e}");
    assert!(diff < 1e-4, "{backend:?} differs from flex by {diff}");
}

#[cfg(feature = "ndarray")]
#[test]
fn ndarray_backend_matches_flex() {
    same_outputs_as_flex(crate::Backend::Ndarray);
}

#[cfg(feature = "wgpu")]
#[test]
fn wgpu_backend_matches_flex() {
    same_outputs_as_flex(crate::Backend::Wgpu);
}
