//! The box constraint: unbounded genotypes mapped into the gene bounds by pycma's periodic
//! linear-quadratic transformation (`BoxConstraintsLinQuadTransformation` in
//! `cma/transformations.py`), applied in normalised coordinates.
//!
//! CMA-ES samples genotypes `v` without bounds. Gene `j` of the genome is
//! `lo_j + (hi_j - lo_j) * t(v_j)`, where `t` maps the real line into \[0, 1\]: the identity on
//! \[a, 1 - a\], quadratic (and C^1) on the margins down to `-a` and up to `1 + a` where it
//! reaches the bounds, mirrored beyond them, and periodic with period `2 (1 + 2a)`. The margin
//! `a` = 0.05 is pycma's `max(1, |bound|) / 20` for the bounds 0 and 1 of the unit interval;
//! working in normalised coordinates makes the map the same for every gene whatever its
//! scale. A genotype inside the identity region is its own phenotype, so the bounds change
//! nothing while the search stays away from them.

/// Width of each quadratic margin, in normalised coordinates.
pub(crate) const MARGIN: f64 = 0.05;

/// `t(v)`: the normalised phenotype in \[0, 1\] of the normalised genotype `v`.
pub(crate) fn into_unit(v: f64) -> f64 {
    let a = MARGIN;
    let period = 2.0 * (1.0 + 2.0 * a);
    let start = -2.0 * a - 0.5;
    let mut y = v;
    // Shift into one period [start, start + period) only when outside it, as pycma does, so
    // that values inside are not perturbed by rounding.
    if !(start..=start + period).contains(&y) {
        y = start + (y - start).rem_euclid(period);
    }
    // Mirror the outer halves of the period into [-a, 1 + a].
    if y > 1.0 + a {
        y -= 2.0 * (y - 1.0 - a);
    }
    if y < -a {
        y += 2.0 * (-a - y);
    }
    // Quadratic margins, identity in between.
    if y < a {
        y = (y + a).powi(2) / (4.0 * a);
    } else if y > 1.0 - a {
        y = 1.0 - (y - 1.0 - a).powi(2) / (4.0 * a);
    }
    y.clamp(0.0, 1.0)
}

/// The genotype `v` in \[-a, 1 + a\] with `t(v) = u`, for `u` in \[0, 1\].
pub(crate) fn from_unit(u: f64) -> f64 {
    let a = MARGIN;
    if u < a {
        (4.0 * a * u).sqrt() - a
    } else if u > 1.0 - a {
        1.0 + a - (4.0 * a * (1.0 - u)).sqrt()
    } else {
        u
    }
}

/// The genome of the genotype `v`: gene `j` is `lo_j + (hi_j - lo_j) t(v_j)`, clamped to its
/// bounds against rounding.
pub(crate) fn genome(v: &[f64], bounds: &[(f64, f64)]) -> Vec<f64> {
    v.iter()
        .zip(bounds)
        .map(|(&v, &(lo, hi))| (lo + (hi - lo) * into_unit(v)).clamp(lo, hi))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identity_inside_quadratic_margins_and_periodic() {
        for v in [0.05, 0.1, 0.5, 0.77, 0.95] {
            assert_eq!(into_unit(v), v);
        }
        // The margins: t(-a) = 0, t(1 + a) = 1, continuous at a and 1 - a.
        assert_eq!(into_unit(-0.05), 0.0);
        assert_eq!(into_unit(1.05), 1.0);
        assert!((into_unit(0.0) - 0.0125).abs() < 1e-15); // (0 + 0.05)^2 / 0.2
        assert!((into_unit(1.0) - 0.9875).abs() < 1e-15);
        // Mirrored beyond the bounds, periodic with period 2.2.
        assert!((into_unit(-0.3) - 0.2).abs() < 1e-12); // mirror of -0.3 about -0.05 is 0.2
        assert!((into_unit(1.3) - 0.8).abs() < 1e-12);
        for v in [-7.3, -0.61, 0.3, 1.61, 12.9] {
            assert!((into_unit(v + 2.2) - into_unit(v)).abs() < 1e-12, "{v}");
            assert!((into_unit(v - 4.4) - into_unit(v)).abs() < 1e-12, "{v}");
        }
    }

    #[test]
    fn every_value_maps_into_the_bounds() {
        let bounds = [(-5.0, 10.0), (1e-3, 1e-3), (-1e300, 1e300), (0.1, 0.3)];
        let huge = [1e308, -1e308, 1e17, -3e16, 2.2, -2.2, 1.05, -0.05, 0.0, 1.0];
        for &v in &huge {
            let u = into_unit(v);
            assert!((0.0..=1.0).contains(&u), "{v} -> {u}");
            let g = genome(&[v; 4], &bounds);
            for (x, &(lo, hi)) in g.iter().zip(&bounds) {
                assert!((lo..=hi).contains(x), "{v} -> {x} outside ({lo}, {hi})");
            }
        }
        assert_eq!(genome(&[0.4], &[(-5.0, 10.0)]), [1.0]);
        for u in [0.0, 0.001, 0.03, 0.05, 0.5, 0.951, 0.99, 1.0] {
            assert!((into_unit(from_unit(u)) - u).abs() < 1e-12, "{u}");
        }
    }
}
