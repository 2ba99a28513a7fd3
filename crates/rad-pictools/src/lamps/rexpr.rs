//! Radiance's grep-style pattern matcher (src/common/rexpr.c: ecompile, eindex), which
//! lamp.tab's patterns are read with: `.` `*` `[...]` `[^...]` `^` `$`, `\<` `\>` word
//! edges, `\c` a literal, and letters matched without regard to case.
//!
//! The pattern is compiled into rexpr.c's byte code and interpreted over NUL-terminated
//! bytes as rexpr.c does, quirks included (a `*` after `\<` makes it a `\>`; the first
//! position of a subject skips a leading `\<` test; a `$` not at the end and a leading
//! `*` are literals; C's signed `char` in class ranges), so that a lamp type matches the
//! same entry as in 6.0a's pfilt -t.

/// rexpr.c's op codes (a STAR variant has the low bit set).
const CCHR: u8 = 2;
const CDOT: u8 = 4;
const CCL: u8 = 6;
const NCCL: u8 = 8;
const CDOL: u8 = 10;
const CEOF: u8 = 11;
const CBRC: u8 = 14;
const CLET: u8 = 15;
const STAR: u8 = 1;
/// rexpr.c's ESIZE: the compiled pattern's buffer.
const ESIZE: usize = 255;

/// A compiled pattern (rexpr.c's expbuf with its circf and iflag).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Pattern {
    code: Vec<u8>,
    /// Anchored at the subject's start (`^`).
    anchored: bool,
    /// Letters of either case match.
    ignore_case: bool,
}

/// The pattern does not compile (rexpr.c's ecompile returns -1): an unclosed class, a
/// trailing backslash, or a compiled pattern over 255 bytes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BadPattern;

/// C's isalpha/isalnum in the "C" locale (bytes above 127 are neither).
fn is_alpha(c: u8) -> bool {
    c.is_ascii_alphabetic()
}

fn is_word(c: u8) -> bool {
    c.is_ascii_alphanumeric() || c == b'_'
}

impl Pattern {
    /// ecompile(pattern, ignore_case, 0): the bytes up to the first NUL.
    pub fn compile(pattern: &[u8], ignore_case: bool) -> Result<Pattern, BadPattern> {
        let end = pattern
            .iter()
            .position(|&c| c == 0)
            .unwrap_or(pattern.len());
        let sp = &pattern[..end];
        let mut i = 0;
        let anchored = sp.first() == Some(&b'^');
        if anchored {
            i = 1;
        }
        let next = |i: &mut usize| -> u8 {
            let c = sp.get(*i).copied().unwrap_or(0);
            *i += 1;
            c
        };
        let mut ep: Vec<u8> = Vec::with_capacity(2 * sp.len() + 2);
        let mut lastep: Option<usize> = None;
        loop {
            if ep.len() >= ESIZE {
                return Err(BadPattern);
            }
            let c = next(&mut i);
            if c != b'*' {
                lastep = Some(ep.len());
            }
            match c {
                0 => {
                    ep.push(CEOF);
                    return Ok(Pattern {
                        code: ep,
                        anchored,
                        ignore_case,
                    });
                }
                b'.' => ep.push(CDOT),
                b'*' => match lastep {
                    // a leading `*` is a literal
                    None => ep.extend_from_slice(&[CCHR, c]),
                    // after a `\<` that added nothing, lastep is the next free slot,
                    // which the next op code overwrites
                    Some(l) => {
                        if let Some(op) = ep.get_mut(l) {
                            *op |= STAR;
                        }
                    }
                },
                b'$' if sp.get(i).is_none() => ep.push(CDOL),
                b'[' => {
                    let at = ep.len();
                    ep.extend_from_slice(&[CCL, 0]);
                    let mut count: u8 = 1;
                    let mut c = next(&mut i);
                    if c == b'^' {
                        c = next(&mut i);
                        ep[at] = NCCL;
                    }
                    loop {
                        ep.push(c);
                        count = count.wrapping_add(1);
                        if c == 0 || ep.len() >= ESIZE {
                            return Err(BadPattern);
                        }
                        c = next(&mut i);
                        if c == b']' {
                            break;
                        }
                    }
                    ep[at + 1] = count;
                }
                b'\\' => {
                    let c = next(&mut i);
                    match c {
                        0 => return Err(BadPattern),
                        b'<' => {
                            if ep.last() != Some(&CBRC) {
                                ep.push(CBRC);
                            }
                        }
                        b'>' => ep.push(CLET),
                        _ => ep.extend_from_slice(&[CCHR, c]),
                    }
                }
                _ => ep.extend_from_slice(&[CCHR, c]),
            }
        }
    }

