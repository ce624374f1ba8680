//! TCN tests: shapes, normalisation, input checks, and loading a torchvision-named trunk.

use super::*;
use crate::NetsError;
use crate::checkpoint::named_tensors;
use crate::convert::values;
use burn::module::Module;
use burn::tensor::{Device, Distribution, Tensor};

fn tiny() -> TcnConfig {
    TcnConfig::new(80, 80)
        .with_width_multiplier(0.125)
        .with_head_channels(64)
        .with_fc(64)
}

#[test]
fn shapes_and_unit_embeddings() {
    let device = Device::flex();
    let net = tiny().with_normalize(true).init(&device).expect("tcn");
    let x = Tensor::<4>::random([3, 3, 80, 80], Distribution::Default, &device);
    let e = net.forward(x).expect("forward");
    assert_eq!(e.dims(), [3, 32]);
    for row in values(e).expect("v").chunks(32) {
        let n: f32 = row.iter().map(|v| v * v).sum();
        assert!((n - 1.0).abs() < 1e-4, "{n}");
    }
    assert_eq!(InceptionTrunk::output_size(299, 299), Some((35, 35)));
    let bad = net.forward(Tensor::<4>::zeros([1, 3, 64, 80], &device));
    assert!(matches!(bad, Err(NetsError::Shape { .. })));
    assert!(matches!(
        TcnConfig::new(40, 40).init(&device),
        Err(NetsError::Config(_))
    ));
}

#[test]
fn torchvision_named_weights_load_and_mismatches_are_listed() {
    let device = Device::flex();
    let src = tiny().init(&device).expect("tcn");
    let mut names = named_tensors(&src.trunk).expect("named");
    assert!(names.contains_key("Conv2d_1a_3x3.conv.weight"));
    assert!(names.contains_key("Mixed_5d.branch_pool.bn.running_var"));
    assert!(names.contains_key("Mixed_5b.branch5x5_2.bn.weight"));
    // What a torchvision state dict also holds: skipped.
    names.insert("fc.weight".into(), (vec![2, 2], vec![0.0; 4]));
    names.insert(
        "Conv2d_1a_3x3.bn.num_batches_tracked".into(),
        (vec![], vec![0.0]),
    );
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("inception.safetensors");
    write_safetensors(&path, &names);
    let dst = tiny().init(&device).expect("tcn");
    let trunk = load_inception_v3(dst.trunk, &path).expect("load");
    let x = Tensor::<4>::random([1, 3, 80, 80], Distribution::Default, &device);
    let a = values(src.trunk.forward(x.clone())).expect("v");
    let b = values(trunk.forward(x)).expect("v");
    assert_eq!(a, b);

    names.remove("Mixed_5c.branch1x1.conv.weight");
    write_safetensors(&path, &names);
    let e = load_inception_v3(tiny().init(&device).expect("tcn").trunk, &path)
        .expect_err("missing")
        .to_string();
    assert!(
        e.contains("missing tensor 'Mixed_5c.branch1x1.conv.weight'"),
        "{e}"
    );
    // Full-width weights do not fit a narrow trunk.
    let wide = named_tensors(&TcnConfig::new(80, 80).init(&device).expect("tcn").trunk).expect("n");
    write_safetensors(&path, &wide);
    let e = load_inception_v3(tiny().init(&device).expect("tcn").trunk, &path)
        .expect_err("shapes")
        .to_string();
    assert!(e.contains("has shape"), "{e}");
}

