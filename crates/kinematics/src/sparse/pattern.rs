//! The normal matrix's sparsity pattern from the loops' column pairs.

/// The lower triangle of the normal matrix, column-major (`col_ptr`, sorted `row_idx`), from
/// its (column, row) entries with row ≥ column, repeats allowed: bucketed by column (a
/// counting sort), then each column's few rows sorted and deduplicated.
pub(super) fn lower_pattern(entries: &[(u32, u32)], unknowns: usize) -> (Vec<u32>, Vec<u32>) {
    let mut start = vec![0usize; unknowns + 1];
    for &(c, _) in entries {
        start[c as usize + 1] += 1;
    }
    for c in 0..unknowns {
        start[c + 1] += start[c];
    }
    let mut rows = vec![0u32; entries.len()];
    let mut next = start.clone();
    for &(c, r) in entries {
        rows[next[c as usize]] = r;
        next[c as usize] += 1;
    }
    let mut col_ptr = Vec::with_capacity(unknowns + 1);
    let mut row_idx = Vec::with_capacity(entries.len());
    col_ptr.push(0u32);
    for c in 0..unknowns {
        let column = &mut rows[start[c]..start[c + 1]];
        column.sort_unstable();
        let from = row_idx.len();
        for &r in column.iter() {
            if row_idx.len() == from || row_idx.last() != Some(&r) {
                row_idx.push(r);
            }
        }
        // Fewer than 2³² entries: the caller checked the unknowns and the terms.
        col_ptr.push(row_idx.len() as u32);
    }
    (col_ptr, row_idx)
}

#[cfg(test)]
mod tests {
    use super::lower_pattern;

    /// The pattern of one global sort and deduplication (what the counting sort replaced), on
    /// repeated, unsorted entries with empty columns at the end.
    #[test]
    fn equals_one_sort_of_every_entry() {
        let unknowns = 40;
        let mut entries = Vec::new();
        let mut x: u64 = 12345;
        for _ in 0..2000 {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let c = ((x >> 33) % 37) as u32;
            let r = c + ((x >> 13) % (unknowns as u64 - u64::from(c))) as u32;
            entries.push((c, r));
        }
        let (col_ptr, row_idx) = lower_pattern(&entries, unknowns);
        let mut sorted = entries.clone();
        sorted.sort_unstable();
        sorted.dedup();
        assert_eq!(row_idx, sorted.iter().map(|&(_, r)| r).collect::<Vec<_>>());
        for c in 0..unknowns {
            let count = sorted.iter().filter(|&&(k, _)| k as usize == c).count();
            assert_eq!((col_ptr[c + 1] - col_ptr[c]) as usize, count, "column {c}");
        }
        assert_eq!(col_ptr[37], col_ptr[40], "columns 37..40 hold no entries");
    }
}
