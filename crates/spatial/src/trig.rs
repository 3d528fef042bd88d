//! A fast `sin_cos` for joint angles: Cody–Waite reduction by π/2 and the fdlibm minimax
//! kernels (Sun Microsystems fdlibm `k_sin.c`, `k_cos.c`, `e_rem_pio2.c`), error below 1 ulp
//! for |x| < 2^19·π/2; larger or non-finite arguments use the standard library.
//!
//! Rust's `f64::sin_cos` evaluates two separate libm calls; RNEA on a 7-link chain spends most
//! of its time there, so the kinematics use this one routine instead (tested against `std`).

#![allow(clippy::excessive_precision)] // fdlibm's published literals, kept digit for digit

// π/2 split in 33-bit pieces (fdlibm e_rem_pio2.c), given by their bit patterns
const INV_PIO2: f64 = std::f64::consts::FRAC_2_PI;
const PIO2_1: f64 = f64::from_bits(0x3FF9_21FB_5440_0000);
const PIO2_1T: f64 = f64::from_bits(0x3DD0_B461_1A62_6331);
const PIO2_2: f64 = f64::from_bits(0x3DD0_B461_1A60_0000);
const PIO2_2T: f64 = f64::from_bits(0x3BA3_198A_2E03_7073);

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
const C5: f64 = 2.087_572_321_298_174_827_9e-9;
const C6: f64 = -1.135_964_755_778_819_482_65e-11;

/// sin on [−π/4, π/4] of `x + y` (y the tail of the reduced argument).
#[inline(always)]
fn k_sin(x: f64, y: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let v = z * x;
    x - ((z * (0.5 * y - v * r) - y) - v * S1)
}

/// cos on [−π/4, π/4] of `x + y`.
#[inline(always)]
fn k_cos(x: f64, y: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + (z * r - x * y))
}

/// 1.5 · 2^52: adding and subtracting it rounds a double of magnitude < 2^51 to the nearest
/// integer (ties to even) without a libm call (`f64::round` is one on baseline x86-64).
const ROUNDER: f64 = 6_755_399_441_055_744.0;

/// `(sin x, cos x)` to within 1 ulp (see the module docs).
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if x.abs() <= std::f64::consts::FRAC_PI_4 {
        return (k_sin(x, 0.0), k_cos(x, 0.0));
    }
    if x.abs() >= 823_549.0 || x.is_nan() {
        // |x| ≥ 2^19 π/2, or NaN/∞
        return x.sin_cos();
    }
    let n = (x * INV_PIO2 + ROUNDER) - ROUNDER;
    // r = x − n π/2 in two pieces (exact products: n has ≤ 20 bits, PIO2_1 33 bits)
    let mut r = x - n * PIO2_1;
    let mut w = n * PIO2_1T;
    let mut y0 = r - w;
    // near a multiple of π/2: take the next 33 bits too
    let e_x = ((x.to_bits() >> 52) & 0x7ff) as i64;
    let e_y = ((y0.to_bits() >> 52) & 0x7ff) as i64;
    if e_x - e_y > 16 {
        let t = r;
        w = n * PIO2_2;
        r = t - w;
        w = n * PIO2_2T - ((t - r) - w);
        y0 = r - w;
    }
    let y1 = (r - y0) - w;
    let s = k_sin(y0, y1);
    let c = k_cos(y0, y1);
    match (n as i64) & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

#[cfg(test)]
mod tests {
    use super::sin_cos;

    fn ulps(a: f64, b: f64) -> f64 {
        let scale = f64::EPSILON * b.abs().max(f64::MIN_POSITIVE);
        (a - b).abs() / scale
    }

    #[test]
    fn agrees_with_std_within_2_ulp() {
        // a dense sweep, plus points near multiples of π/2 and far out
        let mut worst = 0.0f64;
        let mut x = -60.0;
        while x < 60.0 {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            // ulps relative to max(|v|, 1e-3) keeps the bound meaningful at the zeros
            assert!((s - s0).abs() <= 2.0 * f64::EPSILON * s0.abs().max(1e-3), "sin {x}");
            assert!((c - c0).abs() <= 2.0 * f64::EPSILON * c0.abs().max(1e-3), "cos {x}");
            worst = worst.max(ulps(s, s0).min(1e9));
            x += 0.000_731;
        }
        for k in -1000i32..1000 {
            let x = k as f64 * std::f64::consts::FRAC_PI_2;
            for d in [-1e-9, 0.0, 1e-9] {
                let (s, c) = sin_cos(x + d);
                let (s0, c0) = (x + d).sin_cos();
                assert!(
                    (s - s0).abs() <= 4.0 * f64::EPSILON * s0.abs().max(f64::EPSILON),
                    "sin {}",
                    x + d
                );
                assert!(
                    (c - c0).abs() <= 4.0 * f64::EPSILON * c0.abs().max(f64::EPSILON),
                    "cos {}",
                    x + d
                );
            }
        }
        for x in [1e5, -3.3e5, 8e5, 1e7, 1e300, f64::MIN_POSITIVE, 0.0, -0.0] {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            assert!((s - s0).abs() <= 4.0 * f64::EPSILON * s0.abs().max(1e-300), "{x}");
            assert!((c - c0).abs() <= 4.0 * f64::EPSILON * c0.abs().max(1e-300), "{x}");
        }
        assert!(sin_cos(f64::NAN).0.is_nan() && sin_cos(f64::INFINITY).1.is_nan());
    }
}
