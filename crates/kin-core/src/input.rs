//! The one input-error type of the workspace, and the checks that produce it.
//!
//! Every crate validates caller input with these functions and wraps [`InputError`] once in its
//! own error enum (`#[error(transparent)] Input(#[from] InputError)`). A message names the
//! parameter, the index where there is one, the value and the valid range, with floats in short
//! scientific notation ([`Sci`]), so that a line in a log is enough to find the bad input.
//!
//! Comparisons are written so that NaN fails them: a check passes only when its condition holds.
//!
//! ```
//! use kin_core::input::{self, InputError};
//! assert_eq!(input::finite("l1 (m)", 0.3), Ok(0.3));
//! let e = input::in_range("theta_1 (rad)", 4.0, -3.0, 3.0).unwrap_err();
//! assert_eq!(e.to_string(), "theta_1 (rad) = 4 is outside the valid range [-3, 3]");
//! let e = input::finite_all("q (rad)", &[0.0, f64::NAN]).unwrap_err();
//! assert_eq!(e.to_string(), "q (rad)[1] must be finite, got NaN");
//! assert!(matches!(input::count("samples", 0, 1, 1 << 24), Err(InputError::InvalidCount { .. })));
//! ```

use core::fmt;
use thiserror::Error;

/// A float printed in short form: plain decimals for moderate magnitudes (at most six
/// significant digits), scientific notation otherwise, never a 300-digit expansion.
///
/// ```
/// use kin_core::input::Sci;
/// assert_eq!(Sci(0.5).to_string(), "0.5");
/// assert_eq!(Sci(1e308).to_string(), "1e308");
/// assert_eq!(Sci(-1.234567e-9).to_string(), "-1.23457e-9");
/// assert_eq!(Sci(f64::NEG_INFINITY).to_string(), "-inf");
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sci(pub f64);

impl fmt::Display for Sci {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        if !x.is_finite() {
            return write!(f, "{x}");
        }
        if x == 0.0 {
            return f.write_str("0");
        }
        let a = x.abs();
        if (1e-4..1e6).contains(&a) {
            // Six significant digits, trailing zeros trimmed.
            let decimals = (5 - a.log10().floor() as i32).clamp(0, 9) as usize;
            let s = format!("{x:.decimals$}");
            let s = if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.') } else { &s };
            f.write_str(s)
        } else {
            let s = format!("{x:.5e}");
            let (mantissa, exponent) = s.split_once('e').unwrap_or((&s, "0"));
            let mantissa = if mantissa.contains('.') {
                mantissa.trim_end_matches('0').trim_end_matches('.')
            } else {
                mantissa
            };
            write!(f, "{mantissa}e{exponent}")
        }
    }
}

/// An index shown after a parameter's name, or nothing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct At(pub Option<usize>);

impl fmt::Display for At {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            Some(i) => write!(f, "[{i}]"),
            None => Ok(()),
        }
    }
}

/// Caller input that a function cannot work with.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum InputError {
    /// A value that must be finite is NaN or infinite.
    #[error("{name}{index} must be finite, got {}", Sci(*value))]
    NonFinite {
        /// The parameter, with its unit (for example `"phi_F (rad)"`).
        name: &'static str,
        /// Its index in a vector or list, where it has one.
        index: At,
        /// The value given.
        value: f64,
    },
    /// A finite value outside its valid closed interval.
    #[error("{name}{index} = {} is outside the valid range [{}, {}]", Sci(*value), Sci(*min), Sci(*max))]
    OutOfRange {
        /// The parameter, with its unit.
        name: &'static str,
        /// Its index, where it has one.
        index: At,
        /// The value given.
        value: f64,
        /// Smallest valid value.
        min: f64,
        /// Largest valid value.
        max: f64,
    },
    /// A count, size or length outside its valid range.
    #[error("{name} = {value} is outside the valid count range [{min}, {max}]")]
    InvalidCount {
        /// What is counted.
        name: &'static str,
        /// The count given.
        value: usize,
        /// Smallest valid count.
        min: usize,
        /// Largest valid count.
        max: usize,
    },
}

/// Result alias of the checks.
pub type Result<T, E = InputError> = core::result::Result<T, E>;

