//! The simulated three-finger hand of `hand3_tactile_v1` running the grasp trials of
//! Sec. 4.5.1 in MuJoCo: a top grasp at a mount pose (descend, close with constant
//! torque, lift), the recorded window around the lift's start (tactile electrodes,
//! wrist force-torque, finger angles at 100 Hz), the shake, and the regrasp from a
//! lifted grasp (lower, open, move by an adjustment, close, lift).
//!
//! Every motion is a straight-line interpolation of the six mount servos' targets; the
//! fingers are torque-driven (the force grip). Not here: the features, the predictor
//! (`hand::world`), files (`dataset`).

use super::config::{GraspObject, MountPose, TrialConfig};
use super::electrodes::ElectrodeSpread;
use crate::TactileError;
use crate::features::GraspSequence;
use crate::image::ELECTRODES;
use closedloop_sim::{Scene, Shooter, elements};

/// The scene the trials run in.
pub const SCENE: &str = "hand3_tactile_v1";
/// Fingertips (tactile sensors).
pub const FINGERS: usize = 3;
/// Non-tactile values per frame: wrist force (3), torque (3), finger joint angles (7).
pub const STATE_DIMS: usize = 13;
/// Names of the non-tactile values, in frame order.
pub const STATE_NAMES: [&str; STATE_DIMS] = [
    "wrist_force:x",
    "wrist_force:y",
    "wrist_force:z",
    "wrist_torque:x",
    "wrist_torque:y",
    "wrist_torque:z",
    "f1_prox",
    "f1_dist",
    "f2_prox",
    "f2_dist",
    "f3_prox",
    "f3_dist",
    "spread",
];
const MOUNT: [&str; 6] = ["mx", "my", "mz", "mroll", "mpitch", "myaw"];

/// The window recorded around a grasp's lift: `2 × window_frames` frames, the lift
/// starting at the middle one.
#[derive(Debug, Clone, PartialEq)]
pub struct GraspRecord {
    /// The mount pose of the grasp.
    pub pose: MountPose,
    /// The frames: electrodes fingertip-major (`FINGERS × ELECTRODES`) and
    /// [`STATE_NAMES`] values.
    pub sequence: GraspSequence,
}

/// The hand, one object, and the state of the trial in progress.
pub struct HandSim {
    shooter: Shooter,
    cfg: TrialConfig,
    object: GraspObject,
    spread: ElectrodeSpread,
    mount: [usize; 6],
    fingers: [usize; FINGERS],
    spread_actuator: usize,
    steps_per_frame: usize,
    /// The pose of the last grasp, while the hand holds (or tried to hold) something.
    pose: Option<MountPose>,
}

fn sim(e: closedloop_sim::SimError) -> TactileError {
    TactileError::Sim(e.to_string())
}

fn lerp(a: &MountPose, b: &MountPose, s: f64) -> MountPose {
    std::array::from_fn(|k| a[k] + (b[k] - a[k]) * s)
}

fn with_z(p: &MountPose, z: f64) -> MountPose {
    let mut q = *p;
    q[2] = z;
    q
}

impl HandSim {
    /// The hand of `scene` (normally [`SCENE`]) grasping `object`.
    pub fn new(scene: &Scene, object: GraspObject, cfg: TrialConfig) -> Result<Self, TactileError> {
        let model = scene.model_with(&[]).map_err(sim)?;
        let acts = elements::actuators(&model);
        let find = |name: &str| {
            acts.iter()
                .find(|a| a.name == name)
                .map(|a| a.id)
                .ok_or_else(|| TactileError::Sim(format!("the scene has no actuator '{name}'")))
        };
        let mut mount = [0; 6];
        for (m, name) in mount.iter_mut().zip(MOUNT) {
            *m = find(name)?;
        }
        let fingers = [find("f1")?, find("f2")?, find("f3")?];
        let spread_actuator = find("spread")?;
        let mut names: Vec<String> = (1..=FINGERS)
            .flat_map(|f| (1..=ELECTRODES).map(move |e| format!("sensor:f{f}_e{e}")))
            .collect();
        names.extend((0..3).map(|i| format!("sensor:wrist_force:{i}")));
        names.extend((0..3).map(|i| format!("sensor:wrist_torque:{i}")));
        names.extend(STATE_NAMES[6..].iter().map(|j| format!("sensor:{j}")));
        names.push(format!("body:{}:z", object.name()));
        let shooter = Shooter::new(scene, &[], &names).map_err(sim)?;
        let centres = Self::pad_centres(scene)?;
        let spread = ElectrodeSpread::new(&centres, cfg.spread_m)?;
        let dt = shooter.timestep();
        let steps_per_frame = ((1.0 / cfg.frame_rate_hz) / dt).round().max(1.0) as usize;
        Ok(Self {
            shooter,
            cfg,
            object,
            spread,
            mount,
            fingers,
            spread_actuator,
            steps_per_frame,
            pose: None,
        })
    }

