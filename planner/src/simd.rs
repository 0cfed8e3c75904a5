//! Runtime choice of the widest vector instructions for the optimizer's
//! lane loops. The projections are plain Rust without fused multiply-adds
//! or reassociated sums, and the products (`lane_product`) fuse every
//! multiply-add explicitly, so every width computes the same bits (IEEE
//! add, multiply, fused multiply-add, divide, square root, min and max are
//! exact per lane; tests compare them). The scores' f64 products are
//! matrixmultiply's, which picks its kernel by CPU, and its FMA kernels
//! round differently from its SSE2 one, so plans are the same bits on CPUs
//! of one kind (and whatever the thread count).

/// An instruction set the lane loops can be compiled for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Width {
    Baseline,
    Avx2,
    Avx512,
}

impl Width {
    /// The widest this CPU has.
    pub fn available() -> Width {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f") && std::arch::is_x86_feature_detected!("fma") {
                return Width::Avx512;
            }
            if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
                return Width::Avx2;
            }
        }
        Width::Baseline
    }
}

/// Runs `f` compiled for `width`, or for the baseline if this CPU lacks
/// it. `f` must be an `#[inline(always)]` closure whose body calls
/// `#[inline(always)]` functions, so that the wider instructions reach it.
#[inline(always)]
pub(crate) fn run<R>(width: Width, f: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    {
        #[target_feature(enable = "avx512f,fma")]
        fn avx512<R>(f: impl FnOnce() -> R) -> R {
            f()
        }
        #[target_feature(enable = "avx2,fma")]
        fn avx2<R>(f: impl FnOnce() -> R) -> R {
            f()
        }
        let fma = std::arch::is_x86_feature_detected!("fma");
        if width == Width::Avx512 && std::arch::is_x86_feature_detected!("avx512f") && fma {
            // SAFETY: the CPU has AVX-512F and FMA, detected just above.
            return unsafe { avx512(f) };
        }
        if width == Width::Avx2 && std::arch::is_x86_feature_detected!("avx2") && fma {
            // SAFETY: the CPU has AVX2 and FMA, detected just above.
            return unsafe { avx2(f) };
        }
    }
    let _ = width;
    f()
}

/// `run` with the widest instructions this CPU has.
#[inline(always)]
pub(crate) fn widest<R>(f: impl FnOnce() -> R) -> R {
    run(Width::available(), f)
}
