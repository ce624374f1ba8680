//! The metric losses of closedloop-nets against an independent NumPy implementation
//! (tests/reference/metric_losses.py) on the same pseudo-random embeddings, to 1e-5.

use closedloop_e2e::python;
use closedloop_nets::convert::{tensor, values};
use closedloop_nets::losses::{
    LIFTED_MARGIN, NPAIRS_REG, TRIPLET_MARGIN, lifted_structured_loss, npairs_loss,
    triplet_semihard_loss,
};

/// Deterministic values in [-1, 1) (a 64-bit LCG), so the test needs no RNG crate.
fn pseudo_random(n: usize, seed: u64) -> Vec<f32> {
    let mut s = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (0..n)
        .map(|_| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 40) as f32 / (1u64 << 24) as f32) * 2.0 - 1.0
        })
        .collect()
}

fn check(labels: &[i64], dim: usize, scale: f32, seed: u64) {
    let b = labels.len();
    let device = burn::tensor::Device::flex();
    let emb: Vec<f32> = pseudo_random(b * dim, seed)
        .iter()
        .map(|v| v * scale)
        .collect();
    let pos: Vec<f32> = pseudo_random(b * dim, seed + 1)
        .iter()
        .map(|v| v * scale)
        .collect();
    let e = || tensor(emb.clone(), [b, dim], &device).expect("tensor");
    let p = || tensor(pos.clone(), [b, dim], &device).expect("tensor");
    let ours = |t: burn::tensor::Tensor<1>| f64::from(values(t).expect("values")[0]);
    let triplet = ours(triplet_semihard_loss(e(), labels, TRIPLET_MARGIN).expect("triplet"));
    let npairs = ours(npairs_loss(e(), p(), labels, NPAIRS_REG).expect("npairs"));
    let lifted = ours(lifted_structured_loss(e(), labels, LIFTED_MARGIN).expect("lifted"));

    let dir = tempfile::tempdir().expect("tempdir");
    let input = dir.path().join("input.json");
    let rows = |v: &[f32]| -> Vec<Vec<f64>> {
        v.chunks(dim)
            .map(|r| r.iter().map(|&x| f64::from(x)).collect())
            .collect()
    };
    let json = serde_json::json!({
        "embeddings": rows(&emb), "positives": rows(&pos), "labels": labels,
        "triplet_margin": TRIPLET_MARGIN, "npairs_reg": NPAIRS_REG, "lifted_margin": LIFTED_MARGIN,
    });
    std::fs::write(&input, json.to_string()).expect("write input");
    let script = closedloop_e2e::root().join("tests/reference/metric_losses.py");
    let out = python().arg(script).arg(&input).output().expect("python");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let reference: serde_json::Value = serde_json::from_slice(&out.stdout).expect("reference json");
    for (name, value) in [("triplet", triplet), ("npairs", npairs), ("lifted", lifted)] {
        let r = reference[name].as_f64().expect("number");
        assert!(
            (value - r).abs() <= 1e-5 * (1.0 + r.abs()),
            "{name}: ours {value} vs NumPy {r} (labels {labels:?})"
        );
    }
}

#[test]
fn metric_losses_match_numpy_with_repeated_labels() {
    check(&[0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3], 8, 0.6, 7);
}

#[test]
fn metric_losses_match_numpy_on_normalised_scale_embeddings() {
    // Small embeddings make semi-hard negatives scarce, exercising the fallback.
    check(&[5, 5, 9, 9, 9, 1, 1, 4], 4, 0.25, 11);
}

/// `closedloop checkpoint export --model visuomotor-small` loaded by a NumPy re-definition
/// of the net (tests/reference/visuomotor_forward.py, through Python's `safetensors`)
/// reproduces our pose and torque outputs to 1e-4.
#[test]
fn exported_visuomotor_checkpoint_reproduces_in_numpy() {
    use closedloop_data::npy::write_npy;
    let dir = tempfile::tempdir().expect("tempdir");
    let ck = dir.path().join("vm");
    closedloop_e2e::closedloop()
        .args([
            "--seed",
            "5",
            "-q",
            "checkpoint",
            "export",
            "--model",
            "visuomotor-small",
            "--out",
        ])
        .arg(&ck)
        .assert()
        .success();
    let device = burn::tensor::Device::flex();
    let cfg = closedloop_nets::VisuomotorConfig::small();
    let loaded = closedloop_data::Checkpoint::load(&ck).expect("checkpoint");
    let net = closedloop_nets::load_named(cfg.init(&device).expect("net"), &loaded.tensors)
        .expect("load");
    let (b, h, w) = (2, cfg.height, cfg.width);
    let img: Vec<f32> = pseudo_random(b * 3 * h * w, 21)
        .iter()
        .map(|v| 0.5 + 0.5 * v)
        .collect();
    let first: Vec<f32> = pseudo_random(b * 3 * h * w, 22)
        .iter()
        .map(|v| 0.5 + 0.5 * v)
        .collect();
    let state = pseudo_random(b * cfg.state_dim, 23);
    let t4 = |v: &Vec<f32>| tensor(v.clone(), [b, 3, h, w], &device).expect("tensor");
    let st = tensor(state.clone(), [b, cfg.state_dim], &device).expect("tensor");
    let pose = values(net.pose(t4(&img))).expect("pose");
    let torques = values(net.forward(t4(&img), t4(&first), st).expect("forward")).expect("u");
    let io = dir.path().join("io");
    std::fs::create_dir_all(&io).expect("io dir");
    let f64s = |v: &[f32]| v.iter().map(|&x| f64::from(x)).collect::<Vec<f64>>();
    write_npy(&io.join("images.npy"), &[b, 3, h, w], &f64s(&img)).expect("npy");
    write_npy(&io.join("first.npy"), &[b, 3, h, w], &f64s(&first)).expect("npy");
    write_npy(&io.join("state.npy"), &[b, cfg.state_dim], &f64s(&state)).expect("npy");
    write_npy(&io.join("pose.npy"), &[b, cfg.pose_dim], &f64s(&pose)).expect("npy");
    write_npy(
        &io.join("torques.npy"),
        &[b, cfg.action_dim],
        &f64s(&torques),
    )
    .expect("npy");
    let script = closedloop_e2e::root().join("tests/reference/visuomotor_forward.py");
    let out = python()
        .arg(script)
        .arg(&ck)
        .arg(&io)
        .output()
        .expect("python");
    assert!(
        out.status.success(),
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}