fn write_safetensors(path: &std::path::Path, t: &crate::NamedTensors) {
    let bytes: Vec<(String, Vec<usize>, Vec<u8>)> = t
        .iter()
        .map(|(n, (s, v))| {
            (
                n.clone(),
                s.clone(),
                v.iter().flat_map(|x| x.to_le_bytes()).collect(),
            )
        })
        .collect();
    let views: Vec<(String, safetensors::tensor::TensorView<'_>)> = bytes
        .iter()
        .map(|(n, s, b)| {
            (
                n.clone(),
                safetensors::tensor::TensorView::new(safetensors::Dtype::F32, s.clone(), b)
                    .expect("view"),
            )
        })
        .collect();
    std::fs::write(
        path,
        safetensors::serialize(views, None).expect("serialize"),
    )
    .expect("write");
}

/// The `.pth` path: a torchvision-named trunk saved by `torch.save` (through the optional
/// `.venv-bench` PyTorch of scripts/bench-setup.sh, or $CLOSEDLOOP_TORCH_PYTHON) loads and
/// reproduces the trunk's outputs. Ignored by default: CI has no PyTorch.
#[test]
#[ignore]
fn torch_pth_state_dicts_load() {
    let py = std::env::var("CLOSEDLOOP_TORCH_PYTHON").unwrap_or_else(|_| {
        concat!(env!("CARGO_MANIFEST_DIR"), "/../../.venv-bench/bin/python").to_string()
    });
    let device = Device::flex();
    let src = tiny().init(&device).expect("tcn");
    let dir = tempfile::tempdir().expect("tempdir");
    let st = dir.path().join("trunk.safetensors");
    let pth = dir.path().join("trunk.pth");
    write_safetensors(&st, &named_tensors(&src.trunk).expect("named"));
    let script = "import sys, torch\nfrom safetensors.torch import load_file\n\
                  sd = load_file(sys.argv[1])\nsd['fc.weight'] = torch.zeros(2, 2)\n\
                  torch.save(sd, sys.argv[2])";
    let out = std::process::Command::new(&py)
        .args(["-c", script])
        .arg(&st)
        .arg(&pth)
        .output()
        .expect("python with torch");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let trunk = load_inception_v3(tiny().init(&device).expect("tcn").trunk, &pth).expect("load");
    let x = Tensor::<4>::random([1, 3, 80, 80], Distribution::Default, &device);
    assert_eq!(
        values(src.trunk.forward(x.clone())).expect("v"),
        values(trunk.forward(x)).expect("v")
    );
}

#[test]
fn batch_norm_adaptation_fixes_the_statistics_of_its_images() {
    let device = Device::flex();
    // Seeded draws: the shared generator is reseeded by tests running beside this one.
    let net = crate::device::try_seeded(&device, 21, || tiny().init(&device)).expect("tcn");
    // A "domain": images with an offset colour, far from the init's running statistics.
    let x = crate::device::seeded_draws(&device, 22, || {
        Tensor::<4>::random([6, 3, 80, 80], Distribution::Uniform(0.2, 0.9), &device)
    });
    let adapted = net.adapt_batch_norm(x.clone()).expect("adapt");
    // Batch statistics of the same batch (autodiff device, training mode) …
    let ad = device.clone().autodiff();
    let batch = values(
        net.clone()
            .to_device(&ad)
            .train()
            .forward(x.clone().to_device(&ad))
            .expect("forward"),
    )
    .expect("v");
    // … equal the adapted net's fixed statistics on a plain device, frame by frame.
    let one = values(adapted.forward(x.clone().narrow(0, 0, 1)).expect("forward")).expect("v");
    let all = values(adapted.forward(x.clone()).expect("forward")).expect("v");
    let plain = values(net.forward(x).expect("forward")).expect("v");
    let diff = |a: &[f32], b: &[f32]| {
        a.iter()
            .zip(b)
            .map(|(p, q)| (p - q).abs())
            .fold(0f32, f32::max)
    };
    let scale = batch.iter().fold(0f32, |m, v| m.max(v.abs()));
    assert!(diff(&batch, &all) < 1e-3 * scale, "{}", diff(&batch, &all));
    assert!(
        diff(&all[..32], &one) < 1e-4,
        "a frame's embedding does not depend on its batch"
    );
    // Relative, like the first check: the change is 0.006–0.02 of outputs ~0.37 (the net's
    // init varies a little when other tests initialise nets beside this one), against
    // ~3e-8 between the batch and the adapted statistics; an absolute 1e-2 failed 1 in 6.
    assert!(
        diff(&plain, &all) > 1e-3 * scale,
        "the running statistics did not change: {} (scale {scale})",
        diff(&plain, &all)
    );
    assert!(!adapted.embedding.weight.val().device().is_autodiff());
}

#[test]
fn instance_norm_is_batch_norm_over_one_image_for_every_image() {
    let device = Device::flex();
    let net = tiny().init(&device).expect("tcn");
    let x = Tensor::<4>::random([3, 3, 80, 80], Distribution::Uniform(0.2, 0.9), &device);
    let per_image = values(
        net.clone()
            .with_instance_norm(true)
            .forward(x.clone())
            .expect("forward"),
    )
    .expect("v");
    let ad = device.clone().autodiff();
    let train_mode = net.to_device(&ad).train();
    for i in 0..3 {
        let one = values(
            train_mode
                .forward(x.clone().narrow(0, i, 1).to_device(&ad))
                .expect("forward"),
        )
        .expect("v");
        let d = one
            .iter()
            .zip(&per_image[32 * i..32 * (i + 1)])
            .map(|(a, b)| (a - b).abs())
            .fold(0f32, f32::max);
        assert!(d < 1e-4, "image {i}: {d}");
    }
}
