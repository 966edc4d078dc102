//! # test-support: hostile inputs for every public entry point (dev-only)
//!
//! One strategy helper shared by the property tests of every crate, so that "bad input never
//! panics, hangs or returns NaN" is asserted the same way everywhere:
//!
//! * [`hostile_f64`] mixes NaN, ±inf, ±0, ±1e300, ±f64::MAX, subnormals and ordinary values;
//!   [`hostile_in`] mixes those with values inside a caller's valid range, so that most cases
//!   get past the first check and exercise the computation behind it.
//! * [`check`] runs an entry point on [`cases`] generated inputs and fails the test on a panic
//!   (caught with `catch_unwind`), on an `Ok` holding a non-finite number, and on a call that
//!   takes longer than [`MAX_CALL`]. It returns a [`Report`] (cases, `Ok`s, errors) that tests
//!   print, so the counts per entry point can be read off the test log.
//!
//! The benchmarks' shared references (the calibration kernel and the machine's parallel
//! ceiling) are in [`bench`](mod@bench).
//!
//! CI runs [`CI_CASES`] cases per entry point; `HOSTILE_CASES=10000 cargo test` runs the full
//! count.
//!
//! **Overflow checks.** `cargo test` builds every crate of the workspace with the `test`
//! profile, which sets `overflow-checks = true` (the workspace's Cargo.toml; dev's default,
//! stated there so that a change is deliberate): every hostile suite, at CI's reduced
//! [`CI_CASES`], runs with integer overflow as a panic, which [`check`] reports as a failure.
//! `overflow_checks_are_on` (a test of this crate) fails if the profile stops doing so.
//!
//! ```
//! use test_support::{check, hostile_f64, Outcome};
//! let report = check("sqrt", hostile_f64(), |x: f64| {
//!     if x >= 0.0 && x.is_finite() { Outcome::ok([x.sqrt()]) } else { Outcome::Err }
//! });
//! assert_eq!(report.cases, report.ok + report.err);
//! ```

use nalgebra::{Isometry3, Matrix, RawStorage, Rotation3, Scalar, UnitQuaternion};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestCaseError, TestRunner};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::time::{Duration, Instant};

pub mod bench;

/// Cases per entry point when `HOSTILE_CASES` is not set (CI).
pub const CI_CASES: u32 = 1000;

/// The longest a single call may take.
pub const MAX_CALL: Duration = Duration::from_secs(1);

/// Cases per entry point: `HOSTILE_CASES` if set (the full run uses 10 000), else [`CI_CASES`].
pub fn cases() -> u32 {
    std::env::var("HOSTILE_CASES").ok().and_then(|s| s.parse().ok()).filter(|&n| n > 0).unwrap_or(CI_CASES)
}

/// The values that break arithmetic: NaN, infinities, signed zeros, huge, tiny and subnormal.
pub const SPECIAL: [f64; 16] = [
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    0.0,
    -0.0,
    1e300,
    -1e300,
    f64::MAX,
    f64::MIN,
    f64::MIN_POSITIVE,
    -f64::MIN_POSITIVE,
    5e-324,
    -5e-324,
    1e-300,
    1e154,
    -1e154,
];

/// Any of [`SPECIAL`], an ordinary value in [-10, 10], or a large one in ±[1e3, 1e12].
pub fn hostile_f64() -> impl Strategy<Value = f64> + Clone {
    prop_oneof![
        3 => proptest::sample::select(SPECIAL.to_vec()),
        3 => -10.0..10.0f64,
        1 => (1e3..1e12f64, any::<bool>()).prop_map(|(x, neg)| if neg { -x } else { x }),
        1 => (-3i32..=3).prop_map(f64::from),
    ]
}

/// Mostly values in `[lo, hi]` (with the ends themselves), sometimes [`hostile_f64`]: the
/// strategy for a parameter whose valid range is known, so that the computation behind the
/// checks is exercised too.
pub fn hostile_in(lo: f64, hi: f64) -> impl Strategy<Value = f64> + Clone {
    prop_oneof![
        5 => lo..=hi,
        1 => proptest::sample::select(vec![lo, hi]),
        2 => hostile_f64(),
    ]
}

