//! The 2D Hilbert curve of Radiance 6.0a's BSDF sampling (hilbert.c, Doug Moore's
//! Butz-algorithm curve as bsdf.c and bsdf_t.c call it): index to cell and cell to index
//! for 2^bits x 2^bits cells. Its first step runs along x, every order refines the one
//! below (a 2^(2k)-aligned index range is an aligned square), so a tensor tree's leaves
//! can be ordered by the index of the corner where the curve enters them.

/// The four quadrants of the curve's canonical orientation, in the order it visits them:
/// (x bit, y bit) for digit 0..3.
const VISIT: [(u64, u64); 4] = [(0, 0), (1, 0), (1, 1), (0, 1)];

/// How the sub-curve in each quadrant is oriented against its parent: (transpose x and
/// y, mirror both). The orientations form the Klein four-group, so composing them is an
/// XOR of the two flags.
const CHILD: [(bool, bool); 4] = [(true, false), (false, false), (false, false), (true, true)];

/// A quadrant's (x, y) bits in the frame `(swap, flip)`.
fn orient(swap: bool, flip: bool, (x, y): (u64, u64)) -> (u64, u64) {
    let (x, y) = if swap { (y, x) } else { (x, y) };
    if flip {
        (1 - x, 1 - y)
    } else {
        (x, y)
    }
}

/// The cell (x, y) at `index` along the curve through 2^bits x 2^bits cells
/// (hilbert_i2c with two dimensions); `bits` at most 32.
pub fn index_to_cell(bits: u32, index: u64) -> (u64, u64) {
    let (mut swap, mut flip) = (false, false);
    let (mut x, mut y) = (0u64, 0u64);
    for level in (0..bits).rev() {
        let digit = ((index >> (2 * level)) & 3) as usize;
        let (bx, by) = orient(swap, flip, VISIT[digit]);
        x |= bx << level;
        y |= by << level;
        swap ^= CHILD[digit].0;
        flip ^= CHILD[digit].1;
    }
    (x, y)
}

/// The index along the curve of cell (x, y) of 2^bits x 2^bits cells (hilbert_c2i with
/// two dimensions); `bits` at most 32.
pub fn cell_to_index(bits: u32, x: u64, y: u64) -> u64 {
    let (mut swap, mut flip) = (false, false);
    let mut index = 0u64;
    for level in (0..bits).rev() {
        // the orientations are their own inverses: map the cell's bits back to the
        // canonical quadrant with the same frame
        let q = orient(swap, flip, ((x >> level) & 1, (y >> level) & 1));
        let digit = VISIT.iter().position(|&v| v == q).unwrap_or(0);
        index |= (digit as u64) << (2 * level);
        swap ^= CHILD[digit].0;
        flip ^= CHILD[digit].1;
    }
    index
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_orders_run_as_radiance_hilbert_c() {
        // hilbert_i2c(2, 1, i) and (2, 2, i) of 6.0a's hilbert.c, printed by a C harness
        // compiled against it
        assert_eq!(
            (0..4).map(|i| index_to_cell(1, i)).collect::<Vec<_>>(),
            [(0, 0), (1, 0), (1, 1), (0, 1)]
        );
        let order2 = [
            (0, 0),
            (0, 1),
            (1, 1),
            (1, 0),
            (2, 0),
            (3, 0),
            (3, 1),
            (2, 1),
            (2, 2),
            (3, 2),
            (3, 3),
            (2, 3),
            (1, 3),
            (1, 2),
            (0, 2),
            (0, 3),
        ];
        for (i, c) in order2.iter().enumerate() {
            assert_eq!(index_to_cell(2, i as u64), *c, "index {i}");
        }
    }

    #[test]
    fn index_and_cell_invert_each_other() {
        for bits in 1..=5 {
            let n = 1u64 << bits;
            let mut seen = vec![false; (n * n) as usize];
            for i in 0..n * n {
                let (x, y) = index_to_cell(bits, i);
                assert!(!seen[(y * n + x) as usize]);
                seen[(y * n + x) as usize] = true;
                assert_eq!(cell_to_index(bits, x, y), i);
            }
        }
        let mut s = 0x9E37_79B9_7F4A_7C15u64;
        for _ in 0..1000 {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            let (x, y) = index_to_cell(32, s);
            assert_eq!(cell_to_index(32, x, y), s);
        }
    }
}
