//! The photon map file as Radiance 6.0a's mkpmap writes it (format version `3.1k`: the
//! in-core kd-tree build, RGBE photon flux, no primary hit points or directions), read into
//! flat arrays that keep the file's photon order, which is the balanced kd-tree itself.
//!
//! Layout after the text header (whose `FORMAT=` names the map type): the version string
//! with its NUL, the photon count (8-byte big-endian integer), the average flux (3 portable
//! floats), min and max position interleaved per axis (6), the centre of gravity (3), the
//! mean squared distance to it (1), the primary ray count (4-byte integer) and that many
//! 2-byte source indices, then per photon: position (3 floats), normal (3 signed bytes),
//! flux (RGBE, 4 bytes), primary index (4 bytes), flags (1 byte: kd-tree axis in bits 0-1,
//! caustic in bit 2). A portable float is a 4-byte signed mantissa over 2^31-1 and a
//! signed exponent byte (Radiance's portio.c).

use std::fmt;

/// The six photon map types of Radiance (pmaptype.h), in its order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PmapType {
    Global,
    PreComp,
    Caustic,
    Volume,
    Direct,
    Contrib,
}

impl PmapType {
    /// Every type, in Radiance's order (the index of a photon map slot).
    pub const ALL: [PmapType; 6] = [
        PmapType::Global,
        PmapType::PreComp,
        PmapType::Caustic,
        PmapType::Volume,
        PmapType::Direct,
        PmapType::Contrib,
    ];

    /// The name 6.0a's messages use ("multiple global photon maps, ...").
    pub fn name(self) -> &'static str {
        match self {
            PmapType::Global => "global",
            PmapType::PreComp => "precomp",
            PmapType::Caustic => "caustic",
            PmapType::Volume => "volume",
            PmapType::Direct => "direct",
            PmapType::Contrib => "contrib",
        }
    }

    /// The `FORMAT=` value of a kd-tree photon map of this type.
    pub fn format(self) -> &'static str {
        match self {
            PmapType::Global => "Radiance_Global_kdT_Photon_Map",
            PmapType::PreComp => "Radiance_PreComp_kdT_Photon_Map",
            PmapType::Caustic => "Radiance_Caustic_kdT_Photon_Map",
            PmapType::Volume => "Radiance_Volume_kdT_Photon_Map",
            PmapType::Direct => "Radiance_Direct_kdT_Photon_Map",
            PmapType::Contrib => "Radiance_Contrib_kdT_Photon_Map",
        }
    }

    /// The slot index (Radiance's PhotonMapType value).
    pub fn index(self) -> usize {
        self as usize
    }
}

/// The binary format version this reader accepts (pmapio.h: major 3.1, kd-tree "k", RGBE
/// flux, no primary positions or directions), as 6.0a's mkpmap writes it.
pub const FILE_VERSION: &str = "3.1k";

/// Bytes of one photon record in a `3.1k` file.
pub const PHOTON_BYTES: usize = 3 * 5 + 3 + 4 + 4 + 1;

/// The glob 6.0a's loader matches the header's format against.
const FORMAT_GLOB: &str = "Radiance_*_Photon_Map";

/// header.c's line buffer (MAXLINE) and format buffer (MAXFMTLEN).
const MAXLINE: usize = 2048;
const MAXFMTLEN: usize = 64;

/// One kd-tree node as the search reads it: 16 bytes, so four share a cache line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhotonNode {
    /// Photon position (single precision, as stored).
    pub pos: [f32; 3],
    /// Surface normal times 127 (the incident direction for volume photons).
    pub norm: [i8; 3],
    /// The file's flag byte: splitting axis in bits 0-1, caustic in bit 2.
    pub flags: u8,
}

impl PhotonNode {
    /// The kd-tree splitting axis of this node.
    pub fn axis(&self) -> usize {
        (self.flags & 3) as usize
    }

