//! Video features: FFmpeg encode/decode round trips and the frame-time matching.

use super::video::{self, DecodedVideo, TIMESTAMP_TOLERANCE_S};

/// Frame `k` of a test clip: a horizontal gradient whose brightness and colour move with
/// `k`, so frames differ from each other by far more than AV1's coding error.
fn frame(k: usize, w: usize, h: usize) -> Vec<u8> {
    let mut out = Vec::with_capacity(w * h * 3);
    for y in 0..h {
        for x in 0..w {
            out.push(((x * 255) / w) as u8);
            out.push(((k * 23) % 256) as u8);
            out.push(((y * 128) / h + k * 5) as u8);
        }
    }
    out
}

fn mean_abs(a: &[u8], b: &[u8]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| f64::from(x.abs_diff(*y)))
        .sum::<f64>()
        / a.len() as f64
}

#[test]
fn av1_round_trip_keeps_frame_times_sizes_and_content() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("clip.mp4");
    let (w, h, fps, n) = (64, 64, 30, 12);
    let frames: Vec<Vec<u8>> = (0..n).map(|k| frame(k, w, h)).collect();
    let refs: Vec<&[u8]> = frames.iter().map(Vec::as_slice).collect();
    video::encode(&path, w, h, fps, video::DEFAULT_CODEC, &refs).expect("encode");
    let v = video::decode(&path).expect("decode");
    assert_eq!(v.codec, "av1");
    assert_eq!((v.width, v.height, v.frames.len()), (w, h, n));
    for (k, t) in v.times.iter().enumerate() {
        assert!(
            (t - k as f64 / f64::from(fps)).abs() < 1e-9,
            "frame {k} at {t} s"
        );
    }
    for (k, f) in v.frames.iter().enumerate() {
        let own = mean_abs(f, &frames[k]);
        assert!(own < 6.0, "frame {k}: mean error {own} levels");
        // Each decoded frame is closest to its own source frame.
        for (j, g) in frames.iter().enumerate().filter(|(j, _)| *j != k) {
            assert!(
                mean_abs(f, g) > own,
                "frame {k} decodes closer to frame {j}"
            );
        }
    }
}

#[test]
fn h264_files_are_read_too_when_this_ffmpeg_can_write_them() {
    // Debian's FFmpeg encodes H.264 with libx264 and decodes it natively; a user's
    // datasets may use it instead of AV1.
    let dir = tempfile::tempdir().expect("tempdir");
    let path = dir.path().join("clip.mp4");
    let frames: Vec<Vec<u8>> = (0..5).map(|k| frame(k, 32, 32)).collect();
    let refs: Vec<&[u8]> = frames.iter().map(Vec::as_slice).collect();
    video::encode(&path, 32, 32, 10, "libx264", &refs).expect("encode");
    let v = video::decode(&path).expect("decode");
    assert_eq!((v.codec.as_str(), v.frames.len()), ("h264", 5));
    assert!(mean_abs(&v.frames[3], &frames[3]) < 6.0);
}

#[test]
fn frame_at_matches_within_tolerance_only() {
    let v = DecodedVideo {
        width: 1,
        height: 1,
        codec: "av1".into(),
        times: vec![0.0, 0.1, 0.2],
        frames: vec![vec![0; 3]; 3],
    };
    assert_eq!(v.frame_at(0.1), Some(1));
    assert_eq!(v.frame_at(0.2 - TIMESTAMP_TOLERANCE_S / 2.0), Some(2));
    assert_eq!(v.frame_at(0.0), Some(0));
    assert_eq!(v.frame_at(0.15), None, "between frames");
    assert_eq!(v.frame_at(0.3), None, "past the end");
    assert_eq!(v.frame_at(-0.1), None, "before the start");
}

#[test]
fn bad_video_input_is_a_clear_error() {
    let dir = tempfile::tempdir().expect("tempdir");
    let junk = dir.path().join("junk.mp4");
    std::fs::write(&junk, b"not a video at all").expect("write");
    let e = video::decode(&junk).expect_err("junk").to_string();
    assert!(e.contains("junk.mp4") && e.contains("cannot open"), "{e}");
    let missing = video::decode(&dir.path().join("none.mp4")).expect_err("missing");
    assert!(missing.to_string().contains("none.mp4"));
    // A truncated file: the first part of a real one.
    let path = dir.path().join("clip.mp4");
    let frames: Vec<Vec<u8>> = (0..8).map(|k| frame(k, 64, 64)).collect();
    let refs: Vec<&[u8]> = frames.iter().map(Vec::as_slice).collect();
    video::encode(&path, 64, 64, 30, video::DEFAULT_CODEC, &refs).expect("encode");
    let bytes = std::fs::read(&path).expect("read");
    std::fs::write(&path, &bytes[..bytes.len() / 3]).expect("truncate");
    assert!(
        video::decode(&path)
            .map(|v| v.frames.len() < 8)
            .unwrap_or(true)
    );
    // Odd sizes and wrong frame sizes are refused before FFmpeg is asked.
    let odd = video::encode(&path, 63, 64, 30, video::DEFAULT_CODEC, &refs).expect_err("odd");
    assert!(odd.to_string().contains("even"), "{odd}");
    let short = [&refs[0][..10]];
    let e = video::encode(&path, 64, 64, 30, video::DEFAULT_CODEC, &short).expect_err("short");
    assert!(e.to_string().contains("frame 0 has 10 bytes"), "{e}");
    let e = video::encode(&path, 64, 64, 30, "no-such-codec", &refs).expect_err("codec");
    assert!(e.to_string().contains("no-such-codec"), "{e}");
}
