//! Joints observed by position only (real encoders): which they are, and — for the
//! offline force localisation only, never for scoring — their velocities by central
//! differences of the recorded positions. The shooting's anchors estimate velocities
//! causally instead ([`super::shoot`]). It does not smooth or filter beyond that.

use crate::recorded::RealData;

/// Frames of past positions from which an unobserved joint velocity is estimated at an
/// anchor (a causal local quadratic fit, differentiated at its last frame).
pub const VELOCITY_WINDOW: usize = 5;

/// Weights `w` over frames `f − n + 1 ..= f` such that `Σ w·q` is the slope at frame `f`
/// (per frame) of the least-squares quadratic through them (a line for 2 frames).
pub fn slope_weights(n: usize) -> Vec<f64> {
    match n {
        0 | 1 => vec![0.0; n],
        2 => vec![-1.0, 1.0],
        _ => {
            // Normal equations of a + b t + c t² on t = −(n−1) ..= 0; the slope at 0 is b.
            let ts: Vec<f64> = (0..n).map(|i| i as f64 - (n - 1) as f64).collect();
            let mut m = [[0.0f64; 3]; 3];
            for &t in &ts {
                let p = [1.0, t, t * t];
                for r in 0..3 {
                    for c in 0..3 {
                        m[r][c] += p[r] * p[c];
                    }
                }
            }
            let inv = invert3(&m);
            ts.iter()
                .map(|&t| inv[1][0] + inv[1][1] * t + inv[1][2] * t * t)
                .collect()
        }
    }
}

fn invert3(m: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
        - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    let mut out = [[0.0; 3]; 3];
    for (r, row) in out.iter_mut().enumerate() {
        for (c, v) in row.iter_mut().enumerate() {
            let (r1, r2) = ((c + 1) % 3, (c + 2) % 3);
            let (c1, c2) = ((r + 1) % 3, (r + 2) % 3);
            *v = (m[r1][c1] * m[r2][c2] - m[r1][c2] * m[r2][c1]) / det;
        }
    }
    out
}

/// The joints `J` with a `qpos:J` and no `qvel:J` dimension, in dataset order.
pub fn position_only(names: &[String]) -> Vec<String> {
    names
        .iter()
        .filter_map(|n| n.strip_prefix("qpos:"))
        .filter(|j| !names.iter().any(|m| *m == format!("qvel:{j}")))
        .map(str::to_string)
        .collect()
}

/// `data` with a `qvel:J` dimension appended for every position-only joint `J`, from
/// central differences of its positions (one-sided at the episode ends).
pub fn with_differenced_velocities(data: &RealData) -> RealData {
    let joints = position_only(&data.names);
    let mut out = data.clone();
    let frame_s = 1.0 / data.fps;
    let cols: Vec<usize> = joints
        .iter()
        .filter_map(|j| data.names.iter().position(|n| *n == format!("qpos:{j}")))
        .collect();
    out.names.extend(joints.iter().map(|j| format!("qvel:{j}")));
    for ep in &mut out.episodes {
        let n = ep.obs.len();
        let rates: Vec<Vec<f64>> = (0..n)
            .map(|f| {
                let (a, b) = (f.saturating_sub(1), (f + 1).min(n - 1));
                cols.iter()
                    .map(|&k| {
                        if b > a {
                            (ep.obs[b][k] - ep.obs[a][k]) / ((b - a) as f64 * frame_s)
                        } else {
                            0.0
                        }
                    })
                    .collect()
            })
            .collect();
        for (row, r) in ep.obs.iter_mut().zip(rates) {
            row.extend(r);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::recorded::RealEpisode;

    #[test]
    fn differenced_velocities_follow_a_ramp_and_only_fill_what_is_missing() {
        let obs: Vec<Vec<f64>> = (0..10)
            .map(|f| vec![0.5 * f as f64 / 50.0, 1.0, 2.0])
            .collect();
        let data = RealData {
            label: "t".into(),
            names: vec!["qpos:a".into(), "qpos:b".into(), "qvel:b".into()],
            fps: 50.0,
            frame_skip: 1,
            episodes: vec![RealEpisode {
                index: 0,
                actions: vec![vec![]; obs.len()],
                obs,
                initial_qpos: None,
                initial_qvel: None,
                anchor_obs: None,
            }],
        };
        assert_eq!(position_only(&data.names), vec!["a".to_string()]);
        let aug = with_differenced_velocities(&data);
        assert_eq!(aug.names.last().map(String::as_str), Some("qvel:a"));
        for row in &aug.episodes[0].obs {
            assert!((row[3] - 0.5).abs() < 1e-9, "{row:?}");
        }
    }
}

#[cfg(test)]
mod slope_tests {
    use super::slope_weights;
    use crate::gap::shoot::ShootConfig;

    #[test]
    fn slope_weights_differentiate_quadratics_exactly_at_the_last_frame() {
        for n in 3..=7 {
            let w = slope_weights(n);
            // q(t) = 2 + 3t − 0.5t² on t = −(n−1)..0: slope at 0 is 3.
            let s: f64 = (0..n)
                .map(|i| {
                    let t = i as f64 - (n - 1) as f64;
                    w[i] * (2.0 + 3.0 * t - 0.5 * t * t)
                })
                .sum();
            assert!((s - 3.0).abs() < 1e-9, "n {n}: {s}");
        }
        assert_eq!(slope_weights(2), vec![-1.0, 1.0]);
    }

    #[test]
    fn the_burn_in_is_neither_anchored_nor_scored() {
        let c = ShootConfig {
            horizon: 4,
            burn_in: 6,
        };
        assert_eq!(c.anchors(16), vec![0, 6, 10, 14]);
        assert!((0..=6).all(|f| !c.is_scored(f)));
        assert!(c.is_scored(7) && !c.is_scored(10) && c.is_scored(15));
    }
}
