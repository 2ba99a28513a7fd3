//! radcompare's header variables: what it learns from each input's header, and the hash
//! table (Radiance's lookup.c) whose iteration order decides which difference is reported.

use super::*;

/// Radiance lookup.c's string hash permutation (a fixed permutation of 0..256).
pub(super) const SHUFFLE: [u8; 256] = [
    0, 157, 58, 215, 116, 17, 174, 75, 232, 133, 34, 191, 92, 249, 150, 51, 208, 109, 10, 167, 68,
    225, 126, 27, 184, 85, 242, 143, 44, 201, 102, 3, 160, 61, 218, 119, 20, 177, 78, 235, 136, 37,
    194, 95, 252, 153, 54, 211, 112, 13, 170, 71, 228, 129, 30, 187, 88, 245, 146, 47, 204, 105, 6,
    163, 64, 221, 122, 23, 180, 81, 238, 139, 40, 197, 98, 255, 156, 57, 214, 115, 16, 173, 74,
    231, 132, 33, 190, 91, 248, 149, 50, 207, 108, 9, 166, 67, 224, 125, 26, 183, 84, 241, 142, 43,
    200, 101, 2, 159, 60, 217, 118, 19, 176, 77, 234, 135, 36, 193, 94, 251, 152, 53, 210, 111, 12,
    169, 70, 227, 128, 29, 186, 87, 244, 145, 46, 203, 104, 5, 162, 63, 220, 121, 22, 179, 80, 237,
    138, 39, 196, 97, 254, 155, 56, 213, 114, 15, 172, 73, 230, 131, 32, 189, 90, 247, 148, 49,
    206, 107, 8, 165, 66, 223, 124, 25, 182, 83, 240, 141, 42, 199, 100, 1, 158, 59, 216, 117, 18,
    175, 76, 233, 134, 35, 192, 93, 250, 151, 52, 209, 110, 11, 168, 69, 226, 127, 28, 185, 86,
    243, 144, 45, 202, 103, 4, 161, 62, 219, 120, 21, 178, 79, 236, 137, 38, 195, 96, 253, 154, 55,
    212, 113, 14, 171, 72, 229, 130, 31, 188, 89, 246, 147, 48, 205, 106, 7, 164, 65, 222, 123, 24,
    181, 82, 239, 140, 41, 198, 99,
];

/// The hash table radcompare keeps header variables in (Radiance's lookup.c): what
/// matters here is its iteration order, which decides which difference is reported.
#[derive(Debug, Clone, Default)]
pub(super) struct VarTable {
    pub(super) slots: Vec<Option<(u64, String, String)>>,
}

pub(super) fn lu_shash(s: &str) -> u64 {
    let mut h: u64 = 0;
    let mut i: u32 = 0;
    for &c in s.as_bytes() {
        i += 11;
        h ^= (SHUFFLE[c as usize] as u64) << (i & 0xf);
    }
    h
}

pub(super) fn lu_size(nel: usize) -> usize {
    const SIZES: [usize; 19] = [
        31, 61, 127, 251, 509, 1021, 2039, 4093, 8191, 16381, 32749, 65521, 131071, 262139, 524287,
        1048573, 2097143, 4194301, 8388593,
    ];
    let nel = nel + (nel >> 1);
    SIZES
        .iter()
        .copied()
        .find(|&s| s > nel)
        .unwrap_or(nel * 2 + 1)
}

impl VarTable {
    /// lu_find: the slot holding `key`, or the empty slot where it would go.
    pub(super) fn find(&mut self, key: &str) -> usize {
        if self.slots.is_empty() {
            self.slots = vec![None; lu_size(1)];
        }
        let h = lu_shash(key);
        loop {
            let tsiz = self.slots.len();
            let mut ndx = (h % tsiz as u64) as usize;
            let mut n = 1;
            for _ in 0..tsiz {
                match &self.slots[ndx] {
                    None => return ndx,
                    Some((hv, k, _)) if *hv == h && k == key => return ndx,
                    _ => {}
                }
                ndx += n;
                if ndx >= tsiz {
                    ndx %= tsiz;
                }
                n += 2;
            }
            // Full: grow and re-insert from the last slot down, as lu_find does.
            let old = std::mem::take(&mut self.slots);
            self.slots = vec![None; lu_size(tsiz + 1)];
            for e in old.into_iter().rev().flatten() {
                let k = e.1.clone();
                let i = self.find(&k);
                self.slots[i] = Some(e);
            }
        }
    }

    pub(super) fn get(&self, key: &str) -> Option<&str> {
        self.slots
            .iter()
            .flatten()
            .find(|(_, k, _)| k == key)
            .map(|(_, _, v)| v.as_str())
    }

    pub(super) fn set(&mut self, key: &str, f: impl FnOnce(Option<&str>) -> String) {
        let i = self.find(key);
        let v = f(self.slots[i].as_ref().map(|e| e.2.as_str()));
        self.slots[i] = Some((lu_shash(key), key.to_string(), v));
    }

    /// lu_doall order: from the last slot to the first.
    pub(super) fn in_order(&self) -> Vec<(String, String)> {
        self.slots
            .iter()
            .rev()
            .flatten()
            .map(|(_, k, v)| (k.clone(), v.clone()))
            .collect()
    }

    pub(super) fn len(&self) -> usize {
        self.slots.iter().flatten().count()
    }
}

/// Header variables ignored by radcompare.
pub(super) const IGNORED_KEYS: [&str; 5] = ["SOFTWARE", "CAPDATE", "GMT", "FRAME", "TILED"];

/// What radcompare learns from one input's header.
#[derive(Debug, Clone, Default)]
pub(super) struct HeaderInfo {
    /// Variables as radcompare's lookup table holds them.
    pub(super) vars: VarTable,
    /// Header lines counted as radcompare counts them (magic and blank line included).
    pub(super) lines: usize,
    pub(super) swap: bool,
    pub(super) has_header: bool,
    /// Offset of the data after the header.
    pub(super) data_start: usize,
    pub(super) id_warning: Option<String>,
}

impl HeaderInfo {
    pub(super) fn get(&self, k: &str) -> Option<&str> {
        self.vars.get(k)
    }

    /// radcompare's `setheadvar` on one line.
    pub(super) fn take(&mut self, line: &[u8]) {
        self.lines += 1;
        if !line.first().is_some_and(|c| c.is_ascii_alphabetic()) {
            return;
        }
        if let Some(be) = big_endian_value(line) {
            // Little-endian host: big-endian data must be swapped.
            if be {
                self.swap = true;
            }
            return;
        }
        let text = String::from_utf8_lossy(line);
        let kend = text
            .find(|c: char| c.is_ascii_whitespace() || c == '=')
            .unwrap_or(text.len());
        let key = &text[..kend];
        let rest = text[kend..].trim_start_matches(|c: char| c.is_ascii_whitespace());
        let Some(val) = rest.strip_prefix('=') else {
            return;
        };
        let val = val.trim_start_matches(|c: char| c.is_ascii_whitespace());
        if val.is_empty() || IGNORED_KEYS.contains(&key) {
            return;
        }
        let val = val
            .trim_end_matches(|c: char| c.is_ascii_whitespace())
            .to_string();
        self.vars.set(key, |old| match old {
            // radcompare multiplies exposures, printing the product with %.6e.
            Some(o) if key == "EXPOSURE" => {
                rad_cli::cfmt::fmt_e(cnum::atof(o) * cnum::atof(&val), 6)
            }
            _ => val,
        });
    }
}
