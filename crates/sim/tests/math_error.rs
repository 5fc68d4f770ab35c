//! The portable functions of `ares_sim::math` against the exact ones: a double-double
//! reference (about 106 bits) over fine grids of each function's domain and its edges, in ulps
//! of the exact value; each stays within its stated `MAX_ULPS`.

use ares_sim::math;

/// A double-double number hi + lo, |lo| <= ulp(hi) / 2.
#[derive(Clone, Copy, Debug)]
struct Dd(f64, f64);

fn two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    let v = s - a;
    Dd(s, (a - (s - v)) + (b - v))
}

impl Dd {
    fn from(x: f64) -> Self {
        Dd(x, 0.0)
    }
    fn add(self, o: Dd) -> Dd {
        let s = two_sum(self.0, o.0);
        let t = two_sum(self.1, o.1);
        let s = two_sum(s.0, s.1 + t.0);
        two_sum(s.0, s.1 + t.1)
    }
    fn neg(self) -> Dd {
        Dd(-self.0, -self.1)
    }
    fn mul(self, o: Dd) -> Dd {
        let p = self.0 * o.0;
        let e = self.0.mul_add(o.0, -p);
        two_sum(p, e + (self.0 * o.1 + self.1 * o.0))
    }
    fn div(self, o: Dd) -> Dd {
        let q1 = self.0 / o.0;
        let r = self.add(o.mul(Dd::from(q1)).neg());
        let q2 = r.0 / o.0;
        let r = r.add(o.mul(Dd::from(q2)).neg());
        let q3 = r.0 / o.0;
        two_sum(q1, q2).add(Dd::from(q3))
    }
    /// Times a power of two (exact).
    fn scale(self, k: f64) -> Dd {
        Dd(self.0 * k, self.1 * k)
    }
}

/// ln 2 in double-double, and pi/2 to a third part (for arguments next to its multiples).
const LN2: Dd = Dd(std::f64::consts::LN_2, 2.319_046_813_846_299_6e-17);
const PIO2: Dd = Dd(std::f64::consts::FRAC_PI_2, 6.123_233_995_736_766e-17);
const PIO2_THIRD: f64 = -1.497_384_904_859_169_8e-33;

/// sum_{n >= from} r^n / n!, to 40 terms, for |r| <= 1.
fn exp_series(r: Dd, from: u32) -> Dd {
    let mut term = Dd::from(1.0);
    for n in 1..=from {
        term = term.mul(r).div(Dd::from(n as f64));
    }
    let mut sum = Dd::from(0.0);
    for n in from..from + 40 {
        sum = sum.add(term);
        term = term.mul(r).div(Dd::from((n + 1) as f64));
    }
    sum
}

/// e^x in double-double: x = k ln 2 + r, e^r by its series.
fn exp_dd(x: f64) -> Dd {
    let k = (x / std::f64::consts::LN_2).round();
    let r = Dd::from(x).add(LN2.mul(Dd::from(-k)));
    // 2^k in two factors, so that neither overflows nor underflows alone.
    let half = (k / 2.0).trunc();
    exp_series(r, 0)
        .scale(2f64.powi(half as i32))
        .scale(2f64.powi((k - half) as i32))
}

/// tanh(x) in double-double: e/(e + 2) with e = expm1(2x), by the series near 0.
fn tanh_dd(x: f64) -> Dd {
    let y = 2.0 * x;
    let em = if y.abs() < 1.0 {
        exp_series(Dd::from(y), 1)
    } else {
        exp_dd(y).add(Dd::from(-1.0))
    };
    em.div(em.add(Dd::from(2.0)))
}

/// sin and cos of x in double-double, reduced by pi/2 (fine for |x| < 1e4).
fn sin_cos_dd(x: f64) -> (Dd, Dd) {
    let k = (x / std::f64::consts::FRAC_PI_2).round();
    // Each part's product exact, so that nothing rounds before the cancellation.
    let exact = |a: f64| {
        let p = -k * a;
        Dd(p, (-k).mul_add(a, -p))
    };
    let r = Dd::from(x)
        .add(exact(PIO2.0))
        .add(exact(PIO2.1))
        .add(Dd::from(-k * PIO2_THIRD));
    let z = r.mul(r);
    let (mut s, mut c) = (Dd::from(0.0), Dd::from(0.0));
    let (mut ts, mut tc) = (r, Dd::from(1.0));
    for n in 0..30 {
        s = s.add(ts);
        c = c.add(tc);
        let (a, b) = ((2 * n + 2) as f64, (2 * n + 3) as f64);
        ts = ts.mul(z).div(Dd::from(-a * b));
        tc = tc.mul(z).div(Dd::from(-(a - 1.0) * a));
    }
    match (k as i64).rem_euclid(4) {
        0 => (s, c),
        1 => (c, s.neg()),
        2 => (s.neg(), c.neg()),
        _ => (c.neg(), s),
    }
}

