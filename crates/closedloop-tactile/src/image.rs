//! The tactile image of one BioTac-like fingertip (thesis Sec. 4.3.1, Fig. 4.2): its 19
//! electrode values laid out on a 5 × 5 grid following their arrangement on the sensor,
//! with two virtual electrodes V1 = avg(E17, E18, E12, E2, E13, E3) and
//! V2 = avg(E17, E18, E15, E5, E13, E3) filling gaps, and the four reference electrodes
//! (X in Fig. 4.2, against which the others are measured) as zeros.
//!
//! The grid is ours: the thesis shows the arrangement only as a drawing. It keeps the
//! sensor's topology — the tip electrodes E7–E10 on the first row, the two flanks
//! E1–E6 and E11–E16 as the outer columns, the pad centre E17–E19 down the middle — so
//! that neighbouring cells are neighbouring electrodes, which is what the spatial patches
//! of ST-HMP rely on.
//!
//! Not here: the electrodes themselves (the simulated fingertip in `closedloop-sim`).

use crate::TactileError;

/// Electrodes per fingertip.
pub const ELECTRODES: usize = 19;
/// Side of the square tactile image.
pub const SIDE: usize = 5;

/// What fills one cell of the image.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Cell {
    /// Electrode E(n + 1).
    E(usize),
    /// Virtual electrode V1.
    V1,
    /// Virtual electrode V2.
    V2,
    /// A reference electrode: always zero.
    X,
}

use Cell::{E, V1, V2, X};

/// Row-major 5 × 5 layout; `E(n)` is electrode E(n + 1).
const LAYOUT: [[Cell; SIDE]; SIDE] = [
    [E(6), E(7), X, E(8), E(9)],
    [E(0), E(1), E(16), E(11), E(10)],
    [E(2), V1, E(17), V2, E(12)],
    [E(3), E(4), E(18), E(14), E(13)],
    [X, E(5), X, E(15), X],
];

/// Electrode numbers (1-based, as in the thesis) averaged into V1 and V2.
const V1_FROM: [usize; 6] = [17, 18, 12, 2, 13, 3];
const V2_FROM: [usize; 6] = [17, 18, 15, 5, 13, 3];

/// The 5 × 5 image (row-major, 25 values) of one fingertip's 19 electrode values.
pub fn tactile_image(electrodes: &[f64]) -> Result<[f64; SIDE * SIDE], TactileError> {
    if electrodes.len() != ELECTRODES {
        return Err(TactileError::Shape(format!(
            "a fingertip has {ELECTRODES} electrodes; got {} values",
            electrodes.len()
        )));
    }
    let avg = |from: &[usize; 6]| from.iter().map(|&n| electrodes[n - 1]).sum::<f64>() / 6.0;
    let (v1, v2) = (avg(&V1_FROM), avg(&V2_FROM));
    let mut out = [0.0; SIDE * SIDE];
    for (r, row) in LAYOUT.iter().enumerate() {
        for (c, cell) in row.iter().enumerate() {
            out[r * SIDE + c] = match *cell {
                E(n) => electrodes[n],
                V1 => v1,
                V2 => v2,
                X => 0.0,
            };
        }
    }
    Ok(out)
}

/// Every `p × p` patch of a row-major `SIDE × SIDE` image at stride 1, row-major over
/// patch positions; each patch is row-major. Returns the patches and the number of patch
/// positions per side.
pub fn patches(image: &[f64], p: usize) -> Result<(Vec<Vec<f64>>, usize), TactileError> {
    if image.len() != SIDE * SIDE {
        return Err(TactileError::Shape(format!(
            "a tactile image has {} values; got {}",
            SIDE * SIDE,
            image.len()
        )));
    }
    if p == 0 || p > SIDE {
        return Err(TactileError::Config(format!(
            "patch size {p} does not fit a {SIDE} × {SIDE} tactile image"
        )));
    }
    let positions = SIDE - p + 1;
    let mut out = Vec::with_capacity(positions * positions);
    for r0 in 0..positions {
        for c0 in 0..positions {
            let mut patch = Vec::with_capacity(p * p);
            for r in r0..r0 + p {
                patch.extend_from_slice(&image[r * SIDE + c0..r * SIDE + c0 + p]);
            }
            out.push(patch);
        }
    }
    Ok((out, positions))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_electrode_appears_once_and_the_virtual_ones_average_their_neighbours() {
        let electrodes: Vec<f64> = (1..=19).map(|n| n as f64).collect();
        let img = tactile_image(&electrodes).expect("19 values");
        for n in 1..=19 {
            let count = img.iter().filter(|&&v| v == n as f64).count();
            assert_eq!(count, 1, "E{n}");
        }
        assert_eq!(img.iter().filter(|&&v| v == 0.0).count(), 4, "references");
        let v1 = (17.0 + 18.0 + 12.0 + 2.0 + 13.0 + 3.0) / 6.0;
        let v2 = (17.0 + 18.0 + 15.0 + 5.0 + 13.0 + 3.0) / 6.0;
        assert!(img.contains(&v1) && img.contains(&v2));
    }

    #[test]
    fn patches_tile_the_image() {
        let img: Vec<f64> = (0..25).map(|v| v as f64).collect();
        let (p, n) = patches(&img, 3).expect("3x3");
        assert_eq!((p.len(), n), (9, 3));
        assert_eq!(p[0], vec![0.0, 1.0, 2.0, 5.0, 6.0, 7.0, 10.0, 11.0, 12.0]);
        assert_eq!(p[8][8], 24.0);
        assert!(patches(&img, 6).is_err());
        assert!(tactile_image(&[0.0; 18]).is_err());
    }
}
