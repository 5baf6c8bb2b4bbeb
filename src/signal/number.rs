//! Shortest round-trip decimal text of an f64 without `core::fmt`: the digits come from
//! `zmij` (Schubfach, already in the tree through serde_json) and are laid out as
//! `format!("{x}")` (1e-5 <= |x| < 1e16, and zero) or `format!("{x:e}")` (otherwise)
//! would, so CSV files keep their layout and read back to the same bits. The only
//! difference from `core::fmt`: when x lies exactly halfway between two shortest
//! 17-digit strings, zmij rounds the last digit to even (core::fmt rounds up); both
//! strings read back to x. Several times fewer instructions than `write!`
//! (BENCHMARKS.md, "Simulator speed").

/// Append `x` so that it reads back exactly, without long runs of zeros: plain decimal
/// for zero and 1e-5 <= |x| < 1e16, scientific (`1.5e-7`) otherwise.
pub fn push_number(out: &mut String, x: f64) {
    if !x.is_finite() {
        out.push_str(&format!("{x}"));
        return;
    }
    if x == 0.0 {
        out.push_str(if x.is_sign_negative() { "-0" } else { "0" });
        return;
    }
    // zmij writes plain decimals exactly for decimal exponents -5..=15, that is for
    // 1e-5 <= |x| < 1e16 (the shortest digits of a value below 1e16 cannot read
    // "1e16"), with a trailing ".0" on integers; otherwise `d.ddde+NN` / `de-NN`.
    let mut digits = zmij::Buffer::new();
    let text = digits.format_finite(x);
    if (1e-5..1e16).contains(&x.abs()) {
        // No exponent in this range: skip the search for one (a third of the cost).
        out.push_str(text.strip_suffix(".0").unwrap_or(text));
        return;
    }
    match text.bytes().position(|b| b == b'e') {
        None => out.push_str(text.strip_suffix(".0").unwrap_or(text)),
        Some(i) => {
            out.push_str(&text[..=i]);
            let exponent = &text[i + 1..];
            let magnitude = match exponent.strip_prefix('-') {
                Some(m) => {
                    out.push('-');
                    m
                }
                None => exponent.strip_prefix('+').unwrap_or(exponent),
            };
            out.push_str(magnitude.trim_start_matches('0'));
        }
    }
}

/// `x` as [`push_number`] writes it, in a string of its own: for messages that echo a
/// value as it was given (`8`, `0.5`) without printing 1e300 as 301 digits.
pub fn number_text(x: f64) -> String {
    let mut out = String::new();
    push_number(&mut out, x);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The layout this replaces, kept as the reference.
    fn std_layout(x: f64) -> String {
        let a = x.abs();
        if a == 0.0 || (1e-5..1e16).contains(&a) {
            format!("{x}")
        } else {
            format!("{x:e}")
        }
    }

    fn text(x: f64) -> String {
        let mut s = String::new();
        push_number(&mut s, x);
        s
    }

    #[test]
    fn matches_std_formatting_except_the_last_digit_of_decimal_ties() {
        // Edge values: the two layout boundaries and their neighbours, zeros of both
        // signs, subnormals, the extremes, integers and short decimals.
        let mut cases = vec![
            0.0,
            -0.0,
            1e-5,
            0.99999e-5,
            1e16,
            9999999999999998.0,
            f64::MIN_POSITIVE,
            5e-324,
            f64::MAX,
            f64::EPSILON,
            1.0,
            -1.0,
            0.1,
            0.5,
            100.0,
            123456.0,
            27.0,
            -148000.25,
            1.0 / 3.0,
            1e300,
            1e-300,
            2.5e-7,
        ];
        cases.extend([1e-5, 1e16].iter().flat_map(|&b: &f64| {
            [
                f64::from_bits(b.to_bits() - 1),
                f64::from_bits(b.to_bits() + 1),
            ]
        }));
        // Pseudo-random bit patterns (every exponent) and decades (the usual range).
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed
        };
        for _ in 0..200_000 {
            let bits = f64::from_bits(next());
            if bits.is_finite() {
                cases.push(bits);
            }
            let mantissa = (next() >> 11) as f64 / (1u64 << 53) as f64;
            let decade = (next() % 44) as i32 - 22;
            cases.push((mantissa - 0.5) * 10f64.powi(decade));
        }
        let (mut ties, total) = (0, cases.len());
        for x in cases {
            let (ours, theirs) = (text(x), std_layout(x));
            assert_eq!(
                ours.parse::<f64>().unwrap().to_bits(),
                x.to_bits(),
                "{ours}"
            );
            if ours != theirs {
                // A decimal tie: x lies exactly halfway between two shortest 17-digit
                // strings (e.g. ...797.25 between .2 and .3); zmij rounds the last digit
                // to even, core::fmt up. Both read back to x; the layout is the same.
                let (a, b) = (ours.as_bytes(), theirs.as_bytes());
                let last = a.len() - 1;
                assert!(
                    a.len() == b.len() && a[..last] == b[..last] && a[last].abs_diff(b[last]) == 1,
                    "bits {:#x}: {ours} vs {theirs}",
                    x.to_bits()
                );
                ties += 1;
            }
        }
        // Ties need an exact 18-digit decimal ending in 5: about 0.14 % of these cases
        // (548 of about 400 000 when written); a layout bug would hit most of them.
        assert!(ties * 100 < total, "{ties} ties of {total}");
    }

    #[test]
    fn non_finite_values_are_written_as_std_does() {
        assert_eq!(text(f64::NAN), "NaN");
        assert_eq!(text(f64::INFINITY), "inf");
        assert_eq!(text(f64::NEG_INFINITY), "-inf");
    }
}
