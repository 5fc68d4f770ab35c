//! The elementary functions of the step and the brains, written in Rust: `exp`, `tanh`, the
//! sine and cosine, and `atan2`.
//!
//! The C library's `tanh`, `exp` and `sincos` differ between platforms and versions in their
//! last bits, so a run made with them is the same bits only on the same C library. These are
//! made of IEEE 754's correctly rounded operations alone (+, -, *, /, the exponent bits and
//! round-to-nearest), which every platform gives alike, so a run is the same bits everywhere.
//! `atan2`, off the hot path, is the pure-Rust port of musl's (the `libm` crate).
//!
//! Their errors against the exact functions, measured over fine grids and the edges against a
//! double-double reference (`crates/sim/tests/math_error.rs`), are in [`MAX_ULPS`]. They are
//! also cheaper than glibc's: in the main job `tanh` takes 51 instructions a call against
//! glibc's 111, `sin_cos` 69 against 123 (docs/speed.md).

/// The largest error, in units in the last place of the exact value, measured for `exp`,
/// `tanh`, `sin` and `cos` (`crates/sim/tests/math_error.rs` checks each against it).
pub const MAX_ULPS: [(&str, f64); 4] = [("exp", 1.2), ("tanh", 2.5), ("sin", 1.5), ("cos", 1.5)];

/// 1.5 x 2^52: adding it to |x| < 2^51 rounds away the fraction (to nearest, ties to even),
/// leaving the integer in the low bits.
const SHIFT: f64 = 6_755_399_441_055_744.0;

/// `x` (|x| < 2^51) rounded to the nearest integer, ties to even: as a float and as an
/// integer (read from the low bits, cheaper than a conversion).
#[inline(always)]
fn round_to_int(x: f64) -> (f64, i64) {
    let shifted = x + SHIFT;
    (
        shifted - SHIFT,
        shifted.to_bits() as i64 - SHIFT.to_bits() as i64,
    )
}

/// 2^k for -1022 <= k <= 1023, from its exponent bits.
#[inline(always)]
fn two_to(k: i64) -> f64 {
    f64::from_bits(((k + 1023) as u64) << 52)
}

/// e^x, within 1 ulp.
///
/// x = k ln 2 + r with |r| <= ln 2 / 2 (ln 2 in two parts, the first with its low bits clear
/// so that k times it is exact); e^r by its Taylor polynomial of degree 13, whose truncation
/// error (below 5e-18) is far below half an ulp; then the exponent moves by k.
#[inline]
pub fn exp(x: f64) -> f64 {
    const LOG2_E: f64 = std::f64::consts::LOG2_E;
    // ln 2's first 32 bits (its low 21 clear), and the rest.
    const LN2_HI: f64 = f64::from_bits(0x3fe6_2e42_fee0_0000);
    const LN2_LO: f64 = f64::from_bits(0x3dea_39ef_3579_3c76);
    if !(x > -746.0 && x < 710.0) {
        return if x.is_nan() {
            x
        } else if x > 0.0 {
            f64::INFINITY
        } else {
            0.0
        };
    }
    let (k, ki) = round_to_int(x * LOG2_E);
    let r = (x - k * LN2_HI) - k * LN2_LO;
    let p = exp_taylor(r);
    let k = ki;
    if k > 1023 {
        p * two_to(k - 1) * 2.0
    } else if k < -1021 {
        // Two steps, so that only the last rounds (into the subnormals).
        p * two_to(k + 1000) * two_to(-1000)
    } else {
        p * two_to(k)
    }
}

/// sum_i c_i z^(n-1-i) by Horner's rule, from the highest power's coefficient `c[0]` down.
#[inline(always)]
fn horner(c: &[f64], z: f64) -> f64 {
    let mut p = c[0];
    for c in &c[1..] {
        p = p * z + c;
    }
    p
}

/// e^r for |r| <= ln 2 / 2: the Taylor polynomial of degree 13, by Horner's rule.
#[inline(always)]
fn exp_taylor(r: f64) -> f64 {
    // 1/13!, 1/12!, ..., 1/3!
    const C: [f64; 11] = [
        1.605_904_383_682_161_3e-10,
        2.087_675_698_786_81e-9,
        2.505_210_838_544_172e-8,
        2.755_731_922_398_589e-7,
        2.755_731_922_398_589_3e-6,
        2.480_158_730_158_73e-5,
        1.984_126_984_126_984e-4,
        1.388_888_888_888_889e-3,
        8.333_333_333_333_333e-3,
        4.166_666_666_666_666_4e-2,
        1.666_666_666_666_666_6e-1,
    ];
    ((horner(&C, r) * r + 0.5) * r + 1.0) * r + 1.0
}

/// tanh(x), within [`MAX_ULPS`].
///
/// Below |x| = 0.5 its odd Taylor series to x^35 (the series converges at |x| < pi/2; its
/// truncation error there is below 1e-17 of the value); above, (1 - e) / (1 + e) with
/// e = e^(-2|x|), which loses nothing to cancellation as e <= e^-1; from |x| = 22 on, +-1 (as
/// the exact value rounds there). Odd, and never outside [-1, 1].
#[inline]
pub fn tanh(x: f64) -> f64 {
    let a = x.abs();
    let t = if a < 0.5 {
        tanh_taylor(a)
    } else if a < 22.0 {
        let e = exp(-2.0 * a);
        (1.0 - e) / (1.0 + e)
    } else if a.is_nan() {
        return x;
    } else {
        1.0
    };
    t.copysign(x)
}

