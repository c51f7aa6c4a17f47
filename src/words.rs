//! Numbers and counts as messages print them: "1 frame", "48 frames", and
//! measured values to the digits a measurement has (`54.1`, not `54.0787`).
//! A leaf, so that every stage words its messages the same way.

/// `n` and `noun`, in the plural unless `n` is 1: "1 frame", "48 frames".
pub fn count(n: u64, noun: &str) -> String {
    match n {
        1 => format!("1 {noun}"),
        _ => format!("{n} {noun}s"),
    }
}

/// `value` to `digits` significant digits, or to the unit when its integer
/// part has more (a timing is not known to the nanosecond, and `54.0787`
/// claims more than a shared machine measures).
pub fn significant(value: f64, digits: i32) -> String {
    if value == 0.0 || !value.is_finite() {
        return format!("{value}");
    }
    let magnitude = value.abs().log10().floor() as i32;
    let decimals = (digits - 1 - magnitude).max(0) as usize;
    format!("{value:.decimals$}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_keep_three_significant_digits() {
        let cases = [
            (54.0787, "54.1"),
            (0.012_345, "0.0123"),
            (1234.5678, "1235"),
            (0.96000004, "0.960"),
            (0.0, "0"),
        ];
        for (value, text) in cases {
            assert_eq!(significant(value, 3), text, "{value}");
        }
        assert_eq!(
            (count(1, "frame"), count(2, "frame")),
            ("1 frame".into(), "2 frames".into())
        );
    }
}
