//! Numeric flags checked where they are parsed: a value must be a finite number in its range,
//! and the message says the range and the unit, e.g. `invalid value 'nan' for '--thickness
//! <THICKNESS>': a finite number > 0 (scene units)`. Each parser is a clap value parser
//! (`value_parser = number::positive("scene units")`); an option that takes several values
//! checks each.

use std::ops::RangeInclusive;

/// A decimal number `lo..=hi` (`lo` excluded when `open_low`), in `unit`.
#[derive(Clone, Copy)]
struct Real {
    lo: f32,
    open_low: bool,
    hi: f32,
    unit: &'static str,
}

impl Real {
    fn parse(&self, s: &str) -> Result<f32, String> {
        let v: f32 = s.trim().parse().map_err(|_| self.expected())?;
        let low_ok = if self.open_low {
            v > self.lo
        } else {
            v >= self.lo
        };
        if v.is_finite() && low_ok && v <= self.hi {
            Ok(v)
        } else {
            Err(self.expected())
        }
    }

    fn expected(&self) -> String {
        let low = if self.open_low { ">" } else { "≥" };
        let range = match (self.lo, self.hi) {
            (lo, hi) if lo == f32::MIN && hi == f32::MAX => "a finite number".to_string(),
            (lo, f32::MAX) => format!("a finite number {low} {lo}"),
            (lo, hi) if self.open_low => format!("a number > {lo} and ≤ {hi}"),
            (lo, hi) => format!("a number from {lo} to {hi}"),
        };
        format!("{range} ({})", self.unit)
    }
}

/// Any finite number, in `unit`.
pub fn finite(unit: &'static str) -> impl Fn(&str) -> Result<f32, String> + Clone + Send + Sync {
    real(f32::MIN, false, f32::MAX, unit)
}

/// A finite number > 0, in `unit`.
pub fn positive(unit: &'static str) -> impl Fn(&str) -> Result<f32, String> + Clone + Send + Sync {
    real(0.0, true, f32::MAX, unit)
}

/// A finite number ≥ 0, in `unit`.
pub fn non_negative(
    unit: &'static str,
) -> impl Fn(&str) -> Result<f32, String> + Clone + Send + Sync {
    real(0.0, false, f32::MAX, unit)
}

/// A number in `range`, in `unit`.
pub fn within(
    range: RangeInclusive<f32>,
    unit: &'static str,
) -> impl Fn(&str) -> Result<f32, String> + Clone + Send + Sync {
    real(*range.start(), false, *range.end(), unit)
}

/// A number > `lo` and ≤ `hi`, in `unit`.
pub fn above(
    lo: f32,
    hi: f32,
    unit: &'static str,
) -> impl Fn(&str) -> Result<f32, String> + Clone + Send + Sync {
    real(lo, true, hi, unit)
}

fn real(
    lo: f32,
    open_low: bool,
    hi: f32,
    unit: &'static str,
) -> impl Fn(&str) -> Result<f32, String> + Clone + Send + Sync {
    let r = Real {
        lo,
        open_low,
        hi,
        unit,
    };
    move |s| r.parse(s)
}

/// A whole number in `range`, in `unit`. Negative numbers parse (so `-5` is a bad value, not
/// an unknown flag) and are out of range.
pub fn count<T>(
    range: RangeInclusive<T>,
    unit: &'static str,
) -> impl Fn(&str) -> Result<T, String> + Clone + Send + Sync
where
    T: TryFrom<i128> + Copy + PartialOrd + std::fmt::Display + Send + Sync + 'static,
{
    move |s: &str| {
        let expected = || {
            format!(
                "a whole number from {} to {} ({unit})",
                range.start(),
                range.end()
            )
        };
        let wide: i128 = s.trim().parse().map_err(|_| expected())?;
        let v = T::try_from(wide).map_err(|_| expected())?;
        if range.contains(&v) {
            Ok(v)
        } else {
            Err(expected())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reals_must_be_finite_and_in_range() {
        let p = positive("scene units");
        assert_eq!(p("0.5"), Ok(0.5));
        for bad in ["0", "-1", "nan", "NaN", "inf", "-inf", "1e39", "x", ""] {
            let e = p(bad).unwrap_err();
            assert_eq!(e, "a finite number > 0 (scene units)", "{bad}");
        }
        let n = non_negative("weight");
        assert_eq!(n("0"), Ok(0.0));
        assert!(n("-0.1").unwrap_err().contains("≥ 0 (weight)"));
        let w = within(-90.0..=90.0, "degrees");
        assert_eq!(w("-90"), Ok(-90.0));
        assert_eq!(w("91").unwrap_err(), "a number from -90 to 90 (degrees)");
        let a = above(0.0, 90.0, "degrees");
        assert!(a("0").is_err() && a("90").is_ok());
        assert!(finite("seconds")("inf").unwrap_err().contains("finite"));
    }

    #[test]
    fn counts_are_whole_and_in_range() {
        let c = count(1u32..=16384, "pixels");
        assert_eq!(c("640"), Ok(640));
        for bad in ["0", "-5", "16385", "1.5", "nan", "99999999999999999999999"] {
            assert_eq!(
                c(bad).unwrap_err(),
                "a whole number from 1 to 16384 (pixels)",
                "{bad}"
            );
        }
    }
}
