//! `meta/stats.json` (and the per-episode `stats/...` columns): min, max, mean, std and
//! count per feature dimension; for images per channel on [0, 1], shaped `[3, 1, 1]` as
//! LeRobot stores them.

use serde::Serialize;

/// Running statistics of one feature.
#[derive(Debug, Clone)]
pub struct StatsAcc {
    count: u64,
    sum: Vec<f64>,
    sumsq: Vec<f64>,
    min: Vec<f64>,
    max: Vec<f64>,
    image: bool,
}

/// Final statistics of one feature.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FeatureStats {
    /// Per-dimension minimum.
    pub min: Vec<f64>,
    /// Per-dimension maximum.
    pub max: Vec<f64>,
    /// Per-dimension mean.
    pub mean: Vec<f64>,
    /// Per-dimension population standard deviation.
    pub std: Vec<f64>,
    /// Number of frames (images: pixels) aggregated.
    pub count: u64,
}

impl StatsAcc {
    /// Statistics over `width` dimensions (3 channels for images).
    pub fn new(width: usize, image: bool) -> Self {
        Self {
            count: 0,
            sum: vec![0.0; width],
            sumsq: vec![0.0; width],
            min: vec![f64::INFINITY; width],
            max: vec![f64::NEG_INFINITY; width],
            image,
        }
    }

    /// Adds one frame's values.
    pub fn push(&mut self, v: &[f64]) {
        self.count += 1;
        for (i, x) in v.iter().enumerate() {
            self.sum[i] += x;
            self.sumsq[i] += x * x;
            self.min[i] = self.min[i].min(*x);
            self.max[i] = self.max[i].max(*x);
        }
    }

    /// Adds an interleaved RGB image, scaled to [0, 1].
    pub fn push_rgb(&mut self, rgb: &[u8]) {
        let mut sum = [0.0; 3];
        let mut sumsq = [0.0; 3];
        for px in rgb.chunks_exact(3) {
            for c in 0..3 {
                let x = px[c] as f64 / 255.0;
                sum[c] += x;
                sumsq[c] += x * x;
                self.min[c] = self.min[c].min(x);
                self.max[c] = self.max[c].max(x);
            }
        }
        self.count += (rgb.len() / 3) as u64;
        for c in 0..3 {
            self.sum[c] += sum[c];
            self.sumsq[c] += sumsq[c];
        }
    }

    /// Finalises.
    pub fn finish(&self) -> FeatureStats {
        let n = self.count.max(1) as f64;
        let mean: Vec<f64> = self.sum.iter().map(|s| s / n).collect();
        let std = self
            .sumsq
            .iter()
            .zip(&mean)
            .map(|(q, m)| (q / n - m * m).max(0.0).sqrt())
            .collect();
        FeatureStats {
            min: self.min.clone(),
            max: self.max.clone(),
            mean,
            std,
            count: self.count,
        }
    }

    /// As LeRobot's JSON: vectors, or `[3, 1, 1]` nests for images.
    pub fn to_json(&self) -> serde_json::Value {
        let s = self.finish();
        let shape = |v: &[f64]| -> serde_json::Value {
            if self.image {
                serde_json::json!(v.iter().map(|x| vec![vec![*x]]).collect::<Vec<_>>())
            } else {
                serde_json::json!(v)
            }
        };
        serde_json::json!({"min": shape(&s.min), "max": shape(&s.max), "mean": shape(&s.mean), "std": shape(&s.std), "count": [s.count]})
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_and_std() {
        let mut a = StatsAcc::new(2, false);
        for v in [[1.0, 10.0], [3.0, 10.0]] {
            a.push(&v);
        }
        let s = a.finish();
        assert_eq!(s.mean, vec![2.0, 10.0]);
        assert_eq!(s.std, vec![1.0, 0.0]);
        assert_eq!((s.min[0], s.max[0], s.count), (1.0, 3.0, 2));
    }
}
