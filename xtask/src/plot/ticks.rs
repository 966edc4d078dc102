//! Axis scales and their ticks: "nice" steps (1, 2, 5 × 10^k) on linear axes, decades on
//! logarithmic ones, and clean labels (no "-0", no trailing ".0", a true minus sign, powers of
//! ten as 10ⁿ).

/// One axis: its data range (in log10 units on a log axis) and whether it is logarithmic.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axis {
    pub lo: f64,
    pub hi: f64,
    pub log: bool,
}

impl Axis {
    /// The axis coordinate of a data value (`None` for a non-positive value on a log axis).
    pub fn coord(&self, v: f64) -> Option<f64> {
        if self.log { (v > 0.0).then(|| v.log10()) } else { Some(v) }
    }

    /// The fraction along the axis of an axis coordinate.
    pub fn frac(&self, c: f64) -> f64 {
        (c - self.lo) / (self.hi - self.lo)
    }
}

/// A tick: its axis coordinate and label.
#[derive(Debug, Clone, PartialEq)]
pub struct Tick {
    pub at: f64,
    pub label: String,
}

/// About `target` ticks on `axis`, inside its range.
pub fn ticks(axis: &Axis, target: usize) -> Vec<Tick> {
    if axis.log {
        return log_ticks(axis, target);
    }
    let step = nice_step((axis.hi - axis.lo) / target.max(1) as f64);
    let first = (axis.lo / step).ceil() as i64;
    let last = (axis.hi / step).floor() as i64;
    let values: Vec<f64> = (first..=last).map(|k| k as f64 * step).collect();
    let labels = labels(&values, step);
    values.into_iter().zip(labels).map(|(at, label)| Tick { at, label }).collect()
}

/// The smallest of 1, 2, 5 × 10^k at least `raw`.
fn nice_step(raw: f64) -> f64 {
    let raw = if raw > 0.0 && raw.is_finite() { raw } else { 1.0 };
    let mag = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0].iter().map(|m| m * mag).find(|&s| s >= raw * (1.0 - 1e-9)).unwrap_or(10.0 * mag)
}

fn log_ticks(axis: &Axis, target: usize) -> Vec<Tick> {
    let (a, b) = (axis.lo.ceil() as i64, axis.hi.floor() as i64);
    let every = ((b - a + 1) as f64 / target.max(1) as f64).ceil().max(1.0) as i64;
    let mut out: Vec<Tick> = (a..=b)
        .filter(|e| (e - a) % every == 0)
        .map(|e| Tick { at: e as f64, label: power_of_ten(e) })
        .collect();
    if out.len() < 3 {
        // Fewer than three decades: 2 and 5 of each decade as well, written out.
        let mut values = Vec::new();
        for e in (axis.lo.floor() as i64)..=(axis.hi.ceil() as i64) {
            for m in [1.0, 2.0, 5.0] {
                let v: f64 = m * 10f64.powi(e as i32);
                if (axis.lo..=axis.hi).contains(&v.log10()) {
                    let label = match (e >= 5, m == 1.0) {
                        (false, _) => plain(v),
                        (true, true) => power_of_ten(e),
                        (true, false) => format!("{m}×10{}", superscript(e)),
                    };
                    values.push(Tick { at: v.log10(), label });
                }
            }
        }
        out = values;
    }
    out
}

/// `10ⁿ` with superscript digits (`1` and `10` written out).
fn power_of_ten(e: i64) -> String {
    match e {
        0 => "1".into(),
        1 => "10".into(),
        _ => format!("10{}", superscript(e)),
    }
}

fn superscript(e: i64) -> String {
    e.to_string()
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            '0' => '⁰',
            '1' => '¹',
            '2' => '²',
            '3' => '³',
            d => char::from_u32(0x2070 + d.to_digit(10).unwrap_or(0)).unwrap_or(d),
        })
        .collect()
}

/// A number as a short label: the fewest decimals that show it (up to 6), true minus.
fn plain(v: f64) -> String {
    let d = (0..=6).find(|&d| ((v * 10f64.powi(d)).round() - v * 10f64.powi(d)).abs() < 1e-6).unwrap_or(6);
    signed(format!("{:.*}", d as usize, v))
}

/// A fixed-decimal number with trailing zeros dropped, zero unsigned, a true minus sign.
fn signed(s: String) -> String {
    let s = if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s };
    let zero = s.trim_start_matches('-').chars().all(|c| c == '0' || c == '.');
    if zero {
        "0".to_string()
    } else if let Some(rest) = s.strip_prefix('-') {
        format!("−{rest}")
    } else {
        s
    }
}

/// Labels of values `step` apart: as many decimals as the step needs, or `m×10ⁿ` for very large
/// or very small magnitudes.
pub fn labels(values: &[f64], step: f64) -> Vec<String> {
    let big = values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if big >= 1e5 || (big > 0.0 && big < 1e-3) {
        let e = big.log10().floor() as i32;
        let scale = 10f64.powi(e);
        let d = decimals(step / scale);
        return values
            .iter()
            .map(|v| {
                if *v == 0.0 {
                    "0".into()
                } else {
                    format!("{}×10{}", signed(format!("{:.*}", d, v / scale)), superscript(e.into()))
                }
            })
            .collect();
    }
    let d = decimals(step);
    values.iter().map(|v| signed(format!("{v:.d$}"))).collect()
}

/// Decimals needed to write multiples of `step` exactly (steps are 1, 2, 5 × 10^k).
fn decimals(step: f64) -> usize {
    if step >= 1.0 - 1e-9 { 0 } else { (-(step.log10()) - 1e-9).ceil().max(0.0) as usize }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn labels_of(lo: f64, hi: f64, n: usize) -> Vec<String> {
        ticks(&Axis { lo, hi, log: false }, n).into_iter().map(|t| t.label).collect()
    }

    #[test]
    fn linear_labels_are_clean() {
        assert_eq!(labels_of(-0.06, 0.52, 6), ["0", "0.1", "0.2", "0.3", "0.4", "0.5"]);
        assert_eq!(labels_of(-55.0, 160.0, 5), ["−50", "0", "50", "100", "150"]);
        assert_eq!(labels_of(-1.6, -0.01, 4), ["−1.5", "−1", "−0.5"]);
        assert!(labels_of(0.0, 1.6e7, 4).iter().all(|l| l == "0" || l.contains("×10")));
    }

    #[test]
    fn log_ticks_are_decades_or_written_out() {
        let t: Vec<String> =
            ticks(&Axis { lo: 3.5, hi: 6.7, log: true }, 6).into_iter().map(|t| t.label).collect();
        assert_eq!(t, ["10⁴", "10⁵", "10⁶"]);
        let t: Vec<String> =
            ticks(&Axis { lo: 0.0, hi: 1.2, log: true }, 6).into_iter().map(|t| t.label).collect();
        assert_eq!(t, ["1", "2", "5", "10"]);
    }
}
