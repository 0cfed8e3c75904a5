//! Matrix products on strided slices (matrixmultiply's kernels, which
//! nalgebra's own products use), so the scores multiply their f64 buffers
//! in whichever layout their loops want, with no copy or transpose (the
//! optimizer's own f32 products are `lane_product`'s).

/// Where a matrix lies in a slice: element (i, j) at `i * row_stride + j *
/// col_stride`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Layout {
    pub rows: usize,
    pub cols: usize,
    pub row_stride: usize,
    pub col_stride: usize,
}

impl Layout {
    /// Column-major (nalgebra's storage).
    pub fn col_major(rows: usize, cols: usize) -> Layout {
        Layout { rows, cols, row_stride: 1, col_stride: rows }
    }

    /// The same elements read as the transpose.
    pub fn t(self) -> Layout {
        Layout { rows: self.cols, cols: self.rows, row_stride: self.col_stride, col_stride: self.row_stride }
    }

    /// Every element lies in a slice of `len`.
    fn fits(&self, len: usize) -> bool {
        self.rows == 0 || self.cols == 0 || (self.rows - 1) * self.row_stride + (self.cols - 1) * self.col_stride < len
    }

    /// No two elements share a place (either order is dense enough).
    fn distinct(&self) -> bool {
        (self.row_stride >= 1 && self.col_stride >= self.rows * self.row_stride)
            || (self.col_stride >= 1 && self.row_stride >= self.cols * self.col_stride)
    }
}

/// c = alpha a b + beta c.
///
/// Panics if the shapes disagree or a layout does not fit its slice: the
/// callers' buffers are sized by the planner itself, so either is a bug.
pub(crate) fn gemm(alpha: f64, a: (&[f64], Layout), b: (&[f64], Layout), beta: f64, c: (&mut [f64], Layout)) {
    let ((a, la), (b, lb), (c, lc)) = (a, b, c);
    assert!(la.cols == lb.rows && lc.rows == la.rows && lc.cols == lb.cols, "gemm shapes {la:?} {lb:?} {lc:?}");
    assert!(la.fits(a.len()) && lb.fits(b.len()) && lc.fits(c.len()) && lc.distinct(), "gemm layouts");
    let s = |x: usize| x as isize;
    // SAFETY: the shapes agree, every element addressed lies inside its
    // slice (both asserted above), c's elements are distinct, and c, a
    // mutable borrow, cannot alias a or b.
    unsafe {
        matrixmultiply::dgemm(
            la.rows,
            la.cols,
            lb.cols,
            alpha,
            a.as_ptr(),
            s(la.row_stride),
            s(la.col_stride),
            b.as_ptr(),
            s(lb.row_stride),
            s(lb.col_stride),
            beta,
            c.as_mut_ptr(),
            s(lc.row_stride),
            s(lc.col_stride),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    #[test]
    fn products_in_any_layout_match_nalgebra() {
        let a = DMatrix::from_fn(5, 3, |i, j| (i * 3 + j) as f64 - 4.0);
        let b = DMatrix::from_fn(3, 4, |i, j| (i as f64 - j as f64) * 0.5);
        let expected = &a * &b;
        // c stored row-major, a and b read through their transposes' storage.
        let (at, bt) = (a.transpose(), b.transpose());
        let mut c = vec![0.0; 20];
        let row_major = Layout { rows: 5, cols: 4, row_stride: 4, col_stride: 1 };
        gemm(
            1.0,
            (at.as_slice(), Layout::col_major(3, 5).t()),
            (bt.as_slice(), Layout::col_major(4, 3).t()),
            0.0,
            (&mut c, row_major),
        );
        for i in 0..5 {
            for j in 0..4 {
                assert_eq!(c[i * 4 + j], expected[(i, j)]);
            }
        }
    }
}
