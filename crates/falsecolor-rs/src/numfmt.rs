//! Numbers as the falsecolor script passes them between its stages as text: its legend
//! digit truncation and C's `atoi`/`atof` (how pcompos and pcomb read them back). The
//! printing (Perl's stringification, pextrem's `%.2e`) is `rad_cli::cfmt`.

/// The script's `s/(\.[0-9]{d})[0-9]*/$1/`: keep `digits` decimals after the first
/// point that has at least that many, drop the digits after them (no rounding). With
/// `-d 0` the point itself stays, as the regular expression leaves it.
pub fn truncate_decimals(s: &str, digits: usize) -> String {
    let b = s.as_bytes();
    for (i, &c) in b.iter().enumerate() {
        if c != b'.' {
            continue;
        }
        let run = b[i + 1..].iter().take_while(|c| c.is_ascii_digit()).count();
        if run >= digits {
            let keep = i + 1 + digits;
            let skip = i + 1 + run;
            return format!("{}{}", &s[..keep], &s[skip..]);
        }
    }
    s.to_string()
}

/// C's `atoi`: optional blanks and sign, then as many digits as there are (0 if none).
pub fn atoi(s: &str) -> i64 {
    let t = s.trim_start();
    let (neg, t) = match t.as_bytes().first() {
        Some(b'-') => (true, &t[1..]),
        Some(b'+') => (false, &t[1..]),
        _ => (false, t),
    };
    let mut n: i64 = 0;
    for c in t.bytes().take_while(|c| c.is_ascii_digit()) {
        n = n.saturating_mul(10).saturating_add((c - b'0') as i64);
    }
    if neg {
        -n
    } else {
        n
    }
}

/// C's `atof` on the longest numeric prefix (0 if there is none).
pub fn atof(s: &str) -> f64 {
    let t = s.trim_start();
    let b = t.as_bytes();
    let mut end = 0;
    if matches!(b.first(), Some(b'-') | Some(b'+')) {
        end = 1;
    }
    let digits = |from: usize| b[from..].iter().take_while(|c| c.is_ascii_digit()).count();
    let int = digits(end);
    end += int;
    let mut frac = 0;
    if b.get(end) == Some(&b'.') {
        frac = digits(end + 1);
        if int + frac > 0 {
            end += 1 + frac;
        }
    }
    if int + frac == 0 {
        return 0.0;
    }
    if matches!(b.get(end), Some(b'e') | Some(b'E')) {
        let mut e = end + 1;
        if matches!(b.get(e), Some(b'-') | Some(b'+')) {
            e += 1;
        }
        let ed = digits(e);
        if ed > 0 {
            end = e + ed;
        }
    }
    t[..end].parse().unwrap_or(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn legend_numbers_are_truncated_not_rounded() {
        assert_eq!(truncate_decimals("316.227766016838", 3), "316.227");
        assert_eq!(truncate_decimals("3.16227766016838e-05", 3), "3.162e-05");
        assert_eq!(truncate_decimals("12.5", 3), "12.5");
        assert_eq!(truncate_decimals("316.227766016838", 0), "316.");
        assert_eq!(truncate_decimals("1000", 3), "1000");
    }

    #[test]
    fn c_conversions() {
        assert_eq!(atoi("212.5"), 212);
        assert_eq!(atoi("-12"), -12);
        assert_eq!(atoi("x"), 0);
        assert_eq!(atof(" 2.5e-3xyz"), 2.5e-3);
        assert_eq!(atof("1e"), 1.0);
    }
}
