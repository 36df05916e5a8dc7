//! `sin` and `cos` of the joints' half angles, several at once.
//!
//! The placements pass needs `sin(q/2)` and `cos(q/2)` of every revolute joint. The libm
//! `sincos` is an opaque call per joint (range checks, a branchy reduction); here the same
//! algorithm — Cody–Waite reduction by π/2 with fdlibm's constants, then fdlibm's
//! `__kernel_sin` / `__kernel_cos` polynomials on `[−π/4, π/4]`, the reduction's tail carried
//! into them — is written branch-free over a small array, so the compiler runs the lanes in
//! SIMD registers. Accuracy is that of fdlibm's medium range (within 1 ulp) for
//! `|x| < LIMIT`; larger or non-finite arguments take `f64::sin_cos`.

// The constants are fdlibm's, with its published digits (each rounds to the double it uses).
#![allow(clippy::excessive_precision)]

/// Arguments at or above this magnitude (or NaN) go to `f64::sin_cos` (the two-part
/// reduction is exact while `|x · 2/π| < 2^20`).
const LIMIT: f64 = 1.0e5;

const INV_PIO2: f64 = std::f64::consts::FRAC_2_PI;
/// The first 33 bits of π/2 (so `k · PIO2_1` is exact for `|k| < 2^20`).
const PIO2_1: f64 = 1.570_796_326_734_125_614_17;
/// `π/2 − PIO2_1`.
const PIO2_1T: f64 = 6.077_100_506_506_192_249_32e-11;
/// `1.5 · 2^52`: adding it rounds to an integer (ties to even), read from the low bits.
const ROUND: f64 = 6_755_399_441_055_744.0;

const S1: f64 = -1.666_666_666_666_663_243_48e-1;
const S2: f64 = 8.333_333_333_322_489_461_24e-3;
const S3: f64 = -1.984_126_982_985_794_931_34e-4;
const S4: f64 = 2.755_731_370_707_006_767_89e-6;
const S5: f64 = -2.505_076_025_340_686_341_95e-8;
const S6: f64 = 1.589_690_995_211_550_102_21e-10;

const C1: f64 = 4.166_666_666_666_660_190_37e-2;
const C2: f64 = -1.388_888_888_887_410_957_49e-3;
const C3: f64 = 2.480_158_728_947_672_941_78e-5;
const C4: f64 = -2.755_731_435_139_066_330_35e-7;
const C5: f64 = 2.087_572_321_298_174_827_90e-9;
const C6: f64 = -1.135_964_755_778_819_482_65e-11;

/// How many arguments [`sin_cos_lanes`] takes at once.
pub(crate) const LANES: usize = 8;

/// `(sin x, cos x)` of one argument in the reduced range, branch-free (the caller handles
/// `|x| ≥ LIMIT`).
#[inline(always)]
fn reduced(x: f64) -> (f64, f64) {
    // k = round(x · 2/π) and its low bits (the quadrant)
    let kr = x * INV_PIO2 + ROUND;
    let quadrant = kr.to_bits();
    let k = kr - ROUND;
    // y + yy = x − k π/2 (fdlibm's __rem_pio2 medium case, first iteration)
    let r = x - k * PIO2_1;
    let w = k * PIO2_1T;
    let y = r - w;
    let yy = (r - y) - w;
    // __kernel_sin(y, yy, 1)
    let z = y * y;
    let v = z * y;
    let p = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
    let s = y - ((z * (0.5 * yy - v * p) - yy) - v * S1);
    // __kernel_cos(y, yy)
    let zz = z * z;
    let q = z * (C1 + z * (C2 + z * C3)) + zz * zz * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let one_hz = 1.0 - hz;
    let c = one_hz + (((1.0 - one_hz) - hz) + (z * q - y * yy));
    // quadrant: (s, c), (c, −s), (−s, −c), (−c, s)
    let swap = quadrant & 1 == 1;
    let (a, b) = if swap { (c, s) } else { (s, c) };
    let sin_sign = (quadrant & 2) << 62;
    let cos_sign = (quadrant.wrapping_add(1) & 2) << 62;
    (
        f64::from_bits(a.to_bits() ^ sin_sign),
        f64::from_bits(b.to_bits() ^ cos_sign),
    )
}

/// `sin` and `cos` of every entry of `x`, into `s` and `c`.
#[inline]
pub(crate) fn sin_cos_lanes(x: &[f64; LANES], s: &mut [f64; LANES], c: &mut [f64; LANES]) {
    for i in 0..LANES {
        let (si, ci) = reduced(x[i]);
        s[i] = si;
        c[i] = ci;
    }
    for i in 0..LANES {
        // (NaN, ±∞ and the large ones)
        if x[i].is_nan() || x[i].abs() >= LIMIT {
            (s[i], c[i]) = x[i].sin_cos();
        }
    }
}

/// `(sin x, cos x)` of one argument, same algorithm as [`sin_cos_lanes`].
#[cfg(test)]
fn sin_cos(x: f64) -> (f64, f64) {
    if x.abs() < LIMIT {
        reduced(x)
    } else {
        x.sin_cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance in units in the last place of the larger magnitude (absolute near 0).
    fn ulps(a: f64, b: f64) -> f64 {
        let scale = a.abs().max(b.abs()).max(f64::MIN_POSITIVE);
        let ulp = f64::EPSILON * scale.max(1e-300);
        (a - b).abs() / ulp
    }

    #[test]
    fn agrees_with_std_within_two_ulps() {
        // a dense sweep over joint-like angles, the quadrant boundaries, tiny and large values
        let mut xs: Vec<f64> = (-20_000..=20_000).map(|i| i as f64 * 1.7e-4).collect();
        for k in -40..=40 {
            let b = k as f64 * std::f64::consts::FRAC_PI_2;
            for d in [-1e-9, -1e-15, 0.0, 1e-15, 1e-9] {
                xs.push(b + d);
            }
        }
        xs.extend([
            1e-300, -1e-300, 5e-324, 0.0, -0.0, 1e-8, 3.0e4, -7.7e4, 99_999.9,
        ]);
        for &x in &xs {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            // absolute error within 2 ulps of 1 for results near zero, relative otherwise
            let es = ulps(s, s0).min((s - s0).abs() / f64::EPSILON);
            let ec = ulps(c, c0).min((c - c0).abs() / f64::EPSILON);
            assert!(
                es <= 2.0 && ec <= 2.0,
                "x = {x:e}: ({s:e}, {c:e}) vs ({s0:e}, {c0:e})"
            );
        }
    }

    #[test]
    fn signs_of_zero_and_exact_points() {
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        let (s, c) = sin_cos(-0.0);
        assert!(s == 0.0 && s.is_sign_negative() && c == 1.0);
    }

    #[test]
    fn large_and_non_finite_take_std() {
        let x = [
            1e5,
            -1e5,
            1e300,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            0.5,
            -3.0,
        ];
        let (mut s, mut c) = ([0.0; LANES], [0.0; LANES]);
        sin_cos_lanes(&x, &mut s, &mut c);
        for i in 0..LANES {
            let (s0, c0) = x[i].sin_cos();
            if s0.is_nan() {
                assert!(s[i].is_nan() && c[i].is_nan(), "x = {}", x[i]);
            } else if x[i].abs() >= LIMIT {
                assert_eq!((s[i], c[i]), (s0, c0), "x = {}", x[i]);
            } else {
                assert!((s[i] - s0).abs() < 1e-15 && (c[i] - c0).abs() < 1e-15);
            }
        }
    }
}