    /// Finger 1's pad centres at the model's rest pose (the fingertips are alike).
    fn pad_centres(scene: &Scene) -> Result<Vec<[f64; 3]>, TactileError> {
        let names: Vec<String> = (1..=ELECTRODES)
            .flat_map(|e| ["x", "y", "z"].map(|a| format!("site:f1_e{e}:{a}")))
            .collect();
        let mut s = Shooter::new(scene, &[], &names).map_err(sim)?;
        s.start(None, None, &[]).map_err(sim)?;
        let v = s.read();
        Ok(v.chunks(3).map(|c| [c[0], c[1], c[2]]).collect())
    }

    /// The object grasped.
    pub fn object(&self) -> GraspObject {
        self.object
    }

    /// The protocol.
    pub fn config(&self) -> &TrialConfig {
        &self.cfg
    }

    /// Simulator steps per trial phase of `seconds`.
    fn steps(&self, seconds: f64) -> usize {
        (seconds / self.shooter.timestep()).round() as usize
    }

    /// Runs `seconds` with mount targets `pose(s)` (s from 0 to 1) and finger command
    /// `grip`, recording frames into `record` when given.
    fn run(
        &mut self,
        seconds: f64,
        grip: f64,
        pose: impl Fn(f64) -> MountPose,
        mut record: Option<&mut GraspSequence>,
    ) -> Result<(), TactileError> {
        let n = self.steps(seconds);
        let mut ctrl = vec![0.0; self.shooter.nu()];
        for i in 0..n {
            let p = pose(i as f64 / n as f64);
            for (k, a) in self.mount.iter().enumerate() {
                ctrl[*a] = p[k];
            }
            for a in self.fingers {
                ctrl[a] = grip;
            }
            ctrl[self.spread_actuator] = 0.0;
            self.shooter.step(&ctrl).map_err(sim)?;
            if let Some(r) = record.as_deref_mut()
                && (i + 1).is_multiple_of(self.steps_per_frame)
            {
                self.record_frame(r)?;
            }
        }
        Ok(())
    }

    fn record_frame(&self, into: &mut GraspSequence) -> Result<(), TactileError> {
        let v = self.shooter.read();
        let pads = FINGERS * ELECTRODES;
        let mut tactile = Vec::with_capacity(pads);
        for f in 0..FINGERS {
            tactile.extend(
                self.spread
                    .apply(&v[f * ELECTRODES..(f + 1) * ELECTRODES])?,
            );
        }
        into.tactile.push(tactile);
        into.state.push(v[pads..pads + STATE_DIMS].to_vec());
        Ok(())
    }

    /// Height of the object's centre (m).
    pub fn object_height(&self) -> f64 {
        self.shooter.read()[FINGERS * ELECTRODES + STATE_DIMS]
    }

    /// Closes at `pose` and lifts; `before` holds the frames recorded on the way in.
    fn close_and_lift(
        &mut self,
        pose: MountPose,
        mut before: GraspSequence,
    ) -> Result<GraspRecord, TactileError> {
        let grip = self.cfg.grip_command;
        self.run(self.cfg.close_s, grip, |_| pose, Some(&mut before))?;
        let w = self.cfg.window_frames();
        if before.len() < w {
            return Err(TactileError::Config(format!(
                "the approach and close record {} frames; the window needs {w} before the lift",
                before.len()
            )));
        }
        let mut window = before.split_off(before.len() - w);
        let lifted = with_z(&pose, 0.0);
        self.run(
            self.cfg.lift_s,
            grip,
            |s| lerp(&pose, &lifted, s),
            Some(&mut window),
        )?;
        if window.len() < 2 * w {
            return Err(TactileError::Config(format!(
                "the lift records {} frames; the window needs {w} after its start",
                window.len() - w
            )));
        }
        window.truncate(2 * w);
        self.pose = Some(pose);
        Ok(GraspRecord {
            pose,
            sequence: window,
        })
    }

