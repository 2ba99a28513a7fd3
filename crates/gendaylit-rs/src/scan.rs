//! The few C `fscanf` directives epw2wea reads an EPW file with, as glibc executes them
//! (a failed directive ends the call and leaves the variable as it was; literal
//! characters do not skip white space, conversions other than `%[` do), so that the
//! drop-in reads a damaged file the same way the reference does.

/// A byte stream read the way `fscanf` reads it, counting lines for messages.
pub struct Scanner<'a> {
    bytes: &'a [u8],
    pos: usize,
    /// Lines counted up to `counted` (kept so `line` stays cheap on a year of records).
    counted: std::cell::Cell<(usize, usize)>,
}

/// How one directive went.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Step {
    Done,
    /// Nothing matched; the call stops.
    Mismatch,
    /// The input ended before anything was read; the call returns EOF if nothing was
    /// converted yet.
    End,
}

fn is_space(b: u8) -> bool {
    rad_cli::cnum::is_c_space(b)
}

impl<'a> Scanner<'a> {
    pub fn new(bytes: &'a [u8]) -> Self {
        Scanner {
            bytes,
            pos: 0,
            counted: std::cell::Cell::new((0, 1)),
        }
    }

    /// The 1-based line of the next unread byte.
    pub fn line(&self) -> usize {
        let (at, line) = self.counted.get();
        let (from, base) = if at <= self.pos { (at, line) } else { (0, 1) };
        let line = base
            + self.bytes[from..self.pos]
                .iter()
                .filter(|&&b| b == b'\n')
                .count();
        self.counted.set((self.pos, line));
        line
    }

    /// The bytes from `start` to the next unread byte.
    pub fn since(&self, start: usize) -> &'a [u8] {
        &self.bytes[start.min(self.pos)..self.pos]
    }

    /// The position of the next unread byte.
    pub fn pos(&self) -> usize {
        self.pos
    }

    pub fn at_end(&self) -> bool {
        self.pos >= self.bytes.len()
    }

    fn skip_space(&mut self) {
        while self.pos < self.bytes.len() && is_space(self.bytes[self.pos]) {
            self.pos += 1;
        }
    }

    /// A literal character of the format.
    pub fn literal(&mut self, c: u8) -> Step {
        match self.bytes.get(self.pos) {
            None => Step::End,
            Some(&b) if b == c => {
                self.pos += 1;
                Step::Done
            }
            Some(_) => Step::Mismatch,
        }
    }

    /// `%[...]`: at least one byte for which `accept` holds (no white space skipped).
    pub fn set(&mut self, accept: impl Fn(u8) -> bool) -> Result<&'a [u8], Step> {
        let start = self.pos;
        if start >= self.bytes.len() {
            return Err(Step::End);
        }
        while self.pos < self.bytes.len() && accept(self.bytes[self.pos]) {
            self.pos += 1;
        }
        if self.pos == start {
            Err(Step::Mismatch)
        } else {
            Ok(&self.bytes[start..self.pos])
        }
    }

    /// `%s`: white space skipped, then a word.
    pub fn word(&mut self) -> Result<&'a [u8], Step> {
        self.skip_space();
        self.set(|b| !is_space(b))
    }

    /// `%d`: white space skipped, an optional sign and decimal digits (a lone sign is
    /// consumed and fails, as in glibc).
    pub fn int(&mut self) -> Result<i32, Step> {
        self.skip_space();
        if self.at_end() {
            return Err(Step::End);
        }
        let start = self.pos;
        if matches!(self.bytes[self.pos], b'+' | b'-') {
            self.pos += 1;
        }
        let digits = self.pos;
        while self.pos < self.bytes.len() && self.bytes[self.pos].is_ascii_digit() {
            self.pos += 1;
        }
        if self.pos == digits {
            return Err(Step::Mismatch);
        }
        // glibc stores the value modulo 2^32 on overflow of an int conversion.
        let text = &self.bytes[start..self.pos];
        Ok(rad_cli::cnum::atol(text) as i32)
    }

    /// `%f`: white space skipped, a decimal number (strtof's syntax, without hexadecimal),
    /// rounded once to a C float.
    pub fn float(&mut self) -> Result<f32, Step> {
        self.skip_space();
        if self.at_end() {
            return Err(Step::End);
        }
        let rest = &self.bytes[self.pos..];
        let n = rad_cli::cnum::fskip(rest).unwrap_or(0);
        let n = if n > 0 {
            n
        } else {
            // inf, infinity, nan
            let lower: Vec<u8> = rest.iter().take(9).map(u8::to_ascii_lowercase).collect();
            let sign = usize::from(matches!(lower.first(), Some(b'+' | b'-')));
            let body = &lower[sign..];
            if body.starts_with(b"infinity") {
                sign + 8
            } else if body.starts_with(b"inf") || body.starts_with(b"nan") {
                sign + 3
            } else {
                return Err(Step::Mismatch);
            }
        };
        let text = std::str::from_utf8(&rest[..n]).map_err(|_| Step::Mismatch)?;
        self.pos += n;
        text.parse::<f32>().map_err(|_| Step::Mismatch)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_empty_field_leaves_the_comma_for_the_next_directive() {
        let mut s = Scanner::new(b",,X,");
        assert_eq!(s.literal(b','), Step::Done);
        assert_eq!(s.set(|b| b != b','), Err(Step::Mismatch));
        assert_eq!(s.literal(b','), Step::Done);
        assert_eq!(s.set(|b| b != b','), Ok(&b"X"[..]));
    }

    #[test]
    fn numbers_read_as_c_reads_them() {
        let mut s = Scanner::new(b" -0.00,1e3x, 12,");
        assert_eq!(s.float().map(f32::to_bits), Ok((-0.0f32).to_bits()));
        assert_eq!(s.literal(b','), Step::Done);
        assert_eq!(s.float(), Ok(1000.0));
        assert_eq!(s.literal(b','), Step::Mismatch);
        s.set(|b| b != b',').unwrap();
        s.literal(b',');
        assert_eq!(s.int(), Ok(12));
    }
}
