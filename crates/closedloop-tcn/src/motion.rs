//! Scripted palm paths of the pouring analogue (thesis Sec. 5.4.1: "positive
//! demonstrations of the task at hand" and "interactions that do not involve pouring, such
//! as moving cups around, tipping them over, spilling beads"). A path is a list of palm
//! poses (x, y, z in m, roll about x in rad; roll < 0 tilts the source towards the
//! recipient) with smooth-step interpolation between them, and the interval during which
//! the palm holds the source. Durations are drawn per sequence, so no two sequences share
//! a timing, and scaled down when they would not fit the horizon.
//!
//! The same path drives either embodiment: the robot's servo targets or the hand's mocap.

use closedloop_core::seed::Rng;
use closedloop_sim::task::PourTask;
use rand::RngExt;
use serde::{Deserialize, Serialize};

/// What a sequence shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SequenceKind {
    /// Grasp, lift, carry over the recipient, tilt past horizontal, hold while the beads
    /// run, tilt back, put the source back, let go.
    Pour,
    /// Grasp and carry the source to one or two other places, put it down.
    Move,
    /// A pour away from the recipient: the beads land on the table.
    Spill,
    /// Grasp, tilt sideways and let go: the source falls over.
    Tip,
    /// Random motions of the palm in free space, touching nothing (the pose-imitation data
    /// of Sec. 5.3.3: the embodiment moves, the cups stay).
    Wave,
}

impl SequenceKind {
    /// Every kind.
    pub const ALL: [SequenceKind; 5] = [
        SequenceKind::Pour,
        SequenceKind::Move,
        SequenceKind::Spill,
        SequenceKind::Tip,
        SequenceKind::Wave,
    ];

    /// The name used in task strings (`pour`, `move`, ...).
    pub fn label(self) -> &'static str {
        match self {
            SequenceKind::Pour => "pour",
            SequenceKind::Move => "move",
            SequenceKind::Spill => "spill",
            SequenceKind::Tip => "tip",
            SequenceKind::Wave => "wave",
        }
    }

    /// Parses a [`SequenceKind::label`].
    pub fn parse(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.label() == s)
    }
}

/// A palm path and its grasp interval.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Motion {
    /// (step, pose) waypoints, steps increasing, the first at step 0.
    pub keys: Vec<(usize, [f64; 4])>,
    /// First step at which the palm holds the source.
    pub grasp_at: usize,
    /// First step at which it no longer does.
    pub release_at: usize,
}

fn smoothstep(s: f64) -> f64 {
    let s = s.clamp(0.0, 1.0);
    s * s * (3.0 - 2.0 * s)
}

impl Motion {
    /// The palm pose at step `t` (held at the last waypoint after it).
    pub fn pose(&self, t: usize) -> [f64; 4] {
        let i = self.keys.partition_point(|(k, _)| *k <= t);
        if i == 0 {
            return self.keys[0].1;
        }
        if i == self.keys.len() {
            return self.keys[i - 1].1;
        }
        let ((t0, a), (t1, b)) = (self.keys[i - 1], self.keys[i]);
        let s = smoothstep((t - t0) as f64 / (t1 - t0) as f64);
        [0, 1, 2, 3].map(|j| a[j] + s * (b[j] - a[j]))
    }

    /// Whether the palm holds the source during step `t`.
    pub fn holding(&self, t: usize) -> bool {
        (self.grasp_at..self.release_at).contains(&t)
    }
}

/// Builds a path from a start pose and (duration, pose) segments; the segment index after
/// which the grasp starts and ends are given. Durations are scaled to end by `horizon - 3`.
struct Builder {
    start: [f64; 4],
    segments: Vec<(f64, [f64; 4])>,
    grasp_after: Option<usize>,
    release_after: usize,
}

