//! [`Rows`]: a table of equal-width rows in one flat vector (row after row), so that a
//! record of `N` samples holds each per-joint quantity in one allocation, not `N`.

use std::ops::{Index, IndexMut};

/// Rows of `width` values each, stored one after another in one vector.
///
/// Reads like a `Vec<Vec<T>>`: `rows[k]` is row `k` as a slice (`rows[k][j]` its `j`-th
/// value), `rows.len()` the number of rows, `for row in &rows` visits the rows. Two tables
/// are equal when their rows are (any two empty ones are).
#[derive(Debug, Clone, Default)]
pub struct Rows<T> {
    width: usize,
    rows: usize,
    data: Vec<T>,
}

impl<T: Copy> Rows<T> {
    /// No rows, each to have `width` values.
    pub fn new(width: usize) -> Self {
        Rows {
            width,
            rows: 0,
            data: Vec::new(),
        }
    }

    /// No rows, with room for `rows` rows of `width` values.
    pub fn with_capacity(width: usize, rows: usize) -> Self {
        Rows {
            width,
            rows: 0,
            data: Vec::with_capacity(width.saturating_mul(rows)),
        }
    }

    /// The rows of `rows`, which must all have `width` values (`None` otherwise).
    pub fn from_rows<R: AsRef<[T]>>(width: usize, rows: &[R]) -> Option<Self> {
        let mut out = Rows::with_capacity(width, rows.len());
        for r in rows {
            out.try_push(r.as_ref()).ok()?;
        }
        Some(out)
    }

    /// The values per row.
    pub fn width(&self) -> usize {
        self.width
    }

    /// The number of rows.
    pub fn len(&self) -> usize {
        self.rows
    }

    /// Whether there is no row.
    pub fn is_empty(&self) -> bool {
        self.rows == 0
    }

    /// Appends a row; `Err(len)` (the row's length) when it does not have `width` values.
    pub fn try_push(&mut self, row: &[T]) -> Result<(), usize> {
        if row.len() != self.width {
            return Err(row.len());
        }
        self.data.extend_from_slice(row);
        self.rows += 1;
        Ok(())
    }

    /// Appends a row of `value` repeated.
    pub fn push_filled(&mut self, value: T) {
        self.data.extend(std::iter::repeat_n(value, self.width));
        self.rows += 1;
    }

    /// Row `k`, `None` past the end.
    pub fn get(&self, k: usize) -> Option<&[T]> {
        (k < self.rows).then(|| &self.data[k * self.width..(k + 1) * self.width])
    }

    /// The first row.
    pub fn first(&self) -> Option<&[T]> {
        self.get(0)
    }

    /// The last row.
    pub fn last(&self) -> Option<&[T]> {
        self.rows.checked_sub(1).and_then(|k| self.get(k))
    }

    /// The rows in order.
    pub fn iter(&self) -> RowsIter<'_, T> {
        RowsIter {
            rows: self,
            next: 0,
        }
    }

    /// Every value, row after row.
    pub fn as_flat(&self) -> &[T] {
        &self.data
    }

    /// The rows as vectors.
    pub fn to_vecs(&self) -> Vec<Vec<T>> {
        self.iter().map(<[T]>::to_vec).collect()
    }

    /// Removes every row (the width stays).
    pub fn clear(&mut self) {
        self.truncate(0);
    }

    /// Removes the last row, `None` if there is none.
    pub fn pop(&mut self) -> Option<Vec<T>> {
        let last = self.last()?.to_vec();
        self.truncate(self.rows - 1);
        Some(last)
    }

    /// Row `k`, mutable, `None` past the end.
    pub fn get_mut(&mut self, k: usize) -> Option<&mut [T]> {
        (k < self.rows).then(|| &mut self.data[k * self.width..(k + 1) * self.width])
    }

    /// Keeps the first `rows` rows.
    pub fn truncate(&mut self, rows: usize) {
        if rows < self.rows {
            self.rows = rows;
            self.data.truncate(rows * self.width);
        }
    }
}

