//! Reading a BSDF from its XML text (bsdf.c SDloadFile, bsdf_t.c SDloadTre, bsdf_m.c
//! SDloadMtx): the WindowElement checks, the material's dimensions, tensor trees first and
//! Klems matrices when the data are not trees, the diffuse part taken out of each
//! component, and 6.0a's messages for what is wrong.

use crate::error::{BsdfError, ErrorKind};
use crate::klems::{Basis, Matrix, Side};
use crate::tree::{Tokens, Tree, TreeBsdf, TreeSide};
use crate::tree_colour::{subtract_min_rgb, UvTrees};
use crate::{Bsdf, Component, Df, Xy};
use roxmltree::Node;

/// The first child element named `name` (ezxml_child; names compared without namespace).
fn child<'a, 'i>(n: Node<'a, 'i>, name: &str) -> Option<Node<'a, 'i>> {
    n.children()
        .find(|c| c.is_element() && c.tag_name().name() == name)
}

/// Every child element named `name`, in order (ezxml's list of same-named siblings).
fn children<'a, 'i: 'a>(n: Node<'a, 'i>, name: &'a str) -> impl Iterator<Item = Node<'a, 'i>> + 'a {
    n.children()
        .filter(move |c| c.is_element() && c.tag_name().name() == name)
}

/// The element's character content (ezxml_txt: its text pieces joined), None if absent.
fn text(n: Option<Node>) -> Option<String> {
    let n = n?;
    let mut s = String::new();
    for c in n.children() {
        if let Some(t) = c.text().filter(|_| c.is_text()) {
            s.push_str(t);
        }
    }
    Some(s)
}

/// C's atof: the longest numeric prefix after leading space, 0 if none.
fn atof(s: &str) -> f64 {
    let s = s.trim_start();
    let b = s.as_bytes();
    let mut end = 0;
    let mut best = 0.0;
    for i in 1..=b.len().min(64) {
        if let Ok(v) = s[..i].parse::<f64>() {
            if s[..i]
                .bytes()
                .all(|c| c.is_ascii_digit() || b"+-.eE".contains(&c))
            {
                best = v;
                end = i;
            }
        }
    }
    let _ = end;
    best
}

/// Metres per unit (bsdf.c to_meters); None for a unit it does not know.
fn to_meters(unit: Option<&str>) -> Option<f64> {
    let Some(u) = unit else { return Some(1.0) };
    match u.to_ascii_lowercase().as_str() {
        "meter" => Some(1.0),
        "foot" => Some(0.3048),
        "inch" => Some(0.0254),
        "centimeter" => Some(0.01),
        "millimeter" => Some(0.001),
        _ => None,
    }
}

/// The BSDF's name as 6.0a derives it from the file name: the extension clipped
/// (bsdf.c SDclipName).
pub fn clip_name(fname: &str) -> String {
    let mut dot = None;
    for (i, c) in fname.char_indices() {
        if c == '.' {
            dot = Some(i);
        } else if c == '/' {
            dot = None;
        }
    }
    match dot {
        Some(d) if d >= 2 => fname[..d].to_string(),
        _ => fname.to_string(),
    }
}

/// Parse the XML text of a BSDF file; `path` is the file as found (in messages about its
/// syntax), `name` the BSDF's name (in the others).
pub fn parse(xml: &str, path: &str, name: &str) -> Result<Bsdf, BsdfError> {
    let opts = roxmltree::ParsingOptions {
        allow_dtd: true,
        ..Default::default()
    };
    let doc = roxmltree::Document::parse_with_options(xml, opts).map_err(|e| {
        BsdfError::format(format!(
            "BSDF \"{path}\" [error near line {}]: {e}",
            e.pos().row
        ))
    })?;
    let root = doc.root_element();
    if root.tag_name().name() != "WindowElement" {
        return Err(BsdfError::format(format!(
            "BSDF \"{name}\": top level node not 'WindowElement'"
        )));
    }
    if let Some(ft) = text(child(root, "FileType")) {
        if ft != "BSDF" {
            return Err(BsdfError::format(format!(
                "XML \"{name}\": wrong FileType (must be 'BSDF')"
            )));
        }
    }
    let Some(layer) = child(root, "Optical").and_then(|o| child(o, "Layer")) else {
        return Err(BsdfError::format(format!(
            "BSDF \"{name}\": no optical layers"
        )));
    };
    let mut sd = Bsdf::empty(name);
    load_geometry(&mut sd, layer)?;
    match load_tree(&mut sd, layer) {
        Err(e) if e.kind == ErrorKind::Support => load_matrix(&mut sd, layer)?,
        r => r?,
    }
    // components of no significance are dropped (bsdf.c SDloadFile)
    for df in [&mut sd.rf, &mut sd.rb, &mut sd.tf, &mut sd.tb] {
        if df.as_ref().is_some_and(|d| d.max_hemi <= 0.001) {
            *df = None;
        }
    }
    Ok(sd)
}

