//! Comparison of evalglare outputs shared by the golden and the live tests.
#![allow(dead_code)]

/// Compare two outputs word by word; Err describes the first disagreement.
///
/// One documented exception: when a glare source's mean position lies within 1e-6 of a
/// whole pixel (the reference prints it as an integer), evalglare truncates it to the pixel
/// on one side or the other depending on the last bit, and the reference, a fast-math
/// build, can break that tie the other way. Then the columns that use the truncated centre
/// in double precision (Sigma, xdir, ydir, zdir, Lveil_cie, teta) and the summary's Poynter
/// and CIE veiling luminances are not compared; everything else still is (the position
/// index uses the float position and agrees).
pub fn compare_output(ours: &str, reference: &str) -> Result<(), String> {
    let a: Vec<&str> = ours.lines().collect();
    let b: Vec<&str> = reference.lines().collect();
    if a.len() != b.len() {
        return Err(format!("{} lines, reference {}\n{ours}", a.len(), b.len()));
    }
    let mut in_table = false;
    let mut tie = false;
    for (la, lb) in a.iter().zip(&b) {
        let wa: Vec<&str> = la.split_whitespace().collect();
        let wb: Vec<&str> = lb.split_whitespace().collect();
        if wa.len() != wb.len() {
            return Err(format!("words differ:\n ours {la}\n ref  {lb}"));
        }
        let mut skip: Vec<usize> = Vec::new();
        if in_table && wb.len() >= 22 {
            let near_int = |w: &str| {
                w.parse::<f64>()
                    .map(|v| (v - v.round()).abs() < 1e-6)
                    .unwrap_or(false)
            };
            if near_int(wb[2]) || near_int(wb[3]) {
                tie = true;
                skip.extend([12, 13, 14, 15, 17, 18]);
            }
        }
        if tie {
            if lb.starts_with("dgp,av_lum,") {
                skip.extend([12, 13]);
            } else if lb.starts_with("dgp,dgi,ugr,vcp,cgi,Lveil:") {
                skip.push(6);
            } else if lb.starts_with("dgp,dgi,ugr,vcp,cgi,dgp_ext") {
                skip.push(9);
            }
        }
        if lb.contains(" No pixels ") {
            in_table = true;
        } else if wb.first().is_none_or(|w| w.parse::<i64>().is_err()) {
            in_table = false;
        }
        for (k, (x, y)) in wa.iter().zip(&wb).enumerate() {
            if skip.contains(&k) {
                continue;
            }
            if x == y {
                // identical text (also "-nan", which 3.06 prints for an empty zone's std)
                continue;
            }
            match (x.parse::<f64>(), y.parse::<f64>()) {
                (Ok(u), Ok(v)) => {
                    let ok = (u - v).abs() <= 1e-4 || (u - v).abs() <= 1e-3 * v.abs();
                    if !ok {
                        return Err(format!("{u} vs reference {v}:\n ours {la}\n ref  {lb}"));
                    }
                }
                _ => {
                    if x != y {
                        return Err(format!("'{x}' vs '{y}':\n ours {la}\n ref  {lb}"));
                    }
                }
            }
        }
    }
    Ok(())
}

/// Header lines and pixel bytes of a picture file written by evalglare.
pub fn split_picture(bytes: &[u8]) -> (Vec<String>, Vec<u8>) {
    let end = bytes
        .windows(2)
        .position(|w| w == b"\n\n")
        .expect("picture header end");
    let head = String::from_utf8_lossy(&bytes[..end])
        .lines()
        .map(str::to_string)
        .collect();
    (head, bytes[end + 2..].to_vec())
}