    /// Whether the photon was specularly scattered before it was stored.
    pub fn caustic(&self) -> bool {
        self.flags & 4 != 0
    }
}

/// A photon map read from a file: the statistics of its header and its photons in flat
/// arrays in kd-tree order (node `i`, 1-based, has children `2i` and `2i + 1`).
#[derive(Debug, Clone)]
pub struct PhotonMap {
    pub kind: PmapType,
    /// The file it was read from, for messages.
    pub file: String,
    /// Average photon flux.
    pub avg_flux: [f32; 3],
    pub min_pos: [f32; 3],
    pub max_pos: [f32; 3],
    /// Centre of gravity of the photon positions.
    pub cog: [f32; 3],
    /// Mean squared distance of the photons to the centre of gravity (its search radius
    /// scale).
    pub cog_dist: f32,
    /// Emitting light source index of each primary ray (contribution maps).
    pub primary_src: Vec<i16>,
    pub nodes: Vec<PhotonNode>,
    /// Photon flux, decoded from RGBE as colr_color does.
    pub flux: Vec<[f32; 3]>,
    /// Index of each photon's primary ray.
    pub primary: Vec<u32>,
}

impl PhotonMap {
    pub fn num_photons(&self) -> usize {
        self.nodes.len()
    }
}

/// Why a photon map file could not be read, worded as 6.0a's loader words it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum PmapError {
    /// The file cannot be opened (6.0a: a system error with the OS reason).
    Open { file: String, reason: String },
    /// The header has no format matching `Radiance_*_Photon_Map`.
    UnknownFormat { file: String },
    /// The format matches the glob but names no kd-tree photon map type (an out-of-core
    /// map among them).
    UnknownType { file: String },
    /// The binary version is not `3.1k`.
    Version { file: String, found: String },
    /// The file ends before its photons do (6.0a: a system error).
    Truncated { file: String },
    /// The header counts no photons.
    Empty { file: String },
    /// A photon record that cannot be a kd-tree node.
    BadRecord {
        file: String,
        photon: usize,
        what: &'static str,
    },
}

impl PmapError {
    /// Whether 6.0a reports it as a system error (`rtrace: system - ...`, exit status 2)
    /// rather than a user error (`fatal`, status 1).
    pub fn is_system(&self) -> bool {
        matches!(self, PmapError::Open { .. } | PmapError::Truncated { .. })
    }
}

impl fmt::Display for PmapError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PmapError::Open { file, reason } => {
                write!(f, "can't open photon map file {file}: {reason}")
            }
            PmapError::UnknownFormat { file } => {
                write!(f, "photon map file {file} has unknown format {FORMAT_GLOB}")
            }
            PmapError::UnknownType { file } => {
                write!(f, "file {file} contains an unknown photon map type")
            }
            // 6.0a's message names neither the file nor the version; the version is ours.
            PmapError::Version { file, found } => write!(
                f,
                "incompatible photon map file format ({file}: version {found:?}, expected {FILE_VERSION:?})"
            ),
            // 6.0a appends errno's text, "No such file or directory" left over from its
            // search for the file; the reason here is what happened.
            PmapError::Truncated { file } => {
                write!(f, "error reading photon map file {file}: unexpected end of file")
            }
            PmapError::Empty { file } => write!(f, "photon map file {file} holds no photons"),
            PmapError::BadRecord { file, photon, what } => {
                write!(f, "photon map file {file}: photon {photon}: {what}")
            }
        }
    }
}

impl std::error::Error for PmapError {}

/// Read a photon map file.
pub fn load(path: &str) -> Result<PhotonMap, PmapError> {
    let data = std::fs::read(path).map_err(|e| PmapError::Open {
        file: path.to_string(),
        reason: os_reason(&e),
    })?;
    parse(&data, path)
}

/// The OS's text for an I/O error, without Rust's " (os error N)" suffix (as strerror).
fn os_reason(e: &std::io::Error) -> String {
    let s = e.to_string();
    match s.find(" (os error") {
        Some(i) => s[..i].to_string(),
        None => s,
    }
}