fn load_geometry(sd: &mut Bsdf, layer: Node) -> Result<(), BsdfError> {
    if let Some(m) = child(layer, "Material") {
        let mut unknown = None;
        for (k, tag) in ["Width", "Height", "Thickness"].iter().enumerate() {
            if let Some(n) = child(m, tag) {
                let unit = n.attribute("unit");
                let f = to_meters(unit).unwrap_or_else(|| {
                    unknown = unit.map(str::to_string);
                    -1.0
                });
                sd.dim[k] = atof(&text(Some(n)).unwrap_or_default()) * f;
            }
        }
        if sd.dim.iter().any(|&d| d < 0.0) {
            return Err(BsdfError::new(
                ErrorKind::Data,
                match unknown {
                    Some(u) => format!("Unknown dimensional unit '{u}'"),
                    None => format!("Negative dimension in \"{}\"", sd.name),
                },
            ));
        }
    }
    let Some(geom) = child(layer, "Geometry") else {
        return Ok(());
    };
    if let Some(fmt) = geom.attribute("format") {
        if !fmt.eq_ignore_ascii_case("MGF") {
            return Err(BsdfError::new(
                ErrorKind::Support,
                format!("Unrecognized geometry format '{fmt}' in \"{}\"", sd.name),
            ));
        }
    }
    if let Some(n) = child(geom, "MGFblock") {
        if !text(Some(n)).unwrap_or_default().trim().is_empty() {
            if let (Some(u), None) = (n.attribute("unit"), to_meters(n.attribute("unit"))) {
                return Err(BsdfError::format(format!("Unknown dimensional unit '{u}'")));
            }
        }
    }
    Ok(())
}

/// The incident data structure, or 6.0a's error for its absence.
fn incident_structure(sd: &Bsdf, layer: Node) -> Result<String, BsdfError> {
    match text(child(layer, "DataDefinition").and_then(|d| child(d, "IncidentDataStructure"))) {
        Some(t) if !t.is_empty() => Ok(t),
        _ => Err(BsdfError::format(format!(
            "BSDF \"{}\": missing IncidentDataStructure",
            sd.name
        ))),
    }
}

fn unsupported_structure(sd: &Bsdf) -> BsdfError {
    BsdfError::new(
        ErrorKind::Support,
        format!("BSDF \"{}\": unsupported IncidentDataStructure", sd.name),
    )
}

/// Which of the four components a WavelengthDataDirection names: WINDOW's front is
/// Radiance's back (bsdf.h).
#[derive(Clone, Copy)]
enum Which {
    Rf,
    Rb,
    Tf,
    Tb,
}

fn direction(t: &str) -> Option<Which> {
    match t.to_ascii_lowercase().as_str() {
        "transmission front" => Some(Which::Tb),
        "transmission back" => Some(Which::Tf),
        "reflection front" => Some(Which::Rb),
        "reflection back" => Some(Which::Rf),
        _ => None,
    }
}

/// The channel of a WavelengthData: 0 for Visible (Y), 1 and 2 for the two colour
/// channels named, None for one 6.0a skips.
fn channel(wld: Node, colour: [&str; 2]) -> Option<u8> {
    let c = text(child(wld, "Wavelength")).unwrap_or_default();
    if c.eq_ignore_ascii_case("Visible") {
        Some(0)
    } else if c.eq_ignore_ascii_case(colour[0]) {
        Some(1)
    } else if c.eq_ignore_ascii_case(colour[1]) {
        Some(2)
    } else {
        None
    }
}

/// The data blocks of a layer that 6.0a reads: each WavelengthDataBlock of a
/// WavelengthData whose channel it knows (Visible or one of the two `colour` channels),
/// with a direction it knows, as (channel, component, block).
fn data_blocks<'a, 'i: 'a>(
    layer: Node<'a, 'i>,
    colour: [&'a str; 2],
) -> impl Iterator<Item = (u8, Which, Node<'a, 'i>)> + 'a {
    children(layer, "WavelengthData").flat_map(move |wld| {
        let ch = channel(wld, colour);
        children(wld, "WavelengthDataBlock").filter_map(move |wdb| {
            let which = text(child(wdb, "WavelengthDataDirection"))
                .as_deref()
                .and_then(direction)?;
            Some((ch?, which, wdb))
        })
    })
}

