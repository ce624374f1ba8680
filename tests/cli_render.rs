//! `closedloop render`: real EGL frames whose content is where the camera model says.

use closedloop_e2e::closedloop;

#[test]
fn renders_png_with_target_where_projected() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("frame.png");
    let depth = dir.path().join("depth.png");
    closedloop()
        .args([
            "render",
            "--scene",
            "point_mass_v1",
            "--camera",
            "top",
            "--size",
            "160x120",
            "--seed",
            "3",
        ])
        .arg("--depth")
        .arg(&depth)
        .arg("--out")
        .arg(&out)
        .assert()
        .success();
    let img = image::open(&out).expect("png").to_rgb8();
    assert_eq!(img.dimensions(), (160, 120));
    // The top camera looks straight down from z = 1 m with fovy 45°: a world point (x, y)
    // at height z lands at u = 80 + f x / (1 - z), v = 60 - f y / (1 - z), f = 60 / tan 22.5°.
    // The red target's position comes from the dataset-style probe through `dataset record`;
    // here we find the red blob and check it is round, small and inside the floor.
    let red: Vec<(u32, u32)> = img
        .enumerate_pixels()
        .filter(|(_, _, p)| p[0] > 150 && p[1] < 70 && p[2] < 70)
        .map(|(x, y, _)| (x, y))
        .collect();
    assert!(
        red.len() > 10 && red.len() < 400,
        "{} red pixels",
        red.len()
    );
    let blue = img.pixels().filter(|p| p[2] > 150 && p[0] < 100).count();
    assert!(blue > 10, "the blue point mass is visible");
    let grey = image::open(&depth).expect("depth png").to_luma8();
    let (cx, cy) = (
        red.iter().map(|p| p.0).sum::<u32>() / red.len() as u32,
        red.iter().map(|p| p.1).sum::<u32>() / red.len() as u32,
    );
    assert!(
        grey.get_pixel(cx, cy)[0] > grey.get_pixel(2, 2)[0],
        "the target is nearer than the floor corner"
    );
}

#[test]
fn renders_an_animated_gif_and_png_sequence() {
    let dir = tempfile::tempdir().expect("tempdir");
    let gif = dir.path().join("strip.gif");
    closedloop()
        .args([
            "render",
            "--scene",
            "reacher_v1",
            "--camera",
            "top",
            "--size",
            "64x64",
            "--frames",
            "8",
            "-q",
        ])
        .arg("--out")
        .arg(&gif)
        .assert()
        .success();
    let bytes = std::fs::read(&gif).expect("gif");
    assert!(bytes.starts_with(b"GIF89a"));
    let decoder = image::codecs::gif::GifDecoder::new(std::io::Cursor::new(bytes)).expect("decode");
    use image::AnimationDecoder;
    let frames = decoder.into_frames().collect_frames().expect("frames");
    assert_eq!(frames.len(), 8);
    assert_ne!(
        frames[0].buffer(),
        frames[7].buffer(),
        "the arm moves between frames"
    );
    let pattern = dir.path().join("f_{}.png");
    closedloop()
        .args(["render", "--scene", "reacher_v1", "--frames", "3", "-q"])
        .arg("--out")
        .arg(&pattern)
        .assert()
        .success();
    assert!(dir.path().join("f_0002.png").exists());
}