impl<T: PartialEq> PartialEq for Rows<T> {
    fn eq(&self, other: &Self) -> bool {
        self.rows == other.rows
            && (self.rows == 0 || self.width == other.width)
            && self.data == other.data
    }
}

impl<T: Copy> Index<usize> for Rows<T> {
    type Output = [T];

    /// Row `k`.
    ///
    /// # Panics
    /// Past the last row, as a vector's index does.
    fn index(&self, k: usize) -> &[T] {
        match self.get(k) {
            Some(r) => r,
            None => panic!("row {k} of {} rows", self.rows),
        }
    }
}

impl<T: Copy> IndexMut<usize> for Rows<T> {
    /// Row `k`, mutable.
    ///
    /// # Panics
    /// Past the last row, as a vector's index does.
    fn index_mut(&mut self, k: usize) -> &mut [T] {
        let rows = self.rows;
        match self.get_mut(k) {
            Some(r) => r,
            None => panic!("row {k} of {rows} rows"),
        }
    }
}

/// The rows of a [`Rows`], as slices.
#[derive(Debug, Clone)]
pub struct RowsIter<'a, T> {
    rows: &'a Rows<T>,
    next: usize,
}

impl<'a, T: Copy> Iterator for RowsIter<'a, T> {
    type Item = &'a [T];

    fn next(&mut self) -> Option<&'a [T]> {
        let r = self.rows.get(self.next)?;
        self.next += 1;
        Some(r)
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        let left = self.rows.rows - self.next;
        (left, Some(left))
    }
}

impl<T: Copy> ExactSizeIterator for RowsIter<'_, T> {}

impl<'a, T: Copy> IntoIterator for &'a Rows<T> {
    type Item = &'a [T];
    type IntoIter = RowsIter<'a, T>;

    fn into_iter(self) -> RowsIter<'a, T> {
        self.iter()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_read_like_nested_vectors() {
        let nested = vec![vec![1.0, 2.0], vec![3.0, 4.0], vec![5.0, 6.0]];
        let rows = Rows::from_rows(2, &nested).unwrap();
        assert_eq!((rows.len(), rows.width(), rows.is_empty()), (3, 2, false));
        assert_eq!(&rows[1], &[3.0, 4.0]);
        assert_eq!(rows[2][1], 6.0);
        assert_eq!(rows.first(), Some(&[1.0, 2.0][..]));
        assert_eq!(rows.last(), Some(&[5.0, 6.0][..]));
        assert_eq!(rows.get(3), None);
        assert_eq!(rows.to_vecs(), nested);
        assert_eq!(rows.iter().len(), 3);
        let sums: Vec<f64> = (&rows).into_iter().map(|r| r.iter().sum()).collect();
        assert_eq!(sums, vec![3.0, 7.0, 11.0]);
        assert_eq!(rows.as_flat(), &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        assert!(Rows::from_rows(2, &[vec![1.0], vec![2.0, 3.0]]).is_none());
        let mut r = rows.clone();
        assert_eq!(r.try_push(&[1.0]), Err(1));
        r.push_filled(0.5);
        assert_eq!(&r[3], &[0.5, 0.5]);
        r[3][1] = 2.5;
        assert_eq!(r.pop(), Some(vec![0.5, 2.5]));
        r.truncate(1);
        assert_eq!((r.len(), r.as_flat().len()), (1, 2));
        r.clear();
        assert!(r.is_empty() && r.pop().is_none() && r.width() == 2);
        let empty: Rows<f64> = Rows::new(0);
        assert!(empty.is_empty() && empty.last().is_none());
        assert_eq!(empty, Rows::new(3));
        assert_ne!(
            Rows::from_rows(2, &[[1.0, 2.0]]),
            Rows::from_rows(1, &[[1.0], [2.0]])
        );
    }

    #[test]
    #[should_panic(expected = "row 2 of 2 rows")]
    fn indexing_past_the_end_panics_like_a_vector() {
        let rows = Rows::from_rows(1, &[[1.0], [2.0]]).unwrap();
        let _ = &rows[2];
    }
}