fn note_negatives(sd: &mut Bsdf, n: usize) {
    if n > 0 {
        sd.warnings.push(format!(
            "BSDF \"{}\": {n} negative value(s) taken as 0",
            sd.name
        ));
    }
}

fn colour_warning(sd: &mut Bsdf, colour: bool, what: &str) {
    if colour {
        sd.warnings
            .push(format!("BSDF \"{}\": {what} not used (Y only)", sd.name));
    }
}

fn load_tree(sd: &mut Bsdf, layer: Node) -> Result<(), BsdfError> {
    let ids = incident_structure(sd, layer)?;
    let ndim = if ids.eq_ignore_ascii_case("TensorTree3") {
        3
    } else if ids.eq_ignore_ascii_case("TensorTree4") {
        4
    } else {
        return Err(unsupported_structure(sd));
    };
    // per component (rf, rb, tf, tb): the Y, u' and v' trees
    let mut trees: [[Option<Tree>; 3]; 4] = Default::default();
    for (ch, which, wdb) in data_blocks(layer, ["CIE-u", "CIE-v"]) {
        match text(child(wdb, "AngleBasis")) {
            None => {
                return Err(BsdfError::format(format!(
                    "Missing angle basis for BSDF '{}'",
                    sd.name
                )))
            }
            Some(b) if !b.eq_ignore_ascii_case("LBNL/Shirley-Chiu") => {
                return Err(BsdfError::new(
                    ErrorKind::Support,
                    format!("Unsupported angle basis for BSDF '{}'", sd.name),
                ))
            }
            _ => {}
        }
        let data = text(child(wdb, "ScatteringData")).unwrap_or_default();
        if data.trim().is_empty() {
            return Err(BsdfError::format(format!(
                "Missing BSDF ScatteringData in '{}'",
                sd.name
            )));
        }
        let mut neg = 0;
        let tree = Tree::parse(&data, ndim, &mut neg).map_err(|e| {
            if e.starts_with("Extra characters") {
                BsdfError::format(format!("{e} in '{}'", sd.name))
            } else {
                BsdfError::format(e)
            }
        })?;
        if ch == 0 {
            note_negatives(sd, neg);
        }
        trees[which as usize][ch as usize] = Some(tree);
    }
    // a component is coloured where it has both a u' and a v' tree (bsdf_t.c
    // extract_diffuse), grey otherwise
    let lone = trees
        .iter()
        .any(|t| t[0].is_some() && (t[1].is_some() != t[2].is_some()));
    colour_warning(sd, lone, "a CIE-u or CIE-v tree without its pair");
    let [rf, rb, tf, tb] = trees;
    let mk = |t: [Option<Tree>; 3], side: TreeSide, lamb: &mut f64, xy: &mut Xy| -> Option<Df> {
        let [y, u, v] = t;
        let mut y = y?;
        let (min_proj_sa, max_hemi, _) = y.extrema();
        let colour = match (u, v) {
            (Some(u), Some(v)) => {
                let (l, c, colour) = subtract_min_rgb(&mut y, UvTrees { u, v });
                (*lamb, *xy) = (l, c);
                Some(colour)
            }
            _ => {
                *lamb = y.subtract_min();
                None
            }
        };
        let mut tb = TreeBsdf::new(side, y);
        tb.colour = colour;
        Some(Df {
            min_proj_sa,
            max_hemi: max_hemi - *lamb,
            comp: Component::Tree(Box::new(tb)),
        })
    };
    let [c_rf, c_rb, c_tf, c_tb] = &mut sd.lamb_chroma;
    sd.rf = mk(rf, TreeSide::FrontRefl, &mut sd.r_lamb_front, c_rf);
    sd.rb = mk(rb, TreeSide::BackRefl, &mut sd.r_lamb_back, c_rb);
    sd.tf = mk(tf, TreeSide::FrontTrans, &mut sd.t_lamb_front, c_tf);
    sd.tb = mk(tb, TreeSide::BackTrans, &mut sd.t_lamb_back, c_tb);
    share_transmission(sd);
    Ok(())
}

