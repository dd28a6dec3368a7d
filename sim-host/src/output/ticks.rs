//! Tick labels for people: as many digits as the axis step needs, no trailing `.0`,
//! scientific notation only for very large or very small magnitudes.

/// The labels of one axis from `lo` to `hi`.
#[derive(Debug, Clone, Copy)]
pub struct Ticks {
    /// Digits after the decimal point (fixed) or of the mantissa (scientific).
    digits: usize,
    /// Scientific notation.
    scientific: bool,
    /// The step between ticks (a value within a millionth of it from zero is `0`).
    step: f64,
}

impl Ticks {
    /// The labelling of an axis spanning `lo` to `hi` with about six ticks.
    pub fn new(lo: f64, hi: f64) -> Self {
        let span = (hi - lo).abs();
        let magnitude = lo.abs().max(hi.abs());
        let step = if span > 0.0 {
            span / 6.0
        } else {
            magnitude.max(1.0)
        };
        let scientific = magnitude >= 1e6 || (magnitude < 1e-3 && magnitude > 0.0);
        let digits = if scientific {
            // Mantissa digits that resolve one step at this magnitude.
            (magnitude / step).log10().ceil().clamp(1.0, 12.0) as usize
        } else {
            (-step.log10().floor()).clamp(0.0, 12.0) as usize
        };
        Self {
            digits,
            scientific,
            step,
        }
    }

    /// The label of the value `v`.
    pub fn label(&self, v: f64) -> String {
        if v.abs() <= 1e-6 * self.step {
            "0".to_owned()
        } else if self.scientific {
            let digits = self.digits;
            scientific(&format!("{v:.digits$e}"))
        } else {
            let digits = self.digits;
            trimmed(&format!("{v:.digits$}"))
        }
    }

    /// The number of characters of the widest label between `lo` and `hi`.
    pub fn widest(&self, lo: f64, hi: f64) -> usize {
        [lo, 0.5 * (lo + hi), hi]
            .iter()
            .map(|v| self.label(*v).chars().count())
            .max()
            .unwrap_or(1)
    }
}

/// A fixed-point number without trailing zeros or point, and without `-0`.
fn trimmed(text: &str) -> String {
    let text = if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.')
    } else {
        text
    };
    if text.trim_start_matches('-').chars().all(|c| c == '0') {
        "0".to_owned()
    } else {
        text.to_owned()
    }
}

/// A Rust `e` format (`1.500e-7`) with its mantissa trimmed (`1.5e-7`).
fn scientific(text: &str) -> String {
    match text.split_once('e') {
        Some((mantissa, exponent)) => format!("{}e{exponent}", trimmed(mantissa)),
        None => text.to_owned(),
    }
}

/// A value in three significant digits, for notes (`1.5e-7`, `0.25`, `412950`).
pub fn short(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 || (1e-3..1e6).contains(&a) {
        let digits = (2.0 - a.log10().floor()).clamp(0.0, 6.0) as usize;
        trimmed(&format!("{v:.digits$}"))
    } else {
        scientific(&format!("{v:.2e}"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Labels carry the digits the step needs and no `.0`; a semi-major axis in metres
    /// is not printed as `412950000.0`. Catches the default labels that overlapped the
    /// axis title.
    #[test]
    fn labels_are_short_and_exact_enough() {
        let hours = Ticks::new(0.0, 24.0);
        assert_eq!(hours.label(4.0), "4");
        assert_eq!(hours.label(0.0), "0");
        let fine = Ticks::new(6878.10, 6878.16);
        assert_eq!(fine.label(6878.13), "6878.13");
        let big = Ticks::new(412_900_000.0, 413_000_000.0);
        assert_eq!(big.label(412_950_000.0), "4.1295e8");
        let small = Ticks::new(0.0, 1e-7);
        assert_eq!(small.label(5e-8), "5e-8");
        assert_eq!(Ticks::new(-1.0, 1.0).label(-0.0), "0");
        assert_eq!(Ticks::new(-3.4e-21, 8.5e-5).label(-3.4e-21), "0");
        assert_eq!(short(0.000_7), "7e-4");
        assert_eq!(short(0.25), "0.25");
        assert_eq!(short(412_950.0), "412950");
    }
}