    /// rexpr.c's `same`: equal, or the same letter in the other case.
    #[inline]
    fn same(&self, a: u8, b: u8) -> bool {
        a == b || (self.ignore_case && (a ^ b) == b' ' && is_alpha(a))
    }

    /// eindex: whether the pattern occurs in the NUL-terminated subject starting at
    /// `buf[start]`, as rexpr.c scans it. `buf` is the memory the C code would read:
    /// bytes past its end read as NUL, and the byte before `start` (a word edge's left
    /// side) is `buf[start - 1]`, or NUL at the buffer's start. An empty subject is, as in
    /// rexpr.c, followed into the bytes after its NUL.
    pub fn find_in(&self, buf: &[u8], start: usize) -> bool {
        let at = |p: usize| buf.get(p).copied().unwrap_or(0);
        let skip_brc = usize::from(self.code.first() == Some(&CBRC));
        if self.advance(buf, start, skip_brc) {
            return true;
        }
        if self.anchored {
            return false;
        }
        let mut sp = start;
        if self.code.first() == Some(&CCHR) {
            let c = self.code[1];
            loop {
                sp += 1;
                if at(sp) == 0 {
                    return false;
                }
                if self.same(at(sp), c) && self.advance(buf, sp, 0) {
                    return true;
                }
            }
        }
        loop {
            sp += 1;
            if at(sp) == 0 {
                return false;
            }
            if self.advance(buf, sp, 0) {
                return true;
            }
        }
    }

    /// rexpr.c's advance: the code from `ep` matches at `buf[lp]`.
    fn advance(&self, buf: &[u8], mut lp: usize, mut ep: usize) -> bool {
        let at = |p: usize| buf.get(p).copied().unwrap_or(0);
        let before = |p: usize| if p == 0 { 0 } else { at(p - 1) };
        let code = |p: usize| self.code.get(p).copied().unwrap_or(CEOF);
        loop {
            let op = code(ep);
            ep += 1;
            let curlp;
            match op {
                CCHR => {
                    if !self.same(code(ep), at(lp)) {
                        return false;
                    }
                    ep += 1;
                    lp += 1;
                    continue;
                }
                CDOT => {
                    let c = at(lp);
                    lp += 1;
                    if c != 0 {
                        continue;
                    }
                    return false;
                }
                CDOL => {
                    if at(lp) == 0 {
                        continue;
                    }
                    return false;
                }
                CEOF => return true,
                CCL | NCCL => {
                    let c = at(lp);
                    lp += 1;
                    if self.in_class(ep, c, op == CCL) {
                        ep += code(ep) as usize;
                        continue;
                    }
                    return false;
                }
                o if o == CDOT | STAR => {
                    curlp = lp;
                    loop {
                        let c = at(lp);
                        lp += 1;
                        if c == 0 {
                            break;
                        }
                    }
                }
                o if o == CCHR | STAR => {
                    curlp = lp;
                    while self.same(at(lp), code(ep)) {
                        lp += 1;
                    }
                    lp += 1;
                    ep += 1;
                }
                o if o == CCL | STAR || o == NCCL | STAR => {
                    curlp = lp;
                    let member = o == CCL | STAR;
                    loop {
                        let c = at(lp);
                        lp += 1;
                        if !self.in_class(ep, c, member) {
                            break;
                        }
                    }
                    ep += code(ep) as usize;
                }
                CBRC => {
                    if is_word(at(lp)) && !is_word(before(lp)) {
                        continue;
                    }
                    return false;
                }
                CLET => {
                    if !is_word(at(lp)) {
                        continue;
                    }
                    return false;
                }
                // rexpr.c prints "RE botch" and goes on; its compiler writes no other code
                _ => continue,
            }
            // star: the longest run first, then shorter ones
            loop {
                lp -= 1;
                if self.advance(buf, lp, ep) {
                    return true;
                }
                if lp <= curlp {
                    return false;
                }
            }
        }
    }

