//! Identifiability: which fitted effects the held-out data cannot tell apart, and what
//! recording would. Two hypotheses tie when the paired per-segment differences of their
//! held-out discrepancies favour neither by a z of `tie_z`, by mean or by rank (segments
//! are re-anchored, so nearly independent) — e.g. a heavier pushed object and more table friction both
//! slow the push; under replayed commands a delay of every sensor and of every actuator
//! are the same. It does not fit anything.

use super::effects::Effect;

/// The paired z statistic that `best` fits better than `other`, segment by segment
/// (positive: `best` is better): the larger of the mean difference over its standard
/// error and Wilcoxon's signed-rank statistic. Held-out segment differences under contact
/// are heavy-tailed (one segment where a contact went the other way swamps a mean) and
/// often sparse (the object rests in most segments, where two fits differ by noise, which
/// swamps ranks); either test separating two fits is enough. `None` when the segments do
/// not pair up.
pub fn paired_z(best: &[f64], other: &[f64]) -> Option<f64> {
    if best.len() != other.len() || best.len() < 3 {
        return None;
    }
    Some(mean_z(best, other).max(rank_z(best, other)))
}

/// The paired mean difference `other − best` over its standard error.
fn mean_z(best: &[f64], other: &[f64]) -> f64 {
    let d: Vec<f64> = other.iter().zip(best).map(|(o, b)| o - b).collect();
    let n = d.len() as f64;
    let mean = d.iter().sum::<f64>() / n;
    let var = d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    let se = (var / n).sqrt();
    if se > 0.0 {
        mean / se
    } else if mean > 0.0 {
        f64::INFINITY
    } else {
        0.0
    }
}

/// Wilcoxon's signed-rank statistic of `other − best` in its normal approximation (zero
/// differences dropped, tied ranks averaged).
fn rank_z(best: &[f64], other: &[f64]) -> f64 {
    let mut d: Vec<f64> = other
        .iter()
        .zip(best)
        .map(|(o, b)| o - b)
        .filter(|x| *x != 0.0 && x.is_finite())
        .collect();
    if d.is_empty() {
        return 0.0;
    }
    d.sort_by(|a, b| a.abs().total_cmp(&b.abs()));
    let n = d.len();
    let (mut w, mut ties) = (0.0f64, 0.0f64);
    let mut i = 0;
    while i < n {
        let mut j = i;
        while j + 1 < n && d[j + 1].abs() == d[i].abs() {
            j += 1;
        }
        let rank = 0.5 * ((i + 1) + (j + 1)) as f64;
        let t = (j - i + 1) as f64;
        ties += t * t * t - t;
        w += d[i..=j].iter().filter(|x| **x > 0.0).count() as f64 * rank;
        i = j + 1;
    }
    let nf = n as f64;
    let mean = nf * (nf + 1.0) / 4.0;
    let var = nf * (nf + 1.0) * (2.0 * nf + 1.0) / 24.0 - ties / 48.0;
    if var > 0.0 {
        (w - mean) / var.sqrt()
    } else {
        0.0
    }
}

fn family(e: Effect) -> &'static str {
    match e {
        Effect::BodyMass | Effect::JointArmature => "inertia",
        Effect::JointFriction | Effect::ContactFriction => "friction",
        Effect::JointDamping => "damping",
        Effect::ActuatorDelay | Effect::SensorDelay => "delay",
        Effect::ActuatorGain | Effect::ActuatorSaturation | Effect::ActuatorDeadzone => "actuation",
        Effect::SensorBias => "bias",
    }
}

/// What excitation would separate effects `a` and `b`, in one sentence.
pub fn excitation(a: Effect, b: Effect) -> String {
    let mut f = [family(a), family(b)];
    f.sort_unstable();
    match (f[0], f[1]) {
        ("friction", "inertia") => "record the same motion at two speeds (or accelerations): a \
             mass or inertia error scales with acceleration, a friction force does not"
            .into(),
        ("damping", "friction") => "record at two speeds: viscous damping grows with speed, dry \
             friction does not"
            .into(),
        ("damping", "inertia") => "record at two frequencies: an inertia error grows with the \
             acceleration, damping with the velocity"
            .into(),
        ("delay", "delay") => "record with feedback on a sensor whose delay is not in question \
             (or replay the policy closed loop with --policy): a sensor delay changes what \
             the controller saw, a command delay only when it acted"
            .into(),
        ("actuation", "inertia") | ("actuation", "friction") => "command steps of two sizes at \
             rest and in motion: a gain, deadzone or saturation depends on the command size, \
             a friction or inertia error on the motion"
            .into(),
        ("actuation", "actuation") => "command a slow ramp through the whole command range: a \
             gain scales every size, a deadzone removes the smallest, a saturation the largest"
            .into(),
        _ => "record motions that excite the two differently: other speeds, accelerations and \
             command sizes than in this recording"
            .into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paired_z_ties_equal_fits_and_separates_a_clearly_worse_one() {
        let best: Vec<f64> = (0..40).map(|i| 1.0 + 0.1 * ((i * 7) % 5) as f64).collect();
        let same: Vec<f64> = best
            .iter()
            .enumerate()
            .map(|(i, b)| b + 0.01 * ((i % 3) as f64 - 1.0))
            .collect();
        let worse: Vec<f64> = best.iter().map(|b| b + 0.3).collect();
        assert!(paired_z(&best, &same).is_some_and(|z| z.abs() < 2.0));
        assert!(paired_z(&best, &worse).is_some_and(|z| z > 5.0));
        // Most segments favour `best`; one contact that went the other way by a lot does
        // not make it a tie.
        let mut outlier = worse.clone();
        outlier[3] = best[3] - 100.0;
        assert!(paired_z(&best, &outlier).is_some_and(|z| z > 4.0));
        assert!(paired_z(&best, &best[1..]).is_none());
        assert!(excitation(Effect::BodyMass, Effect::ContactFriction).contains("two speeds"));
    }
}
