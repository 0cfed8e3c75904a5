//! The optimizer's f32 matrix products, in its lane layout: out = a x,
//! `a` a small dense matrix (row-major) and `x`, `out` lane buffers (a
//! row per quantity, the samples along it). The lane layout is already
//! what a matrix kernel packs its operands into, so there is no packing,
//! and a block of up to eight rows by eight samples is summed in
//! registers.
//!
//! Every output element is one chain of fused multiply-adds over the
//! inner index in order, from zero. So the bits do not depend on the
//! blocking or the CPU: a fused multiply-add is exactly rounded wherever
//! it runs (without the instruction, `mul_add` is libm's `fmaf`, exact and
//! slow). The AVX2 kernel is written with intrinsics, since LLVM did not
//! reliably vectorise the portable one's register blocks.

use crate::projection::Lane;
use crate::simd::Width;

/// Output rows a register block holds at most.
const ROWS: usize = 8;

/// A matrix packed for `product`: its rows in blocks of up to `ROWS`, each
/// block's rows interleaved ([a(r0, j) .. a(r0 + R - 1, j)] for each j),
/// so that a step of the sums reads one contiguous group.
#[derive(Clone, Debug)]
pub(crate) struct LaneMatrix {
    rows: usize,
    k: usize,
    blocks: Vec<Vec<Lane>>,
}

impl LaneMatrix {
    /// `a` (`rows` x k, row-major), packed.
    pub fn new(a: &[Lane], rows: usize) -> LaneMatrix {
        let k = a.len() / rows;
        assert_eq!(a.len(), rows * k, "a lane matrix is rows x k");
        let blocks = (0..rows)
            .step_by(ROWS)
            .map(|r0| {
                let r = (rows - r0).min(ROWS);
                (0..k).flat_map(|j| (0..r).map(move |i| a[(r0 + i) * k + j])).collect()
            })
            .collect();
        LaneMatrix { rows, k, blocks }
    }
}

/// `out` (rows x m, lanes) = `a` (rows x k) `x` (k x m, lanes), for m =
/// `x.len() / k` samples, with the widest instructions this CPU has.
pub(crate) fn product(a: &LaneMatrix, x: &[Lane], out: &mut [Lane]) {
    product_with(Width::available(), a, x, out)
}

/// `product` with the kernel for `width` (the portable one if the CPU lacks it).
fn product_with(width: Width, a: &LaneMatrix, x: &[Lane], out: &mut [Lane]) {
    let k = a.k;
    let m = x.len() / k;
    assert!(x.len() == k * m && out.len() == a.rows * m, "lane product shapes");
    // Every vector width has AVX2's eight lanes and FMA.
    let vector = width != Width::Baseline && Width::Avx2.supported();
    for (b, packed) in a.blocks.iter().enumerate() {
        let r0 = b * ROWS;
        // The block's size a constant, for the registers.
        macro_rules! rows_of {
            ($($r:literal)*) => {
                match packed.len() / k {
                    $($r => block::<$r>(vector, packed.as_chunks::<$r>().0, x, m, &mut out[r0 * m..(r0 + $r) * m]),)*
                    _ => unreachable!("a block has 1 to ROWS rows"),
                }
            };
        }
        rows_of!(1 2 3 4 5 6 7 8);
    }
}

/// One block of rows of the product (`out`, its R rows), every sample;
/// with the AVX2 kernel if `vector` (the CPU has AVX2 and FMA).
fn block<const R: usize>(vector: bool, packed: &[[Lane; R]], x: &[Lane], m: usize, out: &mut [Lane]) {
    #[cfg(target_arch = "x86_64")]
    if vector {
        // SAFETY: `vector` only when the CPU has AVX2 and FMA (`product_with`).
        return unsafe { block_avx2(packed, x, m, out) };
    }
    let _ = vector;
    for col in 0..m {
        sum_at(packed, x, m, col, out);
    }
}

