//! Damped-least-squares reaching for the scripted controllers of the 7-DoF arm scenes
//! (`drawer_v1`, `swing_peg_v1`, `arm7_door_v1`, `arm7_pickplace_v1`): joint velocities that move a site towards a point while
//! turning the site's x axis towards a world direction. Not a general IK solver: one step of
//! a resolved-rate controller, q̇ = Jᵀ (J Jᵀ + 0.01 I)⁻¹ [5 (x* − x); 2 (a × d)], clipped to
//! the servos' ±1 rad/s.

use super::Data;

/// Joint velocities for `dofs` moving site `site` towards `target` (m) with its x axis
/// turning towards the unit direction `toward`.
pub(crate) fn reach(
    data: &Data,
    site: usize,
    dofs: &[usize],
    target: [f64; 3],
    toward: [f64; 3],
) -> Vec<f64> {
    let m = data.site_xmat()[site];
    // The site's x axis in world coordinates is the first column of its rotation.
    let a = [m[0], m[3], m[6]];
    let r = cross(a, toward);
    resolve(
        data,
        site,
        dofs,
        target,
        [2.0 * r[0], 2.0 * r[1], 2.0 * r[2]],
    )
}

/// As [`reach`], but the site's whole frame turns towards the orthonormal axes `x` and `z`
/// (world coordinates; y = z × x): the rotation error is ½ Σ_i a_i × a*_i over the three
/// axes, so the gripper's roll is held too.
pub(crate) fn reach_frame(
    data: &Data,
    site: usize,
    dofs: &[usize],
    target: [f64; 3],
    x: [f64; 3],
    z: [f64; 3],
) -> Vec<f64> {
    let m = data.site_xmat()[site];
    let y = cross(z, x);
    let mut e = [0.0; 3];
    for (k, want) in [x, y, z].into_iter().enumerate() {
        let have = [m[k], m[3 + k], m[6 + k]];
        let c = cross(have, want);
        for i in 0..3 {
            e[i] += c[i];
        }
    }
    resolve(data, site, dofs, target, [e[0], e[1], e[2]])
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// q̇ = Jᵀ (J Jᵀ + 0.01 I)⁻¹ [5 (x* − x); rot], clipped to ±1 rad/s.
fn resolve(data: &Data, site: usize, dofs: &[usize], target: [f64; 3], rot: [f64; 3]) -> Vec<f64> {
    let nv = data.model().ffi().nv as usize;
    let (jacp, jacr) = data.jac_site(true, true, site);
    let x = data.site_xpos()[site];
    let err = [
        5.0 * (target[0] - x[0]),
        5.0 * (target[1] - x[1]),
        5.0 * (target[2] - x[2]),
        rot[0],
        rot[1],
        rot[2],
    ];
    let row = |r: usize, dof: usize| {
        if r < 3 {
            jacp[r * nv + dof]
        } else {
            jacr[(r - 3) * nv + dof]
        }
    };
    let mut jjt = [[0.0; 6]; 6];
    for (r, jr) in jjt.iter_mut().enumerate() {
        for (c, v) in jr.iter_mut().enumerate() {
            *v = dofs.iter().map(|&q| row(r, q) * row(c, q)).sum::<f64>()
                + if r == c { 0.01 } else { 0.0 };
        }
    }
    let y = solve6(jjt, err);
    dofs.iter()
        .map(|&q| {
            (0..6)
                .map(|r| row(r, q) * y[r])
                .sum::<f64>()
                .clamp(-1.0, 1.0)
        })
        .collect()
}

/// Solves A y = b for a symmetric positive-definite 6×6 A (Gaussian elimination; A is
/// J Jᵀ + 0.01 I, so no pivot is below 0.01).
fn solve6(mut a: [[f64; 6]; 6], mut b: [f64; 6]) -> [f64; 6] {
    for k in 0..6 {
        let pivot = a[k];
        for r in k + 1..6 {
            let f = a[r][k] / pivot[k];
            for (x, p) in a[r][k..].iter_mut().zip(&pivot[k..]) {
                *x -= f * p;
            }
            b[r] -= f * b[k];
        }
    }
    let mut y = [0.0; 6];
    for k in (0..6).rev() {
        let s: f64 = (k + 1..6).map(|c| a[k][c] * y[c]).sum();
        y[k] = (b[k] - s) / a[k][k];
    }
    y
}

#[cfg(test)]
mod tests {
    use super::solve6;

    #[test]
    fn solve6_inverts_a_spd_system() {
        let mut a = [[0.0; 6]; 6];
        for (i, r) in a.iter_mut().enumerate() {
            for (j, v) in r.iter_mut().enumerate() {
                *v = if i == j {
                    2.0 + i as f64
                } else {
                    0.3 / (1.0 + (i + j) as f64)
                };
            }
        }
        let y_true = [1.0, -2.0, 0.5, 3.0, -1.0, 0.25];
        let mut b = [0.0; 6];
        for (i, bi) in b.iter_mut().enumerate() {
            *bi = (0..6).map(|j| a[i][j] * y_true[j]).sum();
        }
        let y = solve6(a, b);
        for (p, q) in y.iter().zip(y_true) {
            assert!((p - q).abs() < 1e-12, "{p} vs {q}");
        }
    }
}