struct Cursor<'a> {
    data: &'a [u8],
    at: usize,
}

impl Cursor<'_> {
    fn byte(&mut self) -> Option<u8> {
        let b = *self.data.get(self.at)?;
        self.at += 1;
        Some(b)
    }

    /// portio.c getint: big-endian, sign-extended from the first byte.
    fn int(&mut self, size: usize) -> Option<i64> {
        let first = self.byte()?;
        let mut r = first as i8 as i64;
        for _ in 1..size {
            r = (r << 8) | self.byte()? as i64;
        }
        Some(r)
    }

    /// portio.c getflt, rounded to single precision as the loader stores it.
    fn flt(&mut self) -> Option<f32> {
        let l = self.int(4)?;
        let e = self.int(1)?;
        if l == 0 {
            return Some(0.0);
        }
        let d = (l as f64 + if l < 0 { -0.5 } else { 0.5 }) * (1.0 / 2147483647.0);
        Some(ldexp(d, e as i32) as f32)
    }
}

fn ldexp(x: f64, e: i32) -> f64 {
    // exact for the exponent range of a signed byte
    x * 2f64.powi(e)
}

/// Radiance's colr_color: RGBE to floats (the +0.5 centres each mantissa step).
fn colr_color(c: [u8; 4]) -> [f32; 3] {
    if c[3] == 0 {
        return [0.0; 3];
    }
    let f = ldexp(1.0, c[3] as i32 - (128 + 8));
    [
        ((c[0] as f64 + 0.5) * f) as f32,
        ((c[1] as f64 + 0.5) * f) as f32,
        ((c[2] as f64 + 0.5) * f) as f32,
    ]
}

/// header.c's formatval on one header line: the format word after `FORMAT=`.
fn format_value(line: &[u8]) -> Option<&[u8]> {
    let rest = line.strip_prefix(b"FORMAT=")?;
    let start = rest.iter().position(|b| !b.is_ascii_whitespace())?;
    let rest = &rest[start..];
    let end = rest
        .iter()
        .position(|b| b.is_ascii_whitespace())
        .unwrap_or(rest.len())
        .min(MAXFMTLEN - 1);
    Some(&rest[..end])
}

/// Skip the text header as getheader does and return the last FORMAT= value (None if the
/// header is malformed or has none) and the offset of the binary part.
fn read_header(data: &[u8]) -> (Option<Vec<u8>>, Option<usize>) {
    // getheader: a header must start with a printable character
    match data.first() {
        Some(&c) if (0x20..0x7f).contains(&c) => {}
        _ => return (None, None),
    }
    let mut at = 0;
    let mut format = None;
    loop {
        if at >= data.len() {
            return (None, None);
        }
        // fgets of at most MAXLINE-1 bytes
        let limit = (at + MAXLINE - 1).min(data.len());
        let end = match data[at..limit].iter().position(|&b| b == b'\n') {
            Some(i) => at + i + 1,
            None => limit,
        };
        let line = &data[at..end];
        at = end;
        let first = usize::from(line.first() == Some(&b'\r'));
        if line.get(first) == Some(&b'\n') {
            return (format, Some(at));
        }
        if let Some(v) = format_value(line) {
            format = Some(v.to_vec());
        }
    }
}

/// Radiance's globmatch for the one glob used here: `*` matches any run, `?` one byte.
fn glob_match(pat: &[u8], s: &[u8]) -> bool {
    match pat.split_first() {
        None => s.is_empty(),
        Some((b'*', rest)) => (0..=s.len()).any(|i| glob_match(rest, &s[i..])),
        Some((b'?', rest)) => !s.is_empty() && glob_match(rest, &s[1..]),
        Some((c, rest)) => s.first() == Some(c) && glob_match(rest, &s[1..]),
    }
}

