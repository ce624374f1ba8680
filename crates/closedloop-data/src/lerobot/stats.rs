//! `meta/stats.json` (and the per-episode `stats/...` columns) as LeRobot writes them: min,
//! max, mean, std, count and the quantiles q01, q10, q50, q90, q99 per feature dimension;
//! images per channel on [0, 1], shaped `[3, 1, 1]`, their `count` in frames.
//!
//! Quantiles are exact (linear interpolation between order statistics, NumPy's default):
//! vectors keep their values, images a 256-bin histogram per channel (pixels are bytes, so
//! the histogram loses nothing). LeRobot estimates them from a 5000-bin histogram and, for
//! images, from a sample of frames; the two agree to within (max − min) / 5000. Booleans
//! are counted as 0/1, as LeRobot's float promotion does.

use serde::Serialize;

/// LeRobot's quantile keys and levels.
pub const QUANTILES: [(&str, f64); 5] = [
    ("q01", 0.01),
    ("q10", 0.10),
    ("q50", 0.50),
    ("q90", 0.90),
    ("q99", 0.99),
];

/// Running statistics of one feature.
#[derive(Debug, Clone)]
pub struct StatsAcc {
    width: usize,
    frames: u64,
    /// Vectors: every frame's values, row-major (frames × width).
    values: Vec<f64>,
    /// Images: per channel, how many pixels have each byte value.
    histogram: Option<Box<[[u64; 256]; 3]>>,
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
    /// Per-dimension quantiles, in the order of [`QUANTILES`].
    pub quantiles: Vec<Vec<f64>>,
    /// Number of frames aggregated (for images too, as LeRobot counts them).
    pub count: u64,
}

/// The `q`-quantile of sorted values (linear between order statistics).
fn quantile_sorted(sorted: &[f64], q: f64) -> f64 {
    let pos = q * (sorted.len() - 1) as f64;
    let lo = pos.floor() as usize;
    let hi = (lo + 1).min(sorted.len() - 1);
    sorted[lo] + (pos - lo as f64) * (sorted[hi] - sorted[lo])
}

/// The value of rank `r` (0-based) in the data a byte histogram counts.
fn rank_value(hist: &[u64; 256], r: u64) -> f64 {
    let mut seen = 0;
    for (v, n) in hist.iter().enumerate() {
        seen += n;
        if seen > r {
            return v as f64;
        }
    }
    255.0
}

impl StatsAcc {
    /// Statistics over `width` dimensions (images: 3 channels, `image` true).
    pub fn new(width: usize, image: bool) -> Self {
        Self {
            width: if image { 3 } else { width },
            frames: 0,
            values: Vec::new(),
            histogram: image.then(|| Box::new([[0; 256]; 3])),
        }
    }

    /// Adds one frame's values.
    pub fn push(&mut self, v: &[f64]) {
        self.frames += 1;
        self.values.extend_from_slice(&v[..self.width.min(v.len())]);
    }

    /// Adds an interleaved RGB image (bytes; statistics are on [0, 1]).
    pub fn push_rgb(&mut self, rgb: &[u8]) {
        self.frames += 1;
        if let Some(h) = self.histogram.as_mut() {
            for px in rgb.chunks_exact(3) {
                for c in 0..3 {
                    h[c][px[c] as usize] += 1;
                }
            }
        }
    }

    /// Finalises.
    pub fn finish(&self) -> FeatureStats {
        match &self.histogram {
            Some(h) => self.finish_image(h),
            None => self.finish_vector(),
        }
    }

    fn finish_vector(&self) -> FeatureStats {
        let (w, n) = (self.width, self.frames as usize);
        let mut s = FeatureStats {
            min: vec![0.0; w],
            max: vec![0.0; w],
            mean: vec![0.0; w],
            std: vec![0.0; w],
            quantiles: vec![vec![0.0; w]; QUANTILES.len()],
            count: self.frames,
        };
        if n == 0 {
            return s;
        }
        for d in 0..w {
            let mut col: Vec<f64> = (0..n).map(|i| self.values[i * w + d]).collect();
            let mean = col.iter().sum::<f64>() / n as f64;
            let var = col.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
            col.sort_by(f64::total_cmp);
            s.min[d] = col[0];
            s.max[d] = col[n - 1];
            s.mean[d] = mean;
            s.std[d] = var.sqrt();
            for (k, (_, q)) in QUANTILES.iter().enumerate() {
                s.quantiles[k][d] = quantile_sorted(&col, *q);
            }
        }
        s
    }