/// One sample's column of the block, the portable way.
#[inline(always)]
fn sum_at<const R: usize>(packed: &[[Lane; R]], x: &[Lane], m: usize, col: usize, out: &mut [Lane]) {
    let mut acc = [0.0 as Lane; R];
    for (aj, xj) in packed.iter().zip(x.chunks_exact(m)) {
        for (acc, &arj) in acc.iter_mut().zip(aj) {
            *acc = arj.mul_add(xj[col], *acc);
        }
    }
    for (acc, out) in acc.iter().zip(out.chunks_exact_mut(m)) {
        out[col] = *acc;
    }
}

/// The block eight samples at a time in AVX2 registers; the samples left
/// over the portable way.
///
/// # Safety
/// The CPU has AVX2 and FMA.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn block_avx2<const R: usize>(packed: &[[Lane; R]], x: &[Lane], m: usize, out: &mut [Lane]) {
    use std::arch::x86_64::{_mm256_fmadd_ps, _mm256_loadu_ps, _mm256_set1_ps, _mm256_setzero_ps, _mm256_storeu_ps};
    const WIDTH: usize = 8;
    let mut col = 0;
    while col + WIDTH <= m {
        let mut acc = [_mm256_setzero_ps(); R];
        for (aj, xj) in packed.iter().zip(x.chunks_exact(m)) {
            let xj = &xj[col..col + WIDTH];
            // SAFETY: xj holds the eight lanes read.
            let xv = unsafe { _mm256_loadu_ps(xj.as_ptr()) };
            for (acc, &arj) in acc.iter_mut().zip(aj) {
                *acc = _mm256_fmadd_ps(_mm256_set1_ps(arj), xv, *acc);
            }
        }
        for (acc, out) in acc.iter().zip(out.chunks_exact_mut(m)) {
            let out = &mut out[col..col + WIDTH];
            // SAFETY: out holds the eight lanes written.
            unsafe { _mm256_storeu_ps(out.as_mut_ptr(), *acc) };
        }
        col += WIDTH;
    }
    for col in col..m {
        sum_at(packed, x, m, col, out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use util::KeyedRng;

    /// The product agrees with a plain one in f64 to f32 rounding, and the
    /// vector kernels give the portable one's bits: shapes with row and
    /// sample tails (11 rows, 8 of a block and 3; 37 samples, 4 vectors
    /// and 5).
    #[test]
    fn the_lane_product_is_the_product_with_the_same_bits_everywhere() {
        let mut rng = KeyedRng::new(&[5]);
        for (rows, k, m) in [(11, 9, 37), (7, 90, 128), (90, 8, 16), (1, 1, 1)] {
            let a: Vec<Lane> = (0..rows * k).map(|_| rng.normal() as Lane).collect();
            let x: Vec<Lane> = (0..k * m).map(|_| (10.0 * rng.normal()) as Lane).collect();
            let outputs = |width: Width| {
                let mut out = vec![0.0; rows * m];
                product_with(width, &LaneMatrix::new(&a, rows), &x, &mut out);
                out
            };
            let baseline = outputs(Width::Baseline);
            for r in 0..rows {
                for c in 0..m {
                    let exact: f64 = (0..k).map(|j| a[r * k + j] as f64 * x[j * m + c] as f64).sum();
                    let scale: f64 = (0..k).map(|j| (a[r * k + j] as f64 * x[j * m + c] as f64).abs()).sum();
                    let got = baseline[r * m + c] as f64;
                    assert!((got - exact).abs() <= 1e-6 * scale.max(1e-30), "({rows}, {k}, {m}) [{r}, {c}]");
                }
            }
            let bits = |v: &[Lane]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            for width in [Width::Avx2, Width::Avx512] {
                assert!(bits(&outputs(width)) == bits(&baseline), "({rows}, {k}, {m}): {width:?} differs");
            }
        }
    }
}
