//! Stored sequences read back as rendered; views of different lengths or rates, and
//! datasets of different rates, are refused with what differs.

use crate::dataset::{Sequence, SequenceSet, ViewFrames};
use crate::generate::{RenderConfig, render_all};
use crate::plan::{Composition, specs};
use crate::store::write_split;
use closedloop_sim::Scene;

fn view(camera: &str, fps: u32, n: usize) -> ViewFrames {
    ViewFrames {
        camera: camera.into(),
        fps,
        frames: vec![vec![0; 3]; n],
    }
}

#[test]
fn views_must_agree_in_length_and_rate() {
    let e = Sequence::from_views(3, vec![view("fixed", 20, 10), view("moving", 20, 9)])
        .expect_err("lengths")
        .to_string();
    assert!(e.contains("10 frames") && e.contains("moving"), "{e}");
    let e = Sequence::from_views(3, vec![view("fixed", 20, 10), view("moving", 10, 10)])
        .expect_err("rates")
        .to_string();
    assert!(e.contains("20 fps") && e.contains("10 fps"), "{e}");
    assert_eq!(
        Sequence::from_views(0, vec![view("a", 5, 4), view("b", 5, 4)])
            .expect("ok")
            .len(),
        4
    );
}

#[test]
fn a_written_split_reads_back_and_rates_must_match_across_datasets() {
    let scene = Scene::load("pour_v1").expect("scene");
    let tmp = tempfile::tempdir().expect("tmp");
    let comp = Composition {
        pour_human: 1,
        pour_robot: 0,
        other_human: 0,
        other_robot: 1,
    };
    let mut roots = Vec::new();
    for (i, stride) in [10, 20].into_iter().enumerate() {
        let cfg = RenderConfig {
            width: 32,
            height: 24,
            stride,
            ..RenderConfig::default()
        };
        let seqs = render_all(&scene, &specs("test", comp, 5), &cfg, &|_, _| {}).expect("render");
        let root =
            write_split(&tmp.path().join(format!("d{i}")), &seqs, &cfg, false).expect("write");
        let back = SequenceSet::load(&root).expect("load");
        assert_eq!(
            (back.width, back.height, back.fps),
            (32, 24, 20 / stride as u32)
        );
        let direct = SequenceSet::from_rendered(seqs, &cfg).expect("direct");
        assert_eq!(back.sequences.len(), 2);
        for (a, b) in back.sequences.iter().zip(&direct.sequences) {
            assert_eq!(a.views, b.views, "PNG round trip is lossless");
            assert_eq!(a.labels, b.labels);
            assert_eq!(a.key_frames, b.key_frames);
            assert_eq!(a.spec, b.spec);
            let (pa, pb) = (
                a.pose.as_ref().expect("pose"),
                b.pose.as_ref().expect("pose"),
            );
            assert_eq!(pa.len(), pb.len());
            assert!(
                pa.iter()
                    .flatten()
                    .zip(pb.iter().flatten())
                    .all(|(x, y)| (x - y).abs() < 1e-5),
                "poses stored as float32"
            );
        }
        roots.push(root);
    }
    let e = SequenceSet::load_all(&roots)
        .expect_err("rates differ")
        .to_string();
    assert!(e.contains("2 fps") && e.contains("1 fps"), "{e}");
}