    fn finish_image(&self, h: &[[u64; 256]; 3]) -> FeatureStats {
        let mut s = FeatureStats {
            min: vec![0.0; 3],
            max: vec![0.0; 3],
            mean: vec![0.0; 3],
            std: vec![0.0; 3],
            quantiles: vec![vec![0.0; 3]; QUANTILES.len()],
            count: self.frames,
        };
        for (c, hist) in h.iter().enumerate() {
            let pixels: u64 = hist.iter().sum();
            if pixels == 0 {
                continue;
            }
            let at = |v: usize| v as f64 / 255.0;
            let (mut sum, mut sumsq) = (0.0, 0.0);
            for (v, n) in hist.iter().enumerate() {
                sum += *n as f64 * at(v);
                sumsq += *n as f64 * at(v) * at(v);
            }
            let mean = sum / pixels as f64;
            s.mean[c] = mean;
            s.std[c] = (sumsq / pixels as f64 - mean * mean).max(0.0).sqrt();
            s.min[c] = at(hist.iter().position(|n| *n > 0).unwrap_or(0));
            s.max[c] = at(hist.iter().rposition(|n| *n > 0).unwrap_or(0));
            for (k, (_, q)) in QUANTILES.iter().enumerate() {
                let pos = q * (pixels - 1) as f64;
                let lo = pos.floor() as u64;
                let (a, b) = (
                    rank_value(hist, lo),
                    rank_value(hist, (lo + 1).min(pixels - 1)),
                );
                s.quantiles[k][c] = (a + (pos - lo as f64) * (b - a)) / 255.0;
            }
        }
        s
    }

    /// Whether this is an image feature (statistics shaped `[3, 1, 1]`).
    pub fn is_image(&self) -> bool {
        self.histogram.is_some()
    }

    /// As LeRobot's JSON: vectors, or `[3, 1, 1]` nests for images; `count` as `[frames]`.
    pub fn to_json(&self) -> serde_json::Value {
        let s = self.finish();
        let image = self.is_image();
        let shape = |v: &[f64]| -> serde_json::Value {
            if image {
                serde_json::json!(v.iter().map(|x| vec![vec![*x]]).collect::<Vec<_>>())
            } else {
                serde_json::json!(v)
            }
        };
        let mut m = serde_json::Map::new();
        m.insert("min".into(), shape(&s.min));
        m.insert("max".into(), shape(&s.max));
        m.insert("mean".into(), shape(&s.mean));
        m.insert("std".into(), shape(&s.std));
        m.insert("count".into(), serde_json::json!([s.count]));
        for ((key, _), q) in QUANTILES.iter().zip(&s.quantiles) {
            m.insert((*key).into(), shape(q));
        }
        serde_json::Value::Object(m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_std_and_quantiles_match_numpy_linear() {
        let mut a = StatsAcc::new(2, false);
        for i in 0..=100 {
            a.push(&[i as f64, 10.0]);
        }
        let s = a.finish();
        assert_eq!(s.mean, vec![50.0, 10.0]);
        assert_eq!(s.std[1], 0.0);
        assert_eq!((s.min[0], s.max[0], s.count), (0.0, 100.0, 101));
        // np.quantile(np.arange(101), [.01, .1, .5, .9, .99]) = [1, 10, 50, 90, 99]
        let q0: Vec<f64> = s.quantiles.iter().map(|q| q[0]).collect();
        assert_eq!(q0, vec![1.0, 10.0, 50.0, 90.0, 99.0]);
    }

    #[test]
    fn image_stats_count_frames_and_quantiles_come_from_the_histogram() {
        let mut a = StatsAcc::new(3, true);
        // Two 2-pixel frames: red channel 0, 51, 102, 255 (over all pixels).
        a.push_rgb(&[0, 10, 20, 51, 10, 20]);
        a.push_rgb(&[102, 10, 20, 255, 10, 20]);
        let s = a.finish();
        assert_eq!(s.count, 2, "frames, not pixels");
        let red: Vec<f64> = [0.0, 51.0, 102.0, 255.0]
            .iter()
            .map(|v| v / 255.0)
            .collect();
        let mean = red.iter().sum::<f64>() / 4.0;
        assert!((s.mean[0] - mean).abs() < 1e-12);
        assert_eq!((s.min[0], s.max[0]), (0.0, 1.0));
        // Median of 4 values: halfway between 51 and 102.
        assert!((s.quantiles[2][0] - 76.5 / 255.0).abs() < 1e-12);
        assert!((s.quantiles[2][1] - 10.0 / 255.0).abs() < 1e-12);
        let j = a.to_json();
        assert_eq!(j["count"], serde_json::json!([2]));
        assert_eq!(j["q50"].as_array().map(Vec::len), Some(3));
    }
}
