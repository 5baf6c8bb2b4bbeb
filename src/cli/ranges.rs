//! Value lists on the command line: `a:b:step` (inclusive), `a:b:logN` (N
//! points evenly spaced in log), or `v1,v2,...` (which may include `0` and
//! `inf`).

/// Parse one list; the message says what to write instead.
pub fn parse_values(text: &str) -> Result<Vec<f64>, String> {
    let t = text.trim();
    let parts: Vec<&str> = t.split(':').collect();
    match parts.as_slice() {
        [a, b, step] => {
            let (a, b) = (number(a)?, number(b)?);
            if let Some(n) = step.trim().strip_prefix("log") {
                let n: usize = n.parse().map_err(|_| {
                    format!("`{step}`: write logN with N the number of points, e.g. log20")
                })?;
                if !(a > 0.0 && b > a && a.is_finite() && b.is_finite() && n >= 2) {
                    return Err(format!(
                        "`{t}`: a log range needs 0 < start < end (finite) and at least 2 points"
                    ));
                }
                let (la, lb) = (a.ln(), b.ln());
                return Ok((0..n)
                    .map(|i| (la + (lb - la) * i as f64 / (n - 1) as f64).exp())
                    .collect());
            }
            let step = number(step)?;
            if !(step > 0.0 && b >= a && a.is_finite() && b.is_finite()) {
                return Err(format!(
                    "`{t}`: write start:end:step with start <= end and step > 0"
                ));
            }
            let n = ((b - a) / step + 1e-9).floor() as usize + 1;
            if n > 100_000 {
                return Err(format!("`{t}` gives {n} values; at most 100000"));
            }
            Ok((0..n).map(|i| a + step * i as f64).collect())
        }
        [_] => t.split(',').map(number).collect(),
        _ => Err(format!(
            "`{t}`: write start:end:step, start:end:logN or a comma-separated list"
        )),
    }
}

fn number(s: &str) -> Result<f64, String> {
    let s = s.trim();
    match s.to_ascii_lowercase().as_str() {
        "inf" | "infinity" | "+inf" => Ok(f64::INFINITY),
        _ => s
            .parse::<f64>()
            .ok()
            .filter(|x| !x.is_nan())
            .ok_or_else(|| format!("`{s}` is not a number")),
    }
}

/// Harmonics `1-8` or `1,2,4,8`.
pub fn parse_harmonics(text: &str) -> Result<Vec<u32>, String> {
    let bad = || format!("`{text}`: write harmonics as 1-8 or 1,2,4");
    if let Some((a, b)) = text.split_once('-') {
        let (a, b): (u32, u32) = (
            a.trim().parse().map_err(|_| bad())?,
            b.trim().parse().map_err(|_| bad())?,
        );
        if a == 0 || b < a || b > 200 {
            return Err(bad());
        }
        return Ok((a..=b).collect());
    }
    text.split(',')
        .map(|s| {
            s.trim()
                .parse::<u32>()
                .ok()
                .filter(|n| *n > 0)
                .ok_or_else(bad)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_lists_and_logs() {
        // 0.75:1.10:0.005 holds 71 speeds (the fan plot of seed 002 at 0.5 % steps).
        let v = parse_values("0.75:1.10:0.005").unwrap();
        assert_eq!(v.len(), 71);
        assert!((v[70] - 1.10).abs() < 1e-12);
        let l = parse_values("1e3:1e6:log4").unwrap();
        for (got, want) in l.iter().zip([1e3, 1e4, 1e5, 1e6]) {
            assert!((got - want).abs() < 1e-9 * want);
        }
        assert_eq!(
            parse_values("0, 2, inf").unwrap(),
            vec![0.0, 2.0, f64::INFINITY]
        );
        assert!(parse_values("1:0:0.1").is_err());
        assert!(parse_values("a,b").is_err());
        assert_eq!(parse_harmonics("1-4").unwrap(), vec![1, 2, 3, 4]);
        assert!(parse_harmonics("0-3").is_err());
    }
}