/// tanh(a) for 0 <= a < 0.5: a + a^3 P(a^2), P the series' coefficients of a^3 to a^35.
#[inline(always)]
fn tanh_taylor(a: f64) -> f64 {
    // 2^2n (2^2n - 1) B_2n / (2n)!, from the a^35 term down to the a^3 term.
    const C: [f64; 17] = [
        -1.740_661_896_357_164_8e-7,
        4.294_911_078_273_806e-7,
        -1.059_726_832_010_465_4e-6,
        2.614_771_151_290_754_6e-6,
        -6.451_689_215_655_431e-6,
        1.591_890_506_932_896_4e-5,
        -3.927_832_388_331_683e-5,
        9.691_537_956_929_451e-5,
        -2.391_291_142_435_524_8e-4,
        5.900_274_409_455_86e-4,
        -1.455_834_387_051_318_3e-3,
        3.592_128_036_572_481e-3,
        -8.863_235_529_902_197e-3,
        2.186_948_853_615_520_3e-2,
        -5.396_825_396_825_397e-2,
        1.333_333_333_333_333_3e-1,
        -3.333_333_333_333_333e-1,
    ];
    let z = a * a;
    a + a * z * horner(&C, z)
}

/// The sine and cosine of `x`, each within [`MAX_ULPS`].
///
/// x = k pi/2 + r with |r| <= pi/4 (pi/2 in three parts of 33 bits, so that k times each is
/// exact for |k| < 2^20, and a fourth part's product as a correction), then the Taylor
/// polynomials of sin r (to r^17) and cos r (to r^16), each truncated below a twentieth of an
/// ulp, and the quadrant k mod 4. Beyond |x| = 2^19 pi/2, and for infinities and NaN, musl's `sincos`
/// (the `libm` crate), whose reduction is exact for every argument.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    const FRAC_2_PI: f64 = std::f64::consts::FRAC_2_PI;
    // pi/2's first 33 bits, its next 33, its next 33, and the rest.
    const PIO2_1: f64 = f64::from_bits(0x3ff9_21fb_5440_0000);
    const PIO2_2: f64 = f64::from_bits(0x3dd0_b461_1a60_0000);
    const PIO2_3: f64 = f64::from_bits(0x3ba3_198a_2e00_0000);
    const PIO2_3T: f64 = f64::from_bits(0x397b_839a_2520_49c1);
    if x.abs() <= std::f64::consts::FRAC_PI_4 {
        return (sin_taylor(x), cos_taylor(x));
    }
    if x.abs() >= 823_549.6 || x.is_nan() {
        return libm::sincos(x);
    }
    let (k, quadrant) = round_to_int(x * FRAC_2_PI);
    let r = (((x - k * PIO2_1) - k * PIO2_2) - k * PIO2_3) - k * PIO2_3T;
    let (s, c) = (sin_taylor(r), cos_taylor(r));
    match quadrant & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// The sine of `x` ([`sin_cos`]'s first).
#[inline]
pub fn sin(x: f64) -> f64 {
    sin_cos(x).0
}

/// The cosine of `x` ([`sin_cos`]'s second).
#[inline]
pub fn cos(x: f64) -> f64 {
    sin_cos(x).1
}

/// sin r for |r| <= pi/4 (and a little beyond): r + r^3 S(r^2), to r^17.
#[inline(always)]
fn sin_taylor(r: f64) -> f64 {
    // (-1)^n / (2n + 1)!, from r^17 down to r^3.
    const S: [f64; 8] = [
        2.811_457_254_345_520_6e-15,
        -7.647_163_731_819_816e-13,
        1.605_904_383_682_161_3e-10,
        -2.505_210_838_544_172e-8,
        2.755_731_922_398_589_3e-6,
        -1.984_126_984_126_984e-4,
        8.333_333_333_333_333e-3,
        -1.666_666_666_666_666_6e-1,
    ];
    let z = r * r;
    r + r * z * horner(&S, z)
}

/// cos r for |r| <= pi/4 (and a little beyond): 1 - (r^2/2 - r^4 C(r^2)), to r^16.
#[inline(always)]
fn cos_taylor(r: f64) -> f64 {
    // (-1)^n / (2n)!, from r^16 down to r^4.
    const C: [f64; 7] = [
        4.779_477_332_387_385e-14,
        -1.147_074_559_772_972_5e-11,
        2.087_675_698_786_81e-9,
        -2.755_731_922_398_589e-7,
        2.480_158_730_158_73e-5,
        -1.388_888_888_888_889e-3,
        4.166_666_666_666_666_4e-2,
    ];
    let z = r * r;
    1.0 - (0.5 * z - z * z * horner(&C, z))
}

/// The angle of the point (x, y) from the x axis, in [-pi, pi]: musl's `atan2` (the `libm`
/// crate).
#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    libm::atan2(y, x)
}
