//! The generator: a pour by either embodiment moves beads into the recipient and has the
//! four key frames in order; a spill does not fill the recipient; views differ; the same
//! seed renders the same sequence.

use super::generate::*;
use crate::appearance::Palette;
use crate::motion::SequenceKind;
use closedloop_sim::task::PourActor;
use closedloop_sim::{OffscreenCamera, Scene};

fn spec(kind: SequenceKind, actor: PourActor, seed: u64) -> SequenceSpec {
    SequenceSpec {
        kind,
        actor,
        palette: Palette::Train,
        seed,
        held: false,
    }
}

fn dump(seq: &RenderedSequence, cfg: &RenderConfig, name: &str) {
    let Ok(dir) = std::env::var("TCN_DUMP") else {
        return;
    };
    let n = seq.views[0].len();
    let (w, h) = (cfg.width as u32, cfg.height as u32);
    let mut strip = image::RgbImage::new(w * n as u32, h * seq.views.len() as u32);
    for (v, frames) in seq.views.iter().enumerate() {
        for (f, rgb) in frames.iter().enumerate() {
            let img = image::RgbImage::from_raw(w, h, rgb.clone()).expect("image");
            image::imageops::replace(
                &mut strip,
                &img,
                (f as u32 * w).into(),
                (v as u32 * h).into(),
            );
        }
    }
    strip.save(format!("{dir}/{name}.png")).expect("save");
}

#[test]
fn pours_fill_the_recipient_and_have_key_frames() {
    let scene = Scene::load("pour_v1").expect("scene");
    let cfg = RenderConfig {
        width: 64,
        height: 64,
        stride: 5,
        ..RenderConfig::default()
    };
    let mut cam = OffscreenCamera::new(&scene.model, 64, 64, false).expect("EGL");
    for (actor, seed) in [(PourActor::Human, 1), (PourActor::Robot, 2)] {
        let seq = render_sequence(
            &scene,
            spec(SequenceKind::Pour, actor, seed),
            &cfg,
            &mut cam,
        )
        .expect("render");
        dump(&seq, &cfg, &format!("pour_{actor:?}"));
        assert_eq!(seq.labels.len(), 20);
        assert_eq!(seq.views.len(), 2);
        assert!(
            seq.views
                .iter()
                .all(|v| v.len() == 20 && v[0].len() == 64 * 64 * 3)
        );
        let last = seq.labels.last().expect("labels");
        eprintln!("{actor:?}: {last:?} key frames {:?}", seq.key_frames);
        assert!(last.in_recipient >= 10, "{actor:?}: {last:?}");
        assert!(!last.hand_contact && !seq.labels[0].hand_contact);
        let k = seq.key_frames.expect("key frames").as_array();
        assert!(
            k[0] > 0 && k[0] < k[1] && k[1] <= k[2] && k[2] < k[3],
            "{k:?}"
        );
        assert_ne!(seq.views[0][10], seq.views[1][10], "two different views");
    }
    let spill = render_sequence(
        &scene,
        spec(SequenceKind::Spill, PourActor::Human, 3),
        &cfg,
        &mut cam,
    )
    .expect("render");
    dump(&spill, &cfg, "spill");
    let last = spill.labels.last().expect("labels");
    assert!(last.in_recipient <= 3 && last.in_source < 30, "{last:?}");
    let again = render_sequence(
        &scene,
        spec(SequenceKind::Spill, PourActor::Human, 3),
        &cfg,
        &mut cam,
    )
    .expect("render");
    assert_eq!(again.views, spill.views, "deterministic per seed");
}