    /// A fresh trial: the scene at rest, then a top grasp at `pose`, lifted.
    pub fn grasp(&mut self, pose: MountPose) -> Result<GraspRecord, TactileError> {
        self.shooter.start(None, None, &[]).map_err(sim)?;
        let (open, above) = (self.cfg.open_command, with_z(&pose, 0.0));
        self.run(self.cfg.settle_s, open, |_| above, None)?;
        let mut before = GraspSequence::default();
        let approach = self.cfg.approach_s;
        self.run(
            approach,
            open,
            |s| lerp(&above, &pose, s),
            Some(&mut before),
        )?;
        self.close_and_lift(pose, before)
    }

    /// Puts the object back down, opens, and grasps again at the last grasp's pose moved
    /// by `adjustment` (clamped to the protocol's `max_adjustment`); returns the new
    /// record and the adjustment actually made.
    pub fn regrasp(
        &mut self,
        adjustment: &MountPose,
    ) -> Result<(GraspRecord, MountPose), TactileError> {
        let last = self
            .pose
            .ok_or_else(|| TactileError::Config("a regrasp needs a grasp to start from".into()))?;
        let made: MountPose = std::array::from_fn(|k| {
            let m = self.cfg.max_adjustment[k];
            if adjustment[k].is_finite() {
                adjustment[k].clamp(-m, m)
            } else {
                0.0
            }
        });
        let next: MountPose = std::array::from_fn(|k| last[k] + made[k]);
        let (grip, open) = (self.cfg.grip_command, self.cfg.open_command);
        let lifted = with_z(&last, 0.0);
        self.run(self.cfg.lift_s, grip, |s| lerp(&lifted, &last, s), None)?;
        let [release, retreat, reposition, descend] = self.cfg.regrasp_phases_s;
        self.run(release, open, |_| last, None)?;
        let clear = self.cfg.palm_clearance_m + 0.02;
        let (up, next_up) = (
            with_z(&last, last[2] + clear),
            with_z(&next, next[2] + clear),
        );
        self.run(retreat, open, |s| lerp(&last, &up, s), None)?;
        let mut before = GraspSequence::default();
        self.run(
            reposition,
            open,
            |s| lerp(&up, &next_up, s),
            Some(&mut before),
        )?;
        self.run(
            descend,
            open,
            |s| lerp(&next_up, &next, s),
            Some(&mut before),
        )?;
        Ok((self.close_and_lift(next, before)?, made))
    }

    /// Shakes the lifted grasp (sinusoids in x, y, z, roll, pitch), holds still, and
    /// reports whether the object is still in the hand.
    pub fn shake(&mut self) -> Result<bool, TactileError> {
        let last = self
            .pose
            .ok_or_else(|| TactileError::Config("a shake needs a grasp to shake".into()))?;
        let lifted = with_z(&last, 0.0);
        let c = self.cfg.clone();
        let w = 2.0 * std::f64::consts::PI / c.shake_period_s;
        self.run(
            c.shake_s,
            c.grip_command,
            |s| {
                let t = s * c.shake_s;
                let (am, ar) = (c.shake_amplitude_m, c.shake_amplitude_rad);
                let mut p = lifted;
                p[0] += am * (w * t + 1.0).sin();
                p[1] += am * (w * t + 2.0).sin();
                p[2] += am * (w * t).sin();
                p[3] += ar * (w * t + 0.5).sin();
                p[4] += ar * (w * t + 1.5).sin();
                p
            },
            None,
        )?;
        self.run(c.hold_s, c.grip_command, |_| lifted, None)?;
        Ok(self.object_height() > c.held_above_m)
    }
}
