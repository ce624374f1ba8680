//! Explicit seeds. Every random draw in closedloop comes from an RNG built here from a `u64`
//! seed; parallel workers get child seeds from [`SeedSeq`], so results do not depend on the
//! number of threads or their scheduling.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// The RNG used everywhere: ChaCha8, portable and reproducible across platforms.
pub type Rng = ChaCha8Rng;

/// An RNG seeded from `seed`.
pub fn rng_from_seed(seed: u64) -> Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// Derives independent child seeds from a root seed (SplitMix64 over `root ⊕ index`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SeedSeq {
    root: u64,
}

impl SeedSeq {
    /// A sequence rooted at `root`.
    pub fn new(root: u64) -> Self {
        Self { root }
    }

    /// The `index`-th child seed; the same `(root, index)` always gives the same seed.
    pub fn child(&self, index: u64) -> u64 {
        splitmix64(splitmix64(self.root) ^ index.wrapping_mul(0x9E37_79B9_7F4A_7C15))
    }
}

/// One standard-normal draw (Box–Muller on two uniform draws; exact, not an approximation).
pub fn standard_normal(rng: &mut Rng) -> f64 {
    use rand::RngExt;
    // u1 in (0, 1]: avoids ln(0).
    let u1: f64 = 1.0 - rng.random::<f64>();
    let u2: f64 = rng.random();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::RngExt;

    #[test]
    fn standard_normal_moments() {
        let mut r = rng_from_seed(3);
        let n = 200_000;
        let v: Vec<f64> = (0..n).map(|_| standard_normal(&mut r)).collect();
        let mean = v.iter().sum::<f64>() / n as f64;
        let var = v.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / n as f64;
        assert!(mean.abs() < 0.01, "{mean}");
        assert!((var - 1.0).abs() < 0.01, "{var}");
    }

    #[test]
    fn same_seed_same_numbers() {
        let a: Vec<f64> = (0..4)
            .map(|_| 0.0)
            .scan(rng_from_seed(7), |r, _| Some(r.random()))
            .collect();
        let b: Vec<f64> = (0..4)
            .map(|_| 0.0)
            .scan(rng_from_seed(7), |r, _| Some(r.random()))
            .collect();
        assert_eq!(a, b);
    }

    #[test]
    fn children_differ() {
        let s = SeedSeq::new(1);
        let kids: std::collections::HashSet<u64> = (0..1000).map(|i| s.child(i)).collect();
        assert_eq!(kids.len(), 1000);
        assert_ne!(SeedSeq::new(2).child(0), s.child(0));
    }
}