/// An array of `N` values from `element`.
pub fn array<const N: usize, S: Strategy<Value = f64> + Clone>(
    element: S,
) -> impl Strategy<Value = [f64; N]> {
    proptest::collection::vec(element, N).prop_map(|v| {
        let mut a = [0.0; N];
        a.copy_from_slice(&v);
        a
    })
}

/// What one call gave: an error (always acceptable), or `Ok` with every number it holds.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// The call returned an error (or `None`).
    Err,
    /// The call returned `Ok`; these are all the numbers in it.
    Ok(Vec<f64>),
}

impl Outcome {
    /// `Ok` with the numbers of `value`.
    pub fn ok(value: impl Numbers) -> Self {
        let mut v = Vec::new();
        value.numbers(&mut v);
        Outcome::Ok(v)
    }

    /// `Ok` with the numbers of the `Ok` value, or `Err`.
    pub fn of<T: Numbers, E>(result: Result<T, E>) -> Self {
        match result {
            Ok(value) => Outcome::ok(value),
            Err(_) => Outcome::Err,
        }
    }
}

/// Everything that holds numbers an `Ok` result must keep finite.
pub trait Numbers {
    /// Appends every number of `self` to `out`.
    fn numbers(&self, out: &mut Vec<f64>);
}

impl Numbers for f64 {
    fn numbers(&self, out: &mut Vec<f64>) {
        out.push(*self);
    }
}
impl Numbers for f32 {
    fn numbers(&self, out: &mut Vec<f64>) {
        out.push(f64::from(*self));
    }
}
impl Numbers for bool {
    fn numbers(&self, _: &mut Vec<f64>) {}
}
impl Numbers for usize {
    fn numbers(&self, _: &mut Vec<f64>) {}
}
impl Numbers for () {
    fn numbers(&self, _: &mut Vec<f64>) {}
}
impl Numbers for String {
    /// A string holds no number to check here; tests of text output check it themselves.
    fn numbers(&self, _: &mut Vec<f64>) {}
}
impl<T: Numbers> Numbers for [T] {
    fn numbers(&self, out: &mut Vec<f64>) {
        self.iter().for_each(|x| x.numbers(out));
    }
}
impl<T: Numbers, const N: usize> Numbers for [T; N] {
    fn numbers(&self, out: &mut Vec<f64>) {
        self.iter().for_each(|x| x.numbers(out));
    }
}
impl<T: Numbers> Numbers for Vec<T> {
    fn numbers(&self, out: &mut Vec<f64>) {
        self.iter().for_each(|x| x.numbers(out));
    }
}
impl<T: Numbers> Numbers for Option<T> {
    fn numbers(&self, out: &mut Vec<f64>) {
        if let Some(x) = self {
            x.numbers(out);
        }
    }
}
impl<T: Numbers + ?Sized> Numbers for &T {
    fn numbers(&self, out: &mut Vec<f64>) {
        (**self).numbers(out);
    }
}
impl<A: Numbers, B: Numbers> Numbers for (A, B) {
    fn numbers(&self, out: &mut Vec<f64>) {
        self.0.numbers(out);
        self.1.numbers(out);
    }
}
impl<A: Numbers, B: Numbers, C: Numbers> Numbers for (A, B, C) {
    fn numbers(&self, out: &mut Vec<f64>) {
        self.0.numbers(out);
        self.1.numbers(out);
        self.2.numbers(out);
    }
}
impl<T: Scalar + Numbers, R: nalgebra::Dim, C: nalgebra::Dim, S: RawStorage<T, R, C>> Numbers
    for Matrix<T, R, C, S>
{
    fn numbers(&self, out: &mut Vec<f64>) {
        self.iter().for_each(|x| x.numbers(out));
    }
}
impl Numbers for Rotation3<f64> {
    fn numbers(&self, out: &mut Vec<f64>) {
        self.matrix().numbers(out);
    }
}
impl Numbers for UnitQuaternion<f64> {
    fn numbers(&self, out: &mut Vec<f64>) {
        self.coords.numbers(out);
    }
}
impl Numbers for Isometry3<f64> {
    fn numbers(&self, out: &mut Vec<f64>) {
        self.translation.vector.numbers(out);
        self.rotation.numbers(out);
    }
}

