//! Text shared by every layer's messages and reports: numbers to a few significant
//! digits ([`sig`]) and the closest known name for "did you mean" hints
//! ([`closest`]). A leaf module: it imports nothing of the crate, so the readers,
//! the solvers and the reports can all use it without an arrow running back up.

/// Format with `digits` significant digits, switching to exponent notation
/// outside 1e-3..1e6 so that columns stay readable.
pub fn sig(x: f64, digits: usize) -> String {
    if x == 0.0 {
        return "0".to_string();
    }
    if !x.is_finite() {
        return x.to_string();
    }
    let magnitude = x.abs().log10().floor() as i32;
    if !(-3..6).contains(&magnitude) {
        return format!("{:.*e}", digits.saturating_sub(1), x);
    }
    let decimals = (digits as i32 - 1 - magnitude).max(0) as usize;
    format!("{x:.decimals$}")
}

/// The known name closest to `word` by edit distance, if reasonably close. A name that
/// starts with the word or that the word starts with (3 characters at least, any case)
/// counts as one edit away: `sc1094r8` suggests `sc1094r8_substitute`.
pub fn closest<'k>(word: &str, known: &[&'k str]) -> Option<&'k str> {
    let prefix = |k: &str| {
        let (w, k) = (word.to_lowercase(), k.to_lowercase());
        w.len().min(k.len()) >= 3 && (k.starts_with(&w) || w.starts_with(&k))
    };
    known
        .iter()
        .map(|k| {
            let d = edit_distance(word, k);
            (if prefix(k) { d.min(1) } else { d }, *k)
        })
        .filter(|(d, k)| *d <= 2.max(k.len() / 3))
        .min_by_key(|(d, _)| *d)
        .map(|(_, k)| k)
}

fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, &cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != cb);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn significant_digits() {
        assert_eq!(sig(12.3456, 4), "12.35");
        assert_eq!(sig(0.0012345, 3), "0.00123");
        assert_eq!(sig(2.0e7, 3), "2.00e7");
        assert_eq!(sig(0.0, 3), "0");
    }

    #[test]
    fn suggestions_pick_the_nearest_key() {
        assert_eq!(
            closest("stifness", &["stiffness", "damping"]),
            Some("stiffness")
        );
        assert_eq!(closest("zzz", &["stiffness", "damping"]), None);
        assert_eq!(
            closest("sc1094r8", &["sc1094r8_substitute", "sc2110"]),
            Some("sc1094r8_substitute")
        );
        assert_eq!(closest("ab", &["abcdefgh"]), None);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
    }
}
