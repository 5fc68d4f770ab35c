//! The value checks every part of a scenario uses: each gives the key and the allowed values.

use super::check::Problem;
use super::quote::number;

/// A check's outcome: the first problem found, if any.
pub(crate) type Check = Result<(), Problem>;

/// A problem at `key`.
pub(crate) fn problem(key: impl Into<String>, message: impl Into<String>) -> Problem {
    Problem {
        key: key.into(),
        message: message.into(),
        fallback: None,
    }
}

/// Any finite number.
pub(crate) fn finite(key: &str, v: f64) -> Check {
    if v.is_finite() {
        Ok(())
    } else {
        Err(problem(
            key,
            format!("{} is not allowed: give a finite number", number(v)),
        ))
    }
}

/// A finite number > 0.
pub(crate) fn positive(key: &str, v: f64) -> Check {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(problem(
            key,
            format!(
                "{} is out of range: allowed are finite numbers > 0",
                number(v)
            ),
        ))
    }
}

/// A finite number >= 0.
pub(crate) fn non_negative(key: &str, v: f64) -> Check {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(problem(
            key,
            format!(
                "{} is out of range: allowed are finite numbers >= 0",
                number(v)
            ),
        ))
    }
}

/// A finite number in [lo, hi]; `allowed` says so in words.
pub(crate) fn within(key: &str, v: f64, lo: f64, hi: f64, allowed: &str) -> Check {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(())
    } else {
        Err(problem(
            key,
            format!("{} is out of range: allowed are {allowed}", number(v)),
        ))
    }
}

/// A whole number in [lo, hi].
pub(crate) fn count(key: &str, n: u64, lo: u64, hi: u64) -> Check {
    if (lo..=hi).contains(&n) {
        Ok(())
    } else {
        Err(problem(
            key,
            format!("{n} is out of range: allowed are whole numbers from {lo} to {hi}"),
        ))
    }
}