/// Checks that `value` is finite.
#[inline]
pub fn finite(name: &'static str, value: f64) -> Result<f64> {
    if value.is_finite() { Ok(value) } else { Err(InputError::NonFinite { name, index: At(None), value }) }
}

/// Checks that entry `index` of a vector, `value`, is finite.
#[inline]
pub fn finite_at(name: &'static str, index: usize, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(InputError::NonFinite { name, index: At(Some(index)), value })
    }
}

/// Checks that every entry of `values` is finite; the error names the first bad index.
#[inline]
pub fn finite_all(name: &'static str, values: &[f64]) -> Result<()> {
    for (i, &v) in values.iter().enumerate() {
        finite_at(name, i, v)?;
    }
    Ok(())
}

/// Checks that `value` is finite and inside `[min, max]`.
#[inline]
pub fn in_range(name: &'static str, value: f64, min: f64, max: f64) -> Result<f64> {
    finite(name, value)?;
    if value >= min && value <= max {
        Ok(value)
    } else {
        Err(InputError::OutOfRange { name, index: At(None), value, min, max })
    }
}

/// Checks that entry `index`, `value`, is finite and inside `[min, max]`.
#[inline]
pub fn in_range_at(name: &'static str, index: usize, value: f64, min: f64, max: f64) -> Result<f64> {
    finite_at(name, index, value)?;
    if value >= min && value <= max {
        Ok(value)
    } else {
        Err(InputError::OutOfRange { name, index: At(Some(index)), value, min, max })
    }
}

/// Checks that every entry of `values` is finite and inside `[-max_abs, max_abs]`.
#[inline]
pub fn bounded_all(name: &'static str, values: &[f64], max_abs: f64) -> Result<()> {
    for (i, &v) in values.iter().enumerate() {
        in_range_at(name, i, v, -max_abs, max_abs)?;
    }
    Ok(())
}

/// Checks that `value` is finite and strictly positive, at most `max`.
#[inline]
pub fn positive(name: &'static str, value: f64, max: f64) -> Result<f64> {
    finite(name, value)?;
    if value > 0.0 && value <= max {
        Ok(value)
    } else {
        Err(InputError::OutOfRange { name, index: At(None), value, min: f64::MIN_POSITIVE, max })
    }
}

/// Checks that a count lies in `[min, max]`.
#[inline]
pub fn count(name: &'static str, value: usize, min: usize, max: usize) -> Result<usize> {
    if value >= min && value <= max {
        Ok(value)
    } else {
        Err(InputError::InvalidCount { name, value, min, max })
    }
}

/// Checks that every number of an output is finite: the guard behind "`Ok` means finite".
/// `name` says what the output is, so that the error tells which computation overflowed.
#[inline]
pub fn finite_output(name: &'static str, values: &[f64]) -> Result<()> {
    finite_all(name, values)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_floats() {
        assert_eq!(Sci(1.0).to_string(), "1");
        assert_eq!(Sci(123456.7).to_string(), "123457");
        assert_eq!(Sci(1e6).to_string(), "1e6");
        assert_eq!(Sci(0.000123).to_string(), "0.000123");
        assert_eq!(Sci(f64::MAX).to_string(), "1.79769e308");
        assert_eq!(Sci(f64::MIN_POSITIVE).to_string(), "2.22507e-308");
        assert_eq!(Sci(5e-324).to_string(), "4.94066e-324");
        assert_eq!(Sci(f64::NAN).to_string(), "NaN");
        assert!(Sci(-0.1).to_string() == "-0.1");
    }

    #[test]
    fn nan_fails_every_check() {
        assert!(in_range("x", f64::NAN, -1.0, 1.0).is_err());
        assert!(positive("x", f64::NAN, 1.0).is_err());
        assert!(in_range("x", 0.5, f64::NAN, 1.0).is_err(), "a NaN bound accepts nothing");
        assert!(bounded_all("x", &[0.0, f64::INFINITY], 1.0).is_err());
    }

    #[test]
    fn messages_name_index_and_range() {
        let e = in_range_at("d (m)", 3, 2e300, -1e6, 1e6).unwrap_err();
        assert_eq!(e.to_string(), "d (m)[3] = 2e300 is outside the valid range [-1e6, 1e6]");
        let e = count("points", 0, 2, 100_000).unwrap_err();
        assert_eq!(e.to_string(), "points = 0 is outside the valid count range [2, 100000]");
    }
}
