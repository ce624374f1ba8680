//! Upper tail probabilities for the verdict's test ([`super::bootstrap`]): the standard
//! normal, and Student's t — the predictive distribution of one more draw from a normal
//! whose mean and spread are estimated from `B` draws is `mean + sd·√(1 + 1/B)·t(B − 1)`,
//! so with the 10 draws of a verdict the normal tail would understate p by about 2× at
//! the 1 % level. It does not draw anything.

/// Standard normal upper tail, 1 − Φ(z) (Abramowitz–Stegun 7.1.26 on erfc; |error| < 2e-7).
pub fn normal_upper(z: f64) -> f64 {
    let x = z.abs() / std::f64::consts::SQRT_2;
    let t = 1.0 / (1.0 + 0.327_591_1 * x);
    let poly = t
        * (0.254_829_592
            + t * (-0.284_496_736
                + t * (1.421_413_741 + t * (-1.453_152_027 + t * 1.061_405_429))));
    let erfc = poly * (-x * x).exp();
    if z >= 0.0 {
        0.5 * erfc
    } else {
        1.0 - 0.5 * erfc
    }
}

/// Student's t upper tail with `nu` degrees of freedom, P(T > t) = ½ I_{ν/(ν+t²)}(ν/2, ½)
/// for t ≥ 0.
pub fn student_upper(t: f64, nu: f64) -> f64 {
    if !t.is_finite() {
        return if t > 0.0 { 0.0 } else { 1.0 };
    }
    let tail = 0.5 * incomplete_beta(nu / (nu + t * t), 0.5 * nu, 0.5);
    if t >= 0.0 { tail } else { 1.0 - tail }
}

/// ln Γ(x) for x > 0 (Lanczos, g = 7, 9 terms; relative error < 1e-13).
fn ln_gamma(x: f64) -> f64 {
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        let pi = std::f64::consts::PI;
        return (pi / (pi * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let t = x + 7.5;
    let s = C[1..]
        .iter()
        .enumerate()
        .fold(C[0], |s, (i, c)| s + c / (x + i as f64 + 1.0));
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + s.ln()
}

/// The regularised incomplete beta function I_x(a, b), by its continued fraction
/// (modified Lentz), on the side where it converges fast.
fn incomplete_beta(x: f64, a: f64, b: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let front =
        (ln_gamma(a + b) - ln_gamma(a) - ln_gamma(b) + a * x.ln() + b * (1.0 - x).ln()).exp();
    if x < (a + 1.0) / (a + b + 2.0) {
        front * fraction(x, a, b) / a
    } else {
        1.0 - front * fraction(1.0 - x, b, a) / b
    }
}

fn fraction(x: f64, a: f64, b: f64) -> f64 {
    const TINY: f64 = 1e-300;
    let mut c = 1.0;
    let mut d = (1.0 - (a + b) * x / (a + 1.0)).recip();
    if !d.is_finite() {
        d = 1.0 / TINY;
    }
    let mut h = d;
    for m in 1..300 {
        let m = m as f64;
        for num in [
            m * (b - m) * x / ((a + 2.0 * m - 1.0) * (a + 2.0 * m)),
            -(a + m) * (a + b + m) * x / ((a + 2.0 * m) * (a + 2.0 * m + 1.0)),
        ] {
            d = 1.0 + num * d;
            d = if d.abs() < TINY { 1.0 / TINY } else { 1.0 / d };
            c = 1.0 + num / c;
            if c.abs() < TINY {
                c = TINY;
            }
            h *= d * c;
        }
        if (d * c - 1.0).abs() < 1e-15 {
            break;
        }
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tails_match_tabulated_values() {
        for (z, p) in [
            (0.0, 0.5),
            (1.0, 0.158_655_3),
            (2.326_35, 0.01),
            (-1.0, 0.841_344_7),
        ] {
            assert!(
                (normal_upper(z) - p).abs() < 1e-6,
                "z {z}: {}",
                normal_upper(z)
            );
        }
        // Student's t quantiles (one-sided): t(9) 0.99 = 2.821, t(3) 0.99 = 4.541,
        // t(1) 0.95 = 6.314 (Cauchy: ½ − atan(t)/π), t(30) 0.975 = 2.042.
        for (t, nu, p) in [
            (2.821_4, 9.0, 0.01),
            (4.540_7, 3.0, 0.01),
            (6.313_8, 1.0, 0.05),
            (2.042_3, 30.0, 0.025),
            (0.0, 5.0, 0.5),
            (-2.821_4, 9.0, 0.99),
        ] {
            let got = student_upper(t, nu);
            assert!((got - p).abs() < 2e-5, "t {t}, ν {nu}: {got}");
        }
        // Many degrees of freedom approach the normal.
        assert!((student_upper(2.0, 1e6) - normal_upper(2.0)).abs() < 1e-5);
    }
}