    /// rexpr.c's cclass: `c` (never NUL) in the class at `set` (its count first), with
    /// `a-z` ranges compared as C's signed chars.
    fn in_class(&self, set: usize, c: u8, member: bool) -> bool {
        if c == 0 {
            return false;
        }
        let code = |p: usize| self.code.get(p).copied().unwrap_or(0);
        let signed = |b: u8| b as i8;
        let mut n = code(set) as i8 as i32;
        let mut s = set + 1;
        loop {
            n -= 1;
            if n == 0 {
                return !member;
            }
            if n > 2 && code(s + 1) == b'-' {
                if signed(c) >= signed(code(s)) && signed(c) <= signed(code(s + 2)) {
                    return member;
                }
                s += 3;
                n -= 2;
            } else {
                let m = code(s);
                s += 1;
                if m == c {
                    return member;
                }
            }
            // a class count C reads as negative would loop through memory; ours ends
            if n < 0 {
                return !member;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn finds(pattern: &str, subject: &str) -> bool {
        let p = Pattern::compile(pattern.as_bytes(), true).unwrap();
        let mut buf = subject.as_bytes().to_vec();
        buf.push(0);
        p.find_in(&buf, 0)
    }

    #[test]
    fn lamp_tab_patterns_match_as_grep_without_case() {
        assert!(finds("cool[- ]white", "F40 Cool-White"));
        assert!(finds("cool[- ]white", "COOL WHITE"));
        assert!(!finds("cool[- ]white", "coolwhite"));
        assert!(finds("white\\>.*\\<fluor", "white 40W fluorescent"));
        assert!(!finds("white\\>.*\\<fluor", "whitefluor"));
        assert!(finds("\\<spot\\>", "par38 spot"));
        assert!(!finds("\\<spot\\>", "spotlight"));
        assert!(!finds("\\<spot\\>", "hotspot"));
        assert!(finds("\\<[EP]AR\\>", "60W PAR 38"));
        // a class compares bytes exactly, as rexpr.c's cclass (6.0a: "60W par 38" is an
        // unknown lamp type)
        assert!(!finds("\\<[EP]AR\\>", "60W par 38"));
        assert!(finds("^halogen", "Halogen 50W"));
        assert!(!finds("^halogen", "a halogen"));
        assert!(finds("W$", "50W"));
        assert!(!finds("W$", "50W lamp"));
        assert!(finds("a$b", "xa$b"));
        assert!(finds("*x", "a*x"));
        assert!(finds("[^a-c]z", "cdz"));
        assert!(!finds("[^a-c]z", "cz"));
        assert!(finds("", "anything"));
    }

    #[test]
    fn patterns_that_rexpr_refuses_are_refused() {
        assert_eq!(Pattern::compile(b"ab[cd", true), Err(BadPattern));
        assert_eq!(Pattern::compile(b"ab\\", true), Err(BadPattern));
        assert!(Pattern::compile(&[b'a'; 126], true).is_ok());
        assert_eq!(Pattern::compile(&[b'a'; 128], true), Err(BadPattern));
    }

    #[test]
    fn a_star_after_a_word_start_is_a_word_end() {
        // rexpr.c ORs STAR into the CBRC op code, which makes it CLET
        let p = Pattern::compile(b"a\\<*", true).unwrap();
        assert_eq!(p.code, vec![CCHR, b'a', CLET, CEOF]);
        assert!(finds("a\\<*", "ba "));
        assert!(!finds("a\\<*", "bab"));
    }
}