/// Counts of one entry point's run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Report {
    /// The entry point's name.
    pub entry: &'static str,
    /// Cases run.
    pub cases: u64,
    /// Cases that returned `Ok` (every number finite, or the run would have failed).
    pub ok: u64,
    /// Cases that returned an error.
    pub err: u64,
}

impl core::fmt::Display for Report {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(
            f,
            "hostile {}: {} cases, {} ok, {} errors, 0 panics, 0 non-finite ok, 0 hangs",
            self.entry, self.cases, self.ok, self.err
        )
    }
}

/// Runs `call` on [`cases`] inputs from `strategy`; fails (panics, as a test should) on a panic
/// inside `call`, an `Ok` holding NaN or ±inf, or a call slower than [`MAX_CALL`], naming the
/// entry point and the shrunk input. Prints and returns the counts.
pub fn check<S, F>(entry: &'static str, strategy: S, call: F) -> Report
where
    S: Strategy,
    S::Value: core::fmt::Debug + Clone,
    F: Fn(S::Value) -> Outcome,
{
    check_n(entry, cases(), strategy, call)
}

/// [`check`] with an explicit number of cases.
pub fn check_n<S, F>(entry: &'static str, cases: u32, strategy: S, call: F) -> Report
where
    S: Strategy,
    S::Value: core::fmt::Debug + Clone,
    F: Fn(S::Value) -> Outcome,
{
    let ok = std::cell::Cell::new(0u64);
    let err = std::cell::Cell::new(0u64);
    let config = Config { cases, failure_persistence: None, ..Config::default() };
    let mut runner = TestRunner::new_with_rng(
        config,
        proptest::test_runner::TestRng::deterministic_rng(proptest::test_runner::RngAlgorithm::ChaCha),
    );
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let result = runner.run(&strategy, |input| {
        let start = Instant::now();
        let outcome = catch_unwind(AssertUnwindSafe(|| call(input.clone())));
        let elapsed = start.elapsed();
        let outcome = match outcome {
            Ok(o) => o,
            Err(payload) => {
                let msg = payload
                    .downcast_ref::<&str>()
                    .map(|s| s.to_string())
                    .or_else(|| payload.downcast_ref::<String>().cloned())
                    .unwrap_or_default();
                return Err(TestCaseError::fail(format!("{entry} panicked: {msg}")));
            }
        };
        if elapsed > MAX_CALL {
            return Err(TestCaseError::fail(format!("{entry} took {elapsed:?} (> {MAX_CALL:?})")));
        }
        match outcome {
            Outcome::Err => err.set(err.get() + 1),
            Outcome::Ok(numbers) => {
                if let Some(bad) = numbers.iter().find(|x| !x.is_finite()) {
                    return Err(TestCaseError::fail(format!("{entry} returned Ok holding {bad}")));
                }
                ok.set(ok.get() + 1);
            }
        }
        Ok(())
    });
    std::panic::set_hook(hook);
    if let Err(e) = result {
        panic!("{entry}: {e}");
    }
    // Shrinking re-runs cases; count the accepted ones.
    let report = Report { entry, cases: ok.get() + err.get(), ok: ok.get(), err: err.get() };
    println!("{report}");
    report
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    #[should_panic(expected = "returned Ok holding")]
    fn non_finite_ok_fails() {
        check_n("identity", 200, hostile_f64(), Outcome::ok);
    }

    #[test]
    #[should_panic(expected = "panicked")]
    fn panic_fails() {
        check_n("unwrap", 200, hostile_f64(), |x| {
            assert!(x.is_finite(), "boom");
            Outcome::Err
        });
    }

    #[test]
    fn overflow_checks_are_on() {
        let add = |a: u8, b: u8| std::hint::black_box(a) + std::hint::black_box(b);
        let overflowed = catch_unwind(|| add(u8::MAX, 1));
        assert!(overflowed.is_err(), "the test profile must build with overflow-checks = true");
    }

    #[test]
    fn guarded_call_passes_and_counts() {
        let r = check_n("guarded", 300, hostile_in(-1.0, 1.0), |x| {
            if x.is_finite() && x.abs() <= 1.0 { Outcome::ok([x.asin()]) } else { Outcome::Err }
        });
        assert_eq!(r.cases, 300);
        assert!(r.ok > 100 && r.err > 10, "{r}");
    }
}
