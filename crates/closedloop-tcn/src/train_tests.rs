//! Learning test: a multi-view TCN fits a tiny rendered set (its triplet loss on the
//! training sequences falls), and its checkpoint reloads to the same embeddings and refuses
//! a caller that expects another embedding size.

use crate::dataset::SequenceSet;
use crate::generate::{RenderConfig, render_all};
use crate::model::{Embedder, load_tcn, save_tcn};
use crate::plan::{Composition, specs};
use crate::train::{Method, TrainConfig, train};
use closedloop_nets::{Backend, load_named};
use closedloop_sim::Scene;

/// One human and one robot pour at 96 × 96, every `stride`-th control step.
fn tiny_set(stride: usize) -> SequenceSet {
    let scene = Scene::load("pour_v1").expect("scene");
    let cfg = RenderConfig {
        width: 96,
        height: 96,
        stride,
        ..RenderConfig::default()
    };
    let comp = Composition {
        pour_human: 1,
        pour_robot: 1,
        other_human: 0,
        other_robot: 0,
    };
    let seqs = render_all(&scene, &specs("train", comp, 1), &cfg, &|_, _| {}).expect("render");
    SequenceSet::from_rendered(seqs, &cfg).expect("set")
}

#[test]
fn a_multi_view_tcn_fits_a_tiny_set_and_round_trips_through_its_checkpoint() {
    let set = tiny_set(4);
    let config = TrainConfig {
        method: Method::MvTriplet,
        steps: 40,
        batch: 8,
        eval_every: 8,
        val_batches: 4,
        ..TrainConfig::default()
    };
    // Validating on the training set itself: this checks fitting, not generalisation.
    let out = train(&set, &set, &config, Backend::Flex, &mut |_, _, _| {}).expect("train");
    let (first, last) = (&out.curve[0], out.curve.last().expect("curve"));
    eprintln!("{:?}", out.curve);
    assert!(
        last.val_loss < 0.8 * first.val_loss,
        "{first:?} -> {last:?}"
    );
    let device = Backend::Flex.device().expect("device");
    let net =
        load_named(out.net_config.init(&device).expect("net"), &out.best_loss.1).expect("load");
    let tmp = tempfile::tempdir().expect("tmp");
    let dir = tmp.path().join("ck");
    save_tcn(
        &dir,
        &net,
        &out.net_config,
        serde_json::json!({}),
        &serde_json::json!({}),
    )
    .expect("save");
    let (back, back_cfg) = load_tcn(&dir, &device, Some(32)).expect("load");
    assert_eq!(back_cfg.embedding, 32);
    let a = Embedder::Net(Box::new(net), device.clone())
        .embed_set(&set)
        .expect("embed");
    let b = Embedder::Net(Box::new(back), device.clone())
        .embed_set(&set)
        .expect("embed");
    assert_eq!(a, b);
    let e = load_tcn(&dir, &device, Some(16))
        .expect_err("size")
        .to_string();
    assert!(e.contains("32 dimensions, 16 were expected"), "{e}");
}

#[test]
fn a_run_stopped_at_a_validation_point_resumes_to_the_same_result() {
    use crate::train::train_from;
    use crate::train_resume::TrainSnapshot;
    let set = tiny_set(5);
    let config = TrainConfig {
        method: Method::MvTriplet,
        steps: 6,
        batch: 4,
        eval_every: 2,
        val_batches: 2,
        ..TrainConfig::default()
    };
    let straight = train(&set, &set, &config, Backend::Flex, &mut |_, _, _| {}).expect("train");
    // The same run, stopped right after its first save (step 2) as a kill would stop it.
    let mut saved: Option<TrainSnapshot> = None;
    let stopped = train_from(
        &set,
        &set,
        &config,
        Backend::Flex,
        None,
        &mut |_, _, _| {},
        &mut |snap| {
            saved = Some(snap);
            Err(crate::TcnError::Config("killed".into()))
        },
    );
    assert!(stopped.is_err());
    let snap = saved.expect("a snapshot at step 2");
    assert_eq!(snap.progress.step, 2);
    let resumed = train_from(
        &set,
        &set,
        &config,
        Backend::Flex,
        Some(&snap),
        &mut |_, _, _| {},
        &mut |_| Ok(()),
    )
    .expect("resume");
    assert_eq!(resumed.curve, straight.curve, "the same validation points");
    assert_eq!(
        resumed.best_loss, straight.best_loss,
        "the same selected net"
    );
    // Resuming a finished run, or one with fewer steps, is refused.
    let done = TrainConfig {
        steps: 2,
        ..config.clone()
    };
    let e = train_from(
        &set,
        &set,
        &done,
        Backend::Flex,
        Some(&snap),
        &mut |_, _, _| {},
        &mut |_| Ok(()),
    )
    .err()
    .expect("nothing to resume")
    .to_string();
    assert!(e.contains("nothing to resume"), "{e}");
}
