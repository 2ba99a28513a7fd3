//! Writing a word (identifier or string argument) back as scene text so that the scene
//! reader ([`crate::scan`], Radiance's `fgetword` with quoted pieces joined as a shell
//! joins them) reads the same word again: Radiance's `fputword` quoting where that is
//! enough, and quoted pieces joined together where it is not (a word with white space and
//! both quote characters, which `fputword` cannot write).

use crate::scan::is_c_space;

/// Append `s` to `out` quoted so that it reads back as one word equal to `s`.
///
/// ```
/// let mut s = String::new();
/// rad_parse::quote::put_scene_word("porsche #1", &mut s);
/// assert_eq!(s, "\"porsche #1\"");
/// ```
pub fn put_scene_word(s: &str, out: &mut String) {
    let b = s.as_bytes();
    let has_space = b.iter().any(|&c| is_c_space(c));
    let has_dq = s.contains('"');
    let has_sq = s.contains('\'');
    // a leading `#` or `!` would read as a comment or a command where a primitive starts
    let lead = matches!(b.first(), Some(b'#' | b'!'));
    if !b.is_empty() && !has_space && !has_dq && !has_sq && !lead {
        out.push_str(s);
        return;
    }
    if !has_dq {
        out.push('"');
        out.push_str(s);
        out.push('"');
        return;
    }
    if !has_sq {
        out.push('\'');
        out.push_str(s);
        out.push('\'');
        return;
    }
    // both quote characters: double-quoted runs, each `"` single-quoted between them
    for (i, piece) in s.split('"').enumerate() {
        if i > 0 {
            out.push_str("'\"'");
        }
        if !piece.is_empty() {
            out.push('"');
            out.push_str(piece);
            out.push('"');
        }
    }
}

/// [`put_scene_word`] into a new string.
pub fn scene_word(s: &str) -> String {
    let mut out = String::new();
    put_scene_word(s, &mut out);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoted_words_read_back_unchanged() {
        // (a tab in an identifier is refused by the reader, as Radiance's readobj does)
        for w in [
            "plain",
            "porsche #1",
            "#hash",
            "!bang",
            "",
            "it's",
            "say \"hi\"",
            "a\"b'c d",
            "\"'",
            "x\ny",
        ] {
            let text = format!("void plastic {} 0 0 5 1 1 1 0 0\n", scene_word(w));
            let p = crate::parse_str(&text, "t").unwrap();
            assert_eq!(p[0].name, w, "{text}");
        }
    }
}
