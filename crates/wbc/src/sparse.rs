//! Fixed-pattern sparse assembly. The QP matrices are written by one emission routine that
//! runs twice: once with a [`PatternRecorder`] (building the CSC pattern, once per
//! structure) and then every step with a [`ValueWriter`] (adding each emitted value into
//! its precomputed CSC slot). The emission order depends only on the structure, never on
//! values, so stored zeros keep the pattern identical from step to step.

/// Receives the entries of a sparse matrix, `(row, col, value)`; duplicates add up.
pub trait Sink {
    /// Adds `v` at `(r, c)`.
    fn put(&mut self, r: usize, c: usize, v: f64);
}

/// Records the positions of the emitted entries.
#[derive(Debug, Default)]
pub struct PatternRecorder {
    /// Emitted `(row, col)` in emission order.
    pub entries: Vec<(usize, usize)>,
}

impl Sink for PatternRecorder {
    #[inline]
    fn put(&mut self, r: usize, c: usize, _v: f64) {
        self.entries.push((r, c));
    }
}

/// A CSC pattern with the slot of every emission.
#[derive(Debug, Clone, Default)]
pub struct CscPattern {
    /// Rows.
    pub m: usize,
    /// Columns.
    pub n: usize,
    /// Column pointers (n + 1).
    pub colptr: Vec<usize>,
    /// Row index of each stored entry.
    pub rowval: Vec<usize>,
    /// Slot (index into the value array) of the k-th emission.
    pub slot: Vec<usize>,
}

impl CscPattern {
    /// Builds the pattern of an `m × n` matrix from recorded emissions (merging duplicates).
    pub fn from_recorder(m: usize, n: usize, rec: &PatternRecorder) -> Self {
        let mut order: Vec<usize> = (0..rec.entries.len()).collect();
        order.sort_by_key(|&k| (rec.entries[k].1, rec.entries[k].0));
        let mut colptr = vec![0usize; n + 1];
        let mut rowval = Vec::with_capacity(order.len());
        let mut slot = vec![0usize; rec.entries.len()];
        let mut last: Option<(usize, usize)> = None;
        for &k in &order {
            let (r, c) = rec.entries[k];
            debug_assert!(r < m && c < n);
            if last != Some((r, c)) {
                rowval.push(r);
                colptr[c + 1] += 1;
                last = Some((r, c));
            }
            slot[k] = rowval.len() - 1;
        }
        for c in 0..n {
            colptr[c + 1] += colptr[c];
        }
        CscPattern {
            m,
            n,
            colptr,
            rowval,
            slot,
        }
    }

    /// Number of stored entries.
    pub fn nnz(&self) -> usize {
        self.rowval.len()
    }
}

/// Adds emitted values into the slots of a [`CscPattern`].
pub struct ValueWriter<'a> {
    slot: &'a [usize],
    nz: &'a mut [f64],
    k: usize,
}

impl<'a> ValueWriter<'a> {
    /// Zeroes `nz` and starts writing at emission 0.
    pub fn new(pattern: &'a CscPattern, nz: &'a mut [f64]) -> Self {
        nz.fill(0.0);
        ValueWriter {
            slot: &pattern.slot,
            nz,
            k: 0,
        }
    }

    /// Number of emissions written so far.
    pub fn count(&self) -> usize {
        self.k
    }
}

impl Sink for ValueWriter<'_> {
    #[inline]
    fn put(&mut self, _r: usize, _c: usize, v: f64) {
        self.nz[self.slot[self.k]] += v;
        self.k += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn duplicates_merge_and_values_add() {
        let emit = |s: &mut dyn Sink| {
            s.put(1, 0, 1.0);
            s.put(0, 1, 2.0);
            s.put(1, 0, 3.0);
            s.put(0, 0, 4.0);
        };
        let mut rec = PatternRecorder::default();
        emit(&mut rec);
        let p = CscPattern::from_recorder(2, 2, &rec);
        assert_eq!(p.colptr, vec![0, 2, 3]);
        assert_eq!(p.rowval, vec![0, 1, 0]);
        let mut nz = vec![9.0; 3];
        let mut w = ValueWriter::new(&p, &mut nz);
        emit(&mut w);
        assert_eq!(w.count(), 4);
        assert_eq!(nz, vec![4.0, 4.0, 2.0]);
    }
}