impl Builder {
    fn new(start: [f64; 4]) -> Self {
        Self {
            start,
            segments: Vec::new(),
            grasp_after: None,
            release_after: usize::MAX,
        }
    }
    fn to(&mut self, duration: f64, pose: [f64; 4]) -> &mut Self {
        self.segments.push((duration, pose));
        self
    }
    fn grasp(&mut self) -> &mut Self {
        self.grasp_after = Some(self.segments.len());
        self
    }
    fn release(&mut self) -> &mut Self {
        self.release_after = self.segments.len();
        self
    }
    fn last(&self) -> [f64; 4] {
        self.segments.last().map_or(self.start, |s| s.1)
    }
    fn build(&self, horizon: usize) -> Motion {
        let total: f64 = self.segments.iter().map(|s| s.0).sum();
        let room = horizon.saturating_sub(3).max(self.segments.len()) as f64;
        let scale = if total > room { room / total } else { 1.0 };
        let mut keys = vec![(0, self.start)];
        let (mut t, mut acc) = (0usize, 0.0);
        // A grasp after no segment is held from the start.
        let mut grasp_at = if self.grasp_after == Some(0) {
            0
        } else {
            horizon
        };
        let mut release_at = horizon;
        for (i, (d, pose)) in self.segments.iter().enumerate() {
            acc += d * scale;
            t = (acc.round() as usize).max(t + 1);
            keys.push((t, *pose));
            if Some(i + 1) == self.grasp_after {
                grasp_at = t;
            }
            if i + 1 == self.release_after {
                release_at = t;
            }
        }
        Motion {
            keys,
            grasp_at,
            release_at: release_at.max(grasp_at),
        }
    }
}

fn with(
    p: [f64; 4],
    x: Option<f64>,
    y: Option<f64>,
    z: Option<f64>,
    roll: Option<f64>,
) -> [f64; 4] {
    [
        x.unwrap_or(p[0]),
        y.unwrap_or(p[1]),
        z.unwrap_or(p[2]),
        roll.unwrap_or(p[3]),
    ]
}

/// Plans a sequence of `kind` for containers at `source_xy` / `recipient_xy` within
/// `horizon` steps of 0.05 s. `held`: the palm starts at the grasp pose holding the source
/// (as the robot does at the pouring task's reset), with no approach.
pub fn plan(
    kind: SequenceKind,
    held: bool,
    source_xy: [f64; 2],
    recipient_xy: [f64; 2],
    horizon: usize,
    rng: &mut Rng,
) -> Motion {
    let mut u = |lo: f64, hi: f64| rng.random_range(lo..hi);
    let home = [u(-0.24, -0.16), u(-0.33, -0.23), u(0.19, 0.25), 0.0];
    let grasp = PourTask::grasp_pose(source_xy);
    let pre = [grasp[0] - 0.05, grasp[1], grasp[2] + 0.04, 0.0];
    if kind == SequenceKind::Wave {
        let mut b = Builder::new(home);
        for _ in 0..6 {
            let p = [u(-0.22, 0.15), u(-0.32, 0.22), u(0.1, 0.32), u(-1.5, 1.5)];
            b.to(u(10.0, 20.0), p);
        }
        return b.build(horizon);
    }
    let mut b = Builder::new(if held { grasp } else { home });
    if held {
        b.grasp_after = Some(0);
    } else {
        b.to(u(8.0, 12.0), pre)
            .to(u(3.0, 5.0), grasp)
            .to(3.0, grasp)
            .grasp();
    }
    let lift = u(0.17, 0.22);
    match kind {
        SequenceKind::Pour | SequenceKind::Spill => {
            let over = if kind == SequenceKind::Pour {
                [
                    recipient_xy[0] - 0.06 + u(-0.01, 0.01),
                    recipient_xy[1] - 0.085 + u(-0.01, 0.01),
                ]
            } else {
                [u(-0.2, 0.1), u(-0.32, -0.2)]
            };
            // A spill tilts either way; a pour always towards the recipient (+y).
            let sign = if kind == SequenceKind::Spill && u(0.0, 1.0) < 0.5 {
                1.0
            } else {
                -1.0
            };
            let tilt = sign * u(1.7, 2.2);
            let above = [over[0], over[1], lift, 0.0];
            b.to(u(6.0, 9.0), with(grasp, None, None, Some(lift), None))
                .to(u(8.0, 12.0), above)
                .to(u(10.0, 16.0), with(above, None, None, None, Some(tilt)))
                .to(u(8.0, 14.0), with(above, None, None, None, Some(tilt)))
                .to(u(6.0, 10.0), above);
            let place = [source_xy[0] + u(-0.02, 0.02), source_xy[1] + u(-0.02, 0.02)];
            let down = PourTask::grasp_pose(place);
            b.to(u(8.0, 12.0), with(down, None, None, Some(lift), None))
                .to(
                    u(5.0, 7.0),
                    with(down, None, None, Some(down[2] + 0.005), None),
                );
            b.to(2.0, b.last()).release();
        }
        SequenceKind::Move => {
            let lift = u(0.1, 0.2);
            b.to(u(6.0, 9.0), with(grasp, None, None, Some(lift), None));
            for _ in 0..if u(0.0, 1.0) < 0.5 { 1 } else { 2 } {
                let p = PourTask::grasp_pose([u(-0.14, 0.12), u(-0.24, -0.04)]);
                b.to(u(10.0, 16.0), with(p, None, None, Some(lift), None));
            }
            let last = b.last();
            b.to(
                u(6.0, 9.0),
                with(last, None, None, Some(grasp[2] + 0.005), None),
            )
            .to(2.0, with(last, None, None, Some(grasp[2] + 0.005), None))
            .release();
        }
        SequenceKind::Wave => unreachable!("planned above"),
        SequenceKind::Tip => {
            let up = with(grasp, None, None, Some(grasp[2] + u(0.02, 0.05)), None);
            let side = if u(0.0, 1.0) < 0.5 { 1.0 } else { -1.0 };
            b.to(u(4.0, 7.0), up).to(
                u(5.0, 8.0),
                with(up, None, None, None, Some(side * u(1.5, 2.0))),
            );
            b.to(1.0, b.last()).release();
        }
    }
    let end = b.last();
    b.to(u(8.0, 12.0), [end[0] - 0.08, end[1] - 0.05, 0.22, 0.0]);
    b.build(horizon)
}