/// One transmission's diffuse part serves both sides when only it is given.
fn share_transmission(sd: &mut Bsdf) {
    if sd.tb.is_some() {
        if sd.tf.is_none() {
            sd.t_lamb_front = sd.t_lamb_back;
            sd.lamb_chroma[2] = sd.lamb_chroma[3];
        }
    } else if sd.tf.is_some() {
        sd.t_lamb_back = sd.t_lamb_front;
        sd.lamb_chroma[3] = sd.lamb_chroma[2];
    }
}

/// A basis a file defines (bsdf_m.c load_angle_basis); None for one without a name.
fn angle_basis(wab: Node, bases: &[Basis]) -> Result<Option<Basis>, BsdfError> {
    let name = text(child(wab, "AngleBasisName")).unwrap_or_default();
    if name.is_empty() || bases.iter().any(|b| b.name.eq_ignore_ascii_case(&name)) {
        return Ok(None);
    }
    if bases.len() >= 7 {
        return Err(BsdfError::new(
            ErrorKind::Internal,
            format!("Out of angle bases reading '{name}'"),
        ));
    }
    let mut rings = Vec::new();
    let mut upper = 0.0f32;
    for (i, wbb) in children(wab, "AngleBasisBlock").enumerate() {
        if i >= 46 {
            return Err(BsdfError::new(
                ErrorKind::Internal,
                format!("Too many latitudes for '{name}'"),
            ));
        }
        let bounds = child(wbb, "ThetaBounds");
        let up =
            atof(&text(bounds.and_then(|b| child(b, "UpperTheta"))).unwrap_or_default()) as f32;
        let lower = if i == 0 {
            0.0
        } else {
            let lo = atof(&text(bounds.and_then(|b| child(b, "LowerTheta"))).unwrap_or_default());
            let rel = if upper != 0.0 {
                lo / upper as f64 - 1.0
            } else {
                lo
            };
            if rel.abs() > 1e-6 {
                return Err(BsdfError::new(
                    ErrorKind::Data,
                    format!("Theta values disagree in '{name}'"),
                ));
            }
            upper
        };
        let nphis = text(child(wbb, "nPhis"))
            .and_then(|t| t.trim().parse::<i64>().ok())
            .unwrap_or(0);
        if nphis <= 0 || nphis > 100_000 || (nphis == 1 && lower as f64 > 1e-6) {
            return Err(BsdfError::new(
                ErrorKind::Data,
                format!("Illegal phi count in '{name}'"),
            ));
        }
        rings.push((lower, nphis as u32));
        upper = up;
    }
    Ok(Some(Basis::new(&name, &rings, upper)))
}

