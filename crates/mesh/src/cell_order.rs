//! The order in which a batch of queries visits its points: by grid cell, ties by index.

/// Bits of the cell index sorted per pass (2,048 buckets: the counts stay in L1).
const DIGIT_BITS: u32 = 11;

/// `(cell, point)` pairs sorted by cell, points of one cell in increasing order: the same order
/// as sorting `(cell[i], i)`, found by a stable least-significant-digit radix sort over the bits
/// that `n_cells` needs (one pass per 11 bits, two for up to 4M cells), O(n) instead of a
/// comparison sort's O(n log n). `cell[i] < n_cells` for every i.
pub(crate) fn cell_order(cell: &[u32], n_cells: usize) -> Vec<(u32, u32)> {
    let mut order: Vec<(u32, u32)> = cell.iter().enumerate().map(|(i, &c)| (c, i as u32)).collect();
    let bits = usize::BITS - n_cells.saturating_sub(1).leading_zeros();
    let mut spare = vec![(0u32, 0u32); order.len()];
    let mut shift = 0;
    while shift < bits {
        let digit = |c: u32| ((c >> shift) & ((1 << DIGIT_BITS) - 1)) as usize;
        let mut start = [0u32; 1 << DIGIT_BITS];
        for &(c, _) in &order {
            start[digit(c)] += 1;
        }
        let mut sum = 0;
        for s in start.iter_mut() {
            (*s, sum) = (sum, sum + *s);
        }
        for &(c, i) in &order {
            let d = digit(c);
            spare[start[d] as usize] = (c, i);
            start[d] += 1;
        }
        std::mem::swap(&mut order, &mut spare);
        shift += DIGIT_BITS;
    }
    order
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_a_comparison_sort() {
        // One cell, a few cells, and cell counts that need one, two and three passes.
        for n_cells in [1usize, 7, 2048, 2049, 300_000, 5_000_000] {
            let cell: Vec<u32> = (0..5000u64).map(|i| ((i * 2_654_435_761 + 12_345) % n_cells as u64) as u32).collect();
            let mut expected: Vec<(u32, u32)> = cell.iter().enumerate().map(|(i, &c)| (c, i as u32)).collect();
            expected.sort_unstable();
            assert_eq!(cell_order(&cell, n_cells), expected, "{n_cells} cells");
        }
        assert!(cell_order(&[], 10).is_empty());
    }
}
