//! Numbers as the falsecolor script passes them between its stages as text: its legend
//! digit truncation. The printing (Perl's stringification, pextrem's `%.2e`) is
//! `rad_cli::cfmt`; reading them back as pcompos and pcomb do (C's `atoi`/`atof`) is
//! `rad_cli::cnum`.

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
}
