//! Matrix products on strided slices (matrixmultiply's kernels, which
//! nalgebra's own products use), so the optimizer multiplies its buffers in
//! whichever layout its loops want, with no copy or transpose.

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

/// The element types with a kernel.
pub(crate) trait Element: Copy {
    /// c = alpha a b + beta c on raw parts (matrixmultiply's signature).
    ///
    /// # Safety
    /// As `matrixmultiply::dgemm`: every element addressed lies in its
    /// allocation and c aliases neither a nor b.
    #[allow(clippy::too_many_arguments)]
    unsafe fn kernel(
        m: usize,
        k: usize,
        n: usize,
        alpha: Self,
        a: (*const Self, isize, isize),
        b: (*const Self, isize, isize),
        beta: Self,
        c: (*mut Self, isize, isize),
    );
}

/// `Element` for a type whose matrixmultiply kernel is `$kernel`.
macro_rules! element {
    ($t:ty, $kernel:path) => {
        impl Element for $t {
            unsafe fn kernel(
                m: usize,
                k: usize,
                n: usize,
                alpha: $t,
                a: (*const $t, isize, isize),
                b: (*const $t, isize, isize),
                beta: $t,
                c: (*mut $t, isize, isize),
            ) {
                // SAFETY: the caller's contract is the kernel's.
                unsafe { $kernel(m, k, n, alpha, a.0, a.1, a.2, b.0, b.1, b.2, beta, c.0, c.1, c.2) }
            }
        }
    };
}

element!(f64, matrixmultiply::dgemm);
element!(f32, matrixmultiply::sgemm);

/// c = alpha a b + beta c.
///
/// Panics if the shapes disagree or a layout does not fit its slice: the
/// callers' buffers are sized by the optimizer itself, so either is a bug.
pub(crate) fn gemm<T: Element>(alpha: T, a: (&[T], Layout), b: (&[T], Layout), beta: T, c: (&mut [T], Layout)) {
    let ((a, la), (b, lb), (c, lc)) = (a, b, c);
    assert!(la.cols == lb.rows && lc.rows == la.rows && lc.cols == lb.cols, "gemm shapes {la:?} {lb:?} {lc:?}");
    assert!(la.fits(a.len()) && lb.fits(b.len()) && lc.fits(c.len()) && lc.distinct(), "gemm layouts");
    let s = |x: usize| x as isize;
    // SAFETY: the shapes agree, every element addressed lies inside its
    // slice (both asserted above), c's elements are distinct, and c, a
    // mutable borrow, cannot alias a or b.
    unsafe {
        T::kernel(
            la.rows,
            la.cols,
            lb.cols,
            alpha,
            (a.as_ptr(), s(la.row_stride), s(la.col_stride)),
            (b.as_ptr(), s(lb.row_stride), s(lb.col_stride)),
            beta,
            (c.as_mut_ptr(), s(lc.row_stride), s(lc.col_stride)),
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