/// Parse the bytes of a photon map file (`file` names it in messages).
pub fn parse(data: &[u8], file: &str) -> Result<PhotonMap, PmapError> {
    let fname = || file.to_string();
    let (format, body) = read_header(data);
    let (Some(format), Some(body)) = (format, body) else {
        return Err(PmapError::UnknownFormat { file: fname() });
    };
    if !glob_match(FORMAT_GLOB.as_bytes(), &format) {
        return Err(PmapError::UnknownFormat { file: fname() });
    }
    let kind = PmapType::ALL
        .into_iter()
        .find(|t| t.format().as_bytes() == format.as_slice())
        .ok_or(PmapError::UnknownType { file: fname() })?;
    let truncated = || PmapError::Truncated { file: fname() };
    let mut c = Cursor { data, at: body };
    // getstr: up to and including the NUL
    let version = match data[body..].iter().position(|&b| b == 0) {
        Some(n) => {
            c.at = body + n + 1;
            String::from_utf8_lossy(&data[body..body + n]).into_owned()
        }
        // getstr reaching the end of the file (6.0a then crashes on the missing string)
        None => return Err(truncated()),
    };
    if version != FILE_VERSION {
        return Err(PmapError::Version {
            file: fname(),
            found: version,
        });
    }
    let count = c.int(8).ok_or_else(truncated)?;
    // average flux 3, min/max interleaved 6, centre of gravity 3, its mean squared distance 1
    let mut f = [0f32; 13];
    for v in f.iter_mut() {
        *v = c.flt().ok_or_else(truncated)?;
    }
    let nprim = c.int(4).ok_or_else(truncated)? as u32 as usize;
    if nprim > (data.len() - c.at) / 2 {
        return Err(truncated());
    }
    let mut primary_src = Vec::with_capacity(nprim);
    for _ in 0..nprim {
        primary_src.push(c.int(2).ok_or_else(truncated)? as i16);
    }
    if count == 0 {
        return Err(PmapError::Empty { file: fname() });
    }
    // the count as an unsigned long, bounded by the bytes there are before allocating
    let left = (data.len() - c.at) / PHOTON_BYTES;
    if count < 0 || count as u64 > left as u64 {
        return Err(truncated());
    }
    let n = count as usize;
    let mut nodes = Vec::with_capacity(n);
    let mut flux = Vec::with_capacity(n);
    let mut primary = Vec::with_capacity(n);
    for i in 0..n {
        let pos = [
            c.flt().ok_or_else(truncated)?,
            c.flt().ok_or_else(truncated)?,
            c.flt().ok_or_else(truncated)?,
        ];
        let rec = &data[c.at..c.at + 12];
        c.at += 12;
        let norm = [rec[0] as i8, rec[1] as i8, rec[2] as i8];
        let colr = [rec[3], rec[4], rec[5], rec[6]];
        let prim = u32::from_be_bytes([rec[7], rec[8], rec[9], rec[10]]);
        let flags = rec[11];
        if flags & 3 == 3 {
            return Err(PmapError::BadRecord {
                file: fname(),
                photon: i,
                what: "kd-tree splitting axis 3",
            });
        }
        if !pos.iter().all(|x| x.is_finite()) {
            return Err(PmapError::BadRecord {
                file: fname(),
                photon: i,
                what: "position not finite",
            });
        }
        if kind == PmapType::Contrib && prim as usize >= nprim {
            return Err(PmapError::BadRecord {
                file: fname(),
                photon: i,
                what: "primary ray index beyond the primaries",
            });
        }
        nodes.push(PhotonNode { pos, norm, flags });
        flux.push(colr_color(colr));
        primary.push(prim);
    }
    Ok(PhotonMap {
        kind,
        file: fname(),
        avg_flux: [f[0], f[1], f[2]],
        min_pos: [f[3], f[5], f[7]],
        max_pos: [f[4], f[6], f[8]],
        cog: [f[9], f[10], f[11]],
        cog_dist: f[12],
        primary_src,
        nodes,
        flux,
        primary,
    })
}
