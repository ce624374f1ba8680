//! Where the demonstrations lie (thesis Sec. 2.5.3: "5 demonstrations, corresponding to 5
//! door poses"): a person placing the object for a handful of demonstrations spreads them
//! over the training area rather than drawing them at random, and with 5 demonstrations a
//! random draw often leaves a whole side of the area undemonstrated. [`record_spread`]
//! orders candidate instances by farthest-point selection over their standardised object
//! poses ([`spread_order`]) and demonstrates them in that order.
//!
//! Not here: the demonstrator itself and the dataset format ([`crate::demos`]).

use crate::VisuomotorError;
use crate::demos::{Demonstration, record_on};
use closedloop_core::{Env, SeedSeq};
use closedloop_sim::{MujocoEnv, Scene};

/// Farthest-point order of `points` (each standardised per coordinate over the set): the
/// point nearest the mean first, then each next the one whose nearest chosen point is
/// farthest. Returns a permutation of `0..points.len()`.
pub fn spread_order(points: &[Vec<f64>]) -> Vec<usize> {
    let n = points.len();
    if n == 0 {
        return Vec::new();
    }
    let d = points[0].len();
    let mean: Vec<f64> = (0..d)
        .map(|j| points.iter().map(|p| p[j]).sum::<f64>() / n as f64)
        .collect();
    let sd: Vec<f64> = (0..d)
        .map(|j| {
            let v = points.iter().map(|p| (p[j] - mean[j]).powi(2)).sum::<f64>() / n as f64;
            v.sqrt().max(1e-9)
        })
        .collect();
    let z: Vec<Vec<f64>> = points
        .iter()
        .map(|p| (0..d).map(|j| (p[j] - mean[j]) / sd[j]).collect())
        .collect();
    let dist = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<f64>();
    // Each left candidate's squared distance to its nearest chosen point; before any is
    // chosen, minus its distance to the mean (so the most central is taken first).
    let mut nearest: Vec<f64> = z
        .iter()
        .map(|p| -p.iter().map(|x| x * x).sum::<f64>())
        .collect();
    let mut left: Vec<usize> = (0..n).collect();
    let mut order = Vec::with_capacity(n);
    while !left.is_empty() {
        let pos = (0..left.len())
            .max_by(|&a, &b| nearest[left[a]].total_cmp(&nearest[left[b]]))
            .expect("not empty");
        let c = left.swap_remove(pos);
        order.push(c);
        for &o in &left {
            let dd = dist(&z[o], &z[c]);
            nearest[o] = if order.len() == 1 {
                dd
            } else {
                nearest[o].min(dd)
            };
        }
    }
    order
}

/// As [`crate::demos::record`], but on instances spread over the task's area: of
/// `candidates` instance seeds drawn from `seed`, their object poses (the pose label's
/// first three points) are put in [`spread_order`] and demonstrated in that order; a failed
/// demonstration is skipped and the next in the order tried. Returns the demonstrations
/// and the number of instances tried.
pub fn record_spread(
    scene: &Scene,
    count: usize,
    candidates: usize,
    seed: u64,
) -> Result<(Vec<Demonstration>, usize), VisuomotorError> {
    let mut env = MujocoEnv::new(scene, &[])?;
    let names = env.spec().observation.names.clone();
    let idx: Vec<usize> = env
        .task()
        .pose_label_names()
        .iter()
        .take(9)
        .filter_map(|l| names.iter().position(|n| n == l))
        .collect();
    if idx.is_empty() {
        return Err(VisuomotorError::Config(format!(
            "{} has no object pose to spread demonstrations over",
            scene.name
        )));
    }
    let seeds = SeedSeq::new(seed);
    let mut poses = Vec::with_capacity(candidates);
    for i in 0..candidates {
        let x = env.reset(seeds.child(i as u64))?;
        poses.push(idx.iter().map(|&j| x[j]).collect::<Vec<f64>>());
    }
    let order = spread_order(&poses);
    record_on(
        &mut env,
        order.into_iter().map(|c| seeds.child(c as u64)),
        count,
    )
}

#[cfg(test)]
mod tests {
    use super::spread_order;
    use closedloop_core::seed::{rng_from_seed, standard_normal};

    fn sq(a: &[f64], b: &[f64]) -> f64 {
        a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum()
    }

    /// Each coordinate standardised over the set, as `spread_order` sees the points.
    fn standardised(p: &[Vec<f64>]) -> Vec<Vec<f64>> {
        let n = p.len() as f64;
        let d = p[0].len();
        let m: Vec<f64> = (0..d)
            .map(|j| p.iter().map(|q| q[j]).sum::<f64>() / n)
            .collect();
        let s: Vec<f64> = (0..d)
            .map(|j| (p.iter().map(|q| (q[j] - m[j]).powi(2)).sum::<f64>() / n).sqrt())
            .collect();
        p.iter()
            .map(|q| (0..d).map(|j| (q[j] - m[j]) / s[j]).collect())
            .collect()
    }

    fn min_gap(z: &[Vec<f64>], chosen: &[usize]) -> f64 {
        let mut m = f64::INFINITY;
        for (k, &a) in chosen.iter().enumerate() {
            for &b in &chosen[k + 1..] {
                m = m.min(sq(&z[a], &z[b]).sqrt());
            }
        }
        m
    }

    #[test]
    fn the_order_starts_central_then_takes_the_farthest_and_spreads_wider_than_random() {
        let mut rng = rng_from_seed(5);
        // Coordinates on different scales (metres and radians, say): standardising matters.
        let pts: Vec<Vec<f64>> = (0..64)
            .map(|_| {
                vec![
                    0.08 * standard_normal(&mut rng),
                    0.04 * standard_normal(&mut rng),
                    0.5 * standard_normal(&mut rng),
                ]
            })
            .collect();
        let order = spread_order(&pts);
        let mut sorted = order.clone();
        sorted.sort_unstable();
        assert_eq!(sorted, (0..64).collect::<Vec<_>>());
        let z = standardised(&pts);
        let zero = [0.0; 3];
        let central = (0..64)
            .min_by(|&a, &b| sq(&z[a], &zero).total_cmp(&sq(&z[b], &zero)))
            .unwrap();
        assert_eq!(order[0], central);
        let far = (0..64)
            .max_by(|&a, &b| sq(&z[a], &z[central]).total_cmp(&sq(&z[b], &z[central])))
            .unwrap();
        assert_eq!(order[1], far);
        // Five spread poses lie farther apart than any of several random draws of five.
        let spread = min_gap(&z, &order[..5]);
        for k in 0..10 {
            let random: Vec<usize> = (0..5).map(|i| 5 * k + i).collect();
            let r = min_gap(&z, &random);
            assert!(spread > r, "spread {spread} vs random draw {k}: {r}");
        }
    }

    #[test]
    fn empty_and_single_sets() {
        assert!(spread_order(&[]).is_empty());
        assert_eq!(spread_order(&[vec![1.0, 2.0]]), vec![0]);
    }
}