/// The error of `got` against `exact` (hi + lo), in ulps of the exact value (in the
/// subnormals, of their spacing).
fn ulps(got: f64, exact: Dd) -> f64 {
    let Dd(exact, lo) = exact;
    if got == exact && lo == 0.0 {
        return 0.0;
    }
    let ulp = if exact.abs() < f64::MIN_POSITIVE {
        f64::from_bits(1)
    } else {
        let bits = exact.abs().to_bits();
        f64::from_bits(bits + 1) - f64::from_bits(bits)
    };
    ((got - exact) - lo).abs() / ulp
}

fn stated(name: &str) -> f64 {
    math::MAX_ULPS.iter().find(|(n, _)| *n == name).unwrap().1
}

/// `n + 1` evenly spaced points of [a, b], and the values next to a and b.
fn grid(a: f64, b: f64, n: usize) -> impl Iterator<Item = f64> {
    let edges = [a, b, a.next_up(), b.next_down()];
    (0..=n)
        .map(move |i| a + (b - a) * i as f64 / n as f64)
        .chain(edges)
}

/// Small magnitudes, both signs: 2^-1074 up to 1, 40 points per octave.
fn small() -> impl Iterator<Item = f64> {
    (0..=1074 * 40).flat_map(|i| {
        let x = 2f64.powf(-(i as f64) / 40.0);
        [x, -x]
    })
}

fn worst(name: &str, xs: impl Iterator<Item = f64>, f: impl Fn(f64) -> (f64, Dd)) -> f64 {
    let mut worst = (0.0, 0.0);
    for x in xs {
        let (got, exact) = f(x);
        let e = ulps(got, exact);
        if e > worst.0 {
            worst = (e, x);
        }
    }
    println!("{name}: {:.3} ulps at x = {:e}", worst.0, worst.1);
    assert!(
        worst.0 <= stated(name),
        "{name}: {} ulps at {}",
        worst.0,
        worst.1
    );
    worst.0
}

#[test]
fn exp_is_within_its_stated_error() {
    let e = worst("exp", grid(-745.0, 709.7, 300_000).chain(small()), |x| {
        (math::exp(x), exp_dd(x))
    });
    assert!(e > 0.0, "a reference that always agrees tests nothing");
    assert_eq!(math::exp(0.0), 1.0);
    assert_eq!(math::exp(710.0), f64::INFINITY);
    assert_eq!(math::exp(-746.0), 0.0);
    assert_eq!(math::exp(f64::NEG_INFINITY), 0.0);
    assert!(math::exp(f64::NAN).is_nan());
}

#[test]
fn tanh_is_within_its_stated_error_odd_bounded_and_monotone() {
    let xs = grid(-23.0, 23.0, 460_000)
        .chain(grid(0.49, 0.51, 20_000))
        .chain(small());
    worst("tanh", xs, |x| (math::tanh(x), tanh_dd(x)));
    let mut last = -1.0;
    for i in 0..=460_000 {
        let x = -23.0 + 46.0 * i as f64 / 460_000.0;
        let t = math::tanh(x);
        assert!((-1.0..=1.0).contains(&t) && t >= last, "tanh({x}) = {t}");
        assert_eq!(math::tanh(-x), -t);
        last = t;
    }
    assert_eq!(math::tanh(1e300), 1.0);
    assert_eq!(math::tanh(f64::NEG_INFINITY), -1.0);
    assert!(math::tanh(f64::NAN).is_nan());
    assert_eq!(math::tanh(-0.0).to_bits(), (-0.0f64).to_bits());
}

#[test]
fn sine_and_cosine_are_within_their_stated_error() {
    let tau = std::f64::consts::TAU;
    // The headings of the step, angles of several turns, and points next to multiples of
    // pi/2, where the reduction cancels most.
    let near_axes = (-64..=64).flat_map(|k| {
        let x = k as f64 * std::f64::consts::FRAC_PI_2;
        [x, x.next_up(), x.next_down(), x + 1e-9, x - 1e-9]
    });
    let xs = || {
        grid(-tau, tau, 400_000)
            .chain(grid(-100.0, 100.0, 200_000))
            .chain(near_axes.clone())
            .chain(small().step_by(7))
    };
    worst("sin", xs(), |x| (math::sin(x), sin_cos_dd(x).0));
    worst("cos", xs(), |x| (math::cos(x), sin_cos_dd(x).1));
    // Beyond the reduction's range, musl's.
    for x in [1e6, -3e7, 1e300, f64::MAX] {
        assert_eq!(math::sin_cos(x), libm::sincos(x));
    }
    assert!(math::sin(f64::INFINITY).is_nan() && math::cos(f64::NAN).is_nan());
}
