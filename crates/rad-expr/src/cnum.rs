//! Numbers read the way Radiance's C tools read them: `atof` (the longest decimal prefix,
//! 0 when there is none). Printing is `rad_cli::cfmt` (rcalc prints `%.9g`).

/// C's `atof`: skip leading white space, read the longest number prefix (decimal with
/// optional exponent, `inf`, `infinity`, `nan`), 0 if there is none.
pub fn atof(s: &[u8]) -> f64 {
    let mut i = 0;
    while i < s.len() && s[i].is_ascii_whitespace() {
        i += 1;
    }
    let start = i;
    if i < s.len() && (s[i] == b'+' || s[i] == b'-') {
        i += 1;
    }
    let neg = i > start && s[start] == b'-';
    let digits_start = i;
    while i < s.len() && s[i].is_ascii_digit() {
        i += 1;
    }
    let mut ndigits = i - digits_start;
    if i < s.len() && s[i] == b'.' {
        i += 1;
        let f = i;
        while i < s.len() && s[i].is_ascii_digit() {
            i += 1;
        }
        ndigits += i - f;
    }
    if ndigits == 0 {
        let rest = &s[digits_start..];
        let lower =
            |n: usize| -> Vec<u8> { rest.iter().take(n).map(u8::to_ascii_lowercase).collect() };
        let sign = if neg { -1.0 } else { 1.0 };
        if lower(3) == b"inf" {
            return sign * f64::INFINITY;
        }
        if lower(3) == b"nan" {
            return if neg { -f64::NAN } else { f64::NAN };
        }
        return 0.0;
    }
    if i < s.len() && (s[i] == b'e' || s[i] == b'E') {
        let mut j = i + 1;
        if j < s.len() && (s[j] == b'+' || s[j] == b'-') {
            j += 1;
        }
        let d = j;
        while j < s.len() && s[j].is_ascii_digit() {
            j += 1;
        }
        if j > d {
            i = j;
        }
    }
    // The prefix is ASCII by construction.
    std::str::from_utf8(&s[start..i])
        .ok()
        .and_then(|t| t.parse::<f64>().ok())
        .unwrap_or(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atof_reads_longest_prefix() {
        assert_eq!(atof(b"  12.5abc"), 12.5);
        assert_eq!(atof(b"-3e2,"), -300.0);
        assert_eq!(atof(b"1e"), 1.0);
        assert_eq!(atof(b"abc"), 0.0);
        assert_eq!(atof(b".5"), 0.5);
        assert!(atof(b"-inf").is_infinite());
    }
}
