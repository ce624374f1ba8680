//! The reward's normalisations: the exploration episode the robot's statistics come
//! from, and what each normalisation does to an embedding (a frame's embedding depends
//! on the frame only; adapted statistics change it; bad names are refused).

use crate::domain::{RewardNorm, exploration_frames, reward_sides};
use crate::imitate::ImitationConfig;
use crate::model::Embedder;
use crate::train::TrainConfig;
use closedloop_nets::Backend;
use closedloop_sim::Scene;

fn untrained() -> Embedder {
    let device = Backend::Flex.device().expect("device");
    let cfg = TrainConfig::default().net_config(96, 96);
    let net = closedloop_nets::device::try_seeded(&device, 5, || cfg.init(&device)).expect("net");
    Embedder::Net(Box::new(net), device)
}

fn gap(a: &[f32], b: &[f32]) -> f32 {
    a.iter()
        .zip(b)
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f32::max)
}

#[test]
fn normalisations_fix_statistics_per_frame_or_per_domain() {
    let scene = Scene::load("pour_v1").expect("scene");
    let config = ImitationConfig::default();
    let frames = exploration_frames(&scene, &config).expect("explore");
    assert_eq!(
        frames.len(),
        101,
        "the reset frame and one per step of 5 s at 20 Hz"
    );
    assert_eq!(frames[0].len(), 96 * 96 * 3);
    assert!(
        frames.iter().any(|f| f != &frames[0]),
        "the exploration noise moves the robot"
    );
    // The "video": a few frames of the robot itself.
    let video: Vec<&[u8]> = frames.iter().step_by(25).map(Vec::as_slice).collect();
    let mut targets = Vec::new();
    for norm in [RewardNorm::Running, RewardNorm::Domain, RewardNorm::Frame] {
        let config = ImitationConfig {
            normalisation: norm,
            ..ImitationConfig::default()
        };
        let (target, robot) = reward_sides(untrained(), &video, &scene, &config).expect("sides");
        assert_eq!(target.len(), video.len());
        // Causal: one frame alone embeds as it does among the others.
        let alone = robot.embed_rgb(&video[1..2], 96, 96).expect("embed");
        let among = robot.embed_rgb(&video, 96, 96).expect("embed");
        assert!(gap(&alone[0], &among[1]) < 1e-4, "{norm:?}");
        targets.push(target);
    }
    assert!(
        gap(&targets[0][0], &targets[1][0]) > 1e-3,
        "domain statistics differ"
    );
    assert!(
        gap(&targets[0][0], &targets[2][0]) > 1e-3,
        "frame statistics differ"
    );
    let pixels = reward_sides(Embedder::Pixels(4), &video, &scene, &config).expect("pixels");
    assert_eq!(
        pixels.0,
        Embedder::Pixels(4).embed_rgb(&video, 96, 96).expect("px")
    );
    assert!(RewardNorm::parse("frame").is_ok());
    assert!(RewardNorm::parse("instance").is_err());
}
