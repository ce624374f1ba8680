//! Per-dimension standardisation of the visuomotor head's inputs and targets, fixed at the
//! first fit (as the reference GPS code fixes its observation scale and bias): the robot
//! state mixes radians, rad/s, metres of finger travel and world positions, and the targets
//! mix small arm torque commands with a ±1 gripper command that would otherwise dominate
//! the squared error.

use serde::{Deserialize, Serialize};

/// x' = (x − shift) / scale per dimension.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Standardiser {
    /// Per-dimension mean.
    pub shift: Vec<f64>,
    /// Per-dimension standard deviation (floored).
    pub scale: Vec<f64>,
}

impl Standardiser {
    /// Mean and standard deviation of `rows`, each deviation at least `floor`.
    pub fn fit(rows: &[Vec<f64>], floor: f64) -> Self {
        let d = rows.first().map_or(0, Vec::len);
        let n = rows.len().max(1) as f64;
        let shift: Vec<f64> = (0..d)
            .map(|j| rows.iter().map(|r| r[j]).sum::<f64>() / n)
            .collect();
        let scale = (0..d)
            .map(|j| {
                let v = rows.iter().map(|r| (r[j] - shift[j]).powi(2)).sum::<f64>() / n;
                v.sqrt().max(floor)
            })
            .collect();
        Self { shift, scale }
    }

    /// Standardised `row`.
    pub fn apply(&self, row: &[f64]) -> Vec<f64> {
        row.iter()
            .zip(self.shift.iter().zip(&self.scale))
            .map(|(v, (m, s))| (v - m) / s)
            .collect()
    }

    /// The original-unit value of a standardised `row`.
    pub fn invert(&self, row: &[f64]) -> Vec<f64> {
        row.iter()
            .zip(self.shift.iter().zip(&self.scale))
            .map(|(v, (m, s))| v * s + m)
            .collect()
    }
}

/// The head's scalings: current points, first-frame points, robot state; targets.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HeadScaling {
    /// Inputs, in the net's order.
    pub inputs: [Standardiser; 3],
    /// Targets (actions).
    pub targets: Standardiser,
}

impl HeadScaling {
    /// Fitted on a first batch of inputs and targets.
    pub fn fit(inputs: &[Vec<Vec<f64>>; 3], targets: &[Vec<f64>]) -> Self {
        Self {
            inputs: [
                Standardiser::fit(&inputs[0], 1e-2),
                Standardiser::fit(&inputs[1], 1e-2),
                Standardiser::fit(&inputs[2], 1e-2),
            ],
            targets: Standardiser::fit(targets, 1e-3),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn standardises_and_inverts() {
        let rows = vec![vec![1.0, 10.0, 5.0], vec![3.0, 30.0, 5.0]];
        let s = Standardiser::fit(&rows, 1e-3);
        assert_eq!(s.apply(&rows[0]), vec![-1.0, -1.0, 0.0]);
        assert_eq!(s.scale[2], 1e-3, "constant dimension floored");
        let back = s.invert(&s.apply(&[2.5, -4.0, 7.0]));
        for (a, b) in back.iter().zip([2.5, -4.0, 7.0]) {
            assert!((a - b).abs() < 1e-12);
        }
    }
}