#[cfg(test)]
mod tests {
    use super::*;
    use closedloop_core::seed::rng_from_seed;

    #[test]
    fn paths_fit_the_horizon_and_hold_in_between() {
        for (i, kind) in SequenceKind::ALL.into_iter().enumerate() {
            if kind == SequenceKind::Wave {
                let m = plan(
                    kind,
                    false,
                    [0.0, -0.1],
                    [0.0, 0.1],
                    100,
                    &mut rng_from_seed(i as u64),
                );
                assert!((0..100).all(|t| !m.holding(t)), "a wave never grasps");
                continue;
            }
            for seed in 0..20 {
                let mut rng = rng_from_seed(seed * 10 + i as u64);
                let m = plan(kind, false, [0.0, -0.1], [0.0, 0.1], 100, &mut rng);
                let last = m.keys.last().expect("keys").0;
                assert!(last <= 97, "{kind:?}: ends at {last}");
                assert!(m.keys.windows(2).all(|w| w[0].0 < w[1].0));
                assert!(m.grasp_at > 5 && m.grasp_at < m.release_at && m.release_at < last);
                // At the grasp the palm is at the grasp pose.
                let g = PourTask::grasp_pose([0.0, -0.1]);
                let p = m.pose(m.grasp_at);
                assert!(
                    (0..4).all(|j| (p[j] - g[j]).abs() < 1e-9),
                    "{kind:?}: {p:?}"
                );
                assert_eq!(m.pose(1000), m.keys.last().expect("keys").1);
            }
        }
        assert_eq!(SequenceKind::parse("spill"), Some(SequenceKind::Spill));
        let mut rng = rng_from_seed(7);
        let held = plan(
            SequenceKind::Pour,
            true,
            [0.0, -0.1],
            [0.0, 0.1],
            100,
            &mut rng,
        );
        assert_eq!(held.grasp_at, 0);
        assert!(held.holding(0) && held.release_at > 60);
        assert_eq!(held.pose(0), PourTask::grasp_pose([0.0, -0.1]));
    }
}
