//! A BioTac-like electrode response from MuJoCo's touch pads (Sec. 4.3.1): the BioTac's
//! electrodes sit under a fluid-filled skin, so one contact changes the impedance of
//! several neighbouring electrodes, while a MuJoCo `touch` sensor reports only the normal
//! force inside its own pad. [`ElectrodeSpread`] redistributes each pad's force over the
//! fingertip's electrodes with a Gaussian of the distance between their centres,
//! normalised so that the total force is kept: e = K t with Σᵢ Kᵢⱼ = 1.
//!
//! Not modelled: the fluid pressure channel, temperature, the skin's hysteresis.

use crate::TactileError;
use crate::image::ELECTRODES;

/// The electrode mixing matrix of one fingertip.
#[derive(Debug, Clone, PartialEq)]
pub struct ElectrodeSpread {
    /// K, row-major `ELECTRODES × ELECTRODES`: electrode i's share of pad j's force.
    kernel: Vec<f64>,
}

impl ElectrodeSpread {
    /// The spread of pads centred at `centres` (m, any common frame) over a width
    /// `width_m` (standard deviation of the Gaussian); width 0 is no spread.
    pub fn new(centres: &[[f64; 3]], width_m: f64) -> Result<Self, TactileError> {
        if centres.len() != ELECTRODES {
            return Err(TactileError::Shape(format!(
                "a fingertip has {ELECTRODES} electrodes; got {} centres",
                centres.len()
            )));
        }
        if !(width_m >= 0.0 && width_m.is_finite()) {
            return Err(TactileError::Config(format!(
                "electrode spread width {width_m} m"
            )));
        }
        let n = ELECTRODES;
        let mut kernel = vec![0.0; n * n];
        for j in 0..n {
            let mut col = 0.0;
            for i in 0..n {
                let d2: f64 = (0..3)
                    .map(|a| (centres[i][a] - centres[j][a]).powi(2))
                    .sum();
                let k = if width_m == 0.0 {
                    f64::from(u8::from(i == j))
                } else {
                    (-d2 / (2.0 * width_m * width_m)).exp()
                };
                kernel[i * n + j] = k;
                col += k;
            }
            for i in 0..n {
                kernel[i * n + j] /= col;
            }
        }
        Ok(Self { kernel })
    }

    /// Electrode values of one fingertip's 19 pad forces (N).
    pub fn apply(&self, pads: &[f64]) -> Result<Vec<f64>, TactileError> {
        if pads.len() != ELECTRODES {
            return Err(TactileError::Shape(format!(
                "a fingertip has {ELECTRODES} pads; got {} values",
                pads.len()
            )));
        }
        Ok((0..ELECTRODES)
            .map(|i| {
                let row = &self.kernel[i * ELECTRODES..(i + 1) * ELECTRODES];
                row.iter().zip(pads).map(|(k, t)| k * t).sum()
            })
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn line() -> Vec<[f64; 3]> {
        (0..ELECTRODES)
            .map(|i| [0.004 * i as f64, 0.0, 0.0])
            .collect()
    }

    /// One contact reaches its neighbours, less the farther they are; width 0 is the
    /// identity.
    #[test]
    fn a_contact_spreads_to_its_neighbours_by_distance() {
        let s = ElectrodeSpread::new(&line(), 0.005).expect("spread");
        let mut pads = vec![0.0; ELECTRODES];
        pads[9] = 1.0;
        let e = s.apply(&pads).expect("apply");
        assert!(e[9] > e[8] && e[8] > e[7] && e[7] > e[6] && e[6] > 0.0);
        assert!((e[8] - e[10]).abs() < 1e-12);
        let id = ElectrodeSpread::new(&line(), 0.0).expect("identity");
        assert_eq!(id.apply(&pads).expect("apply"), pads);
        assert!(ElectrodeSpread::new(&line()[..5], 0.005).is_err());
        assert!(ElectrodeSpread::new(&line(), -1.0).is_err());
    }

    proptest! {
        /// The spread keeps the fingertip's total force.
        #[test]
        fn total_force_is_kept(pads in proptest::collection::vec(0.0f64..5.0, ELECTRODES),
                               width in 0.0f64..0.02) {
            let s = ElectrodeSpread::new(&line(), width).expect("spread");
            let e = s.apply(&pads).expect("apply");
            let (a, b): (f64, f64) = (pads.iter().sum(), e.iter().sum());
            prop_assert!((a - b).abs() < 1e-9 * (1.0 + a));
        }
    }
}