fn load_matrix(sd: &mut Bsdf, layer: Node) -> Result<(), BsdfError> {
    let ids = incident_structure(sd, layer)?;
    let rows_incident = if ids.eq_ignore_ascii_case("Rows") {
        true
    } else if ids.eq_ignore_ascii_case("Columns") {
        false
    } else {
        return Err(unsupported_structure(sd));
    };
    let mut bases: Vec<Basis> = Basis::standard().into();
    if let Some(dd) = child(layer, "DataDefinition") {
        for wab in children(dd, "AngleBasis") {
            if let Some(b) = angle_basis(wab, &bases)? {
                bases.push(b);
            }
        }
    }
    let find = |t: &str| {
        bases
            .iter()
            .find(|b| b.name.eq_ignore_ascii_case(t))
            .cloned()
    };
    let mut mats: [Option<Matrix>; 4] = [None, None, None, None];
    // the CIE-X and CIE-Z matrices of each component
    let mut xs: [Option<Matrix>; 4] = [None, None, None, None];
    let mut zs: [Option<Matrix>; 4] = [None, None, None, None];
    for (ch, which, wdb) in data_blocks(layer, ["CIE-X", "CIE-Z"]) {
        let basis = |tag: &str, what: &str| -> Result<Basis, BsdfError> {
            match text(child(wdb, tag)) {
                Some(t) if !t.is_empty() => {
                    find(&t).ok_or_else(|| BsdfError::format(format!("Undefined {tag} '{t}'")))
                }
                _ => Err(BsdfError::format(format!(
                    "Missing {what} basis for BSDF '{}'",
                    sd.name
                ))),
            }
        };
        let inb = basis("ColumnAngleBasis", "column")?;
        let outb = basis("RowAngleBasis", "row")?;
        if inb.is_empty() || outb.is_empty() {
            return Err(BsdfError::new(
                ErrorKind::Memory,
                "Empty BSDF matrix request",
            ));
        }
        let (in_side, out_side) = match which {
            Which::Tf => (Side::FrontIn, Side::BackOut),
            Which::Tb => (Side::BackIn, Side::FrontOut),
            Which::Rf => (Side::FrontIn, Side::FrontOut),
            Which::Rb => (Side::BackIn, Side::BackOut),
        };
        let mut m = Matrix::new(inb, outb, in_side, out_side);
        let data = text(child(wdb, "ScatteringData")).unwrap_or_default();
        if data.is_empty() {
            return Err(BsdfError::format(format!(
                "Missing BSDF ScatteringData in '{}'",
                sd.name
            )));
        }
        let (ni, no) = (m.ninc(), m.nout());
        let mut tok = Tokens {
            s: data.as_bytes(),
            pos: 0,
            depth: 0,
        };
        let mut neg = 0;
        for k in 0..ni * no {
            let Some(v) = tok.real() else {
                return Err(BsdfError::format(format!(
                    "Bad/missing BSDF ScatteringData in '{}'",
                    sd.name
                )));
            };
            if !crate::tree::in_value_range(v) {
                return Err(BsdfError::format(format!(
                    "BSDF value {v:e} out of range in '{}'",
                    sd.name
                )));
            }
            tok.eat(b',');
            let v = if v < 0.0 {
                neg += 1;
                0.0
            } else {
                v as f32
            };
            if rows_incident {
                let (r, c) = (k / no, k % no);
                m.values[c * ni + r] = v;
            } else {
                m.values[k] = v;
            }
        }
        match ch {
            0 => {
                note_negatives(sd, neg);
                mats[which as usize] = Some(m);
            }
            1 => xs[which as usize] = Some(m),
            _ => zs[which as usize] = Some(m),
        }
    }
    let mut grey = false;
    for (k, m) in mats.iter_mut().enumerate() {
        let Some(m) = m else { continue };
        // a component is coloured where both colour matrices match its size (bsdf_m.c
        // encode_chroma), grey otherwise
        let same = |c: &Option<Matrix>| {
            c.as_ref()
                .is_some_and(|c| c.ninc() == m.ninc() && c.nout() == m.nout())
        };
        if same(&xs[k]) && same(&zs[k]) {
            if let (Some(x), Some(z)) = (&xs[k], &zs[k]) {
                m.set_chroma(&x.values, &z.values);
            }
        } else if xs[k].is_some() || zs[k].is_some() {
            grey = true;
        }
    }
    colour_warning(
        sd,
        grey,
        "CIE-X/CIE-Z matrices without their pair or of another size",
    );
    let [rf, rb, tf, tb] = mats;
    let mk = |m: Option<Matrix>, lamb: &mut f64, xy: &mut Xy| -> Option<Df> {
        let mut m = m?;
        let (min_proj_sa, max_hemi) = m.extrema();
        (*lamb, *xy) = m.subtract_min();
        m.finish();
        Some(Df {
            min_proj_sa,
            max_hemi: max_hemi - *lamb,
            comp: Component::Matrix(Box::new(m)),
        })
    };
    let [c_rf, c_rb, c_tf, c_tb] = &mut sd.lamb_chroma;
    sd.rf = mk(rf, &mut sd.r_lamb_front, c_rf);
    sd.rb = mk(rb, &mut sd.r_lamb_back, c_rb);
    sd.tf = mk(tf, &mut sd.t_lamb_front, c_tf);
    sd.tb = mk(tb, &mut sd.t_lamb_back, c_tb);
    share_transmission(sd);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atof_takes_the_numeric_prefix() {
        assert_eq!(atof(" 2.54cm"), 2.54);
        assert_eq!(atof(""), 0.0);
        assert_eq!(atof("1e-3"), 0.001);
    }

    #[test]
    fn klems_value_beyond_f32_is_refused() {
        // cargo fuzz bsdf: one entry of lobed_klemsq.xml made 2.567e502 gave an infinite
        // directional hemispherical value
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../fixtures/bsdf/lobed_klemsq.xml"
        );
        let text = std::fs::read_to_string(path).unwrap();
        let bad = text.replacen("1.552e+00", "2.567e502", 1);
        assert_ne!(bad, text);
        let e = crate::Bsdf::parse(&bad, "lobed_klemsq.xml").unwrap_err();
        assert!(e.to_string().contains("out of range"), "{e}");
    }

    #[test]
    fn names_lose_their_extension_only() {
        assert_eq!(clip_name("sawtooth.xml"), "sawtooth");
        assert_eq!(clip_name("./dir.d/x"), "./dir.d/x");
        assert_eq!(clip_name("a/b.xml"), "a/b");
    }
}
