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
    /// Whether this CPU has the instructions of `self` (with FMA for the
    /// vector widths): the one place the lane code detects them.
    pub fn supported(self) -> bool {
        #[cfg(target_arch = "x86_64")]
        {
            let fma = std::arch::is_x86_feature_detected!("fma");
            match self {
                Width::Baseline => true,
                Width::Avx2 => std::arch::is_x86_feature_detected!("avx2") && fma,
                Width::Avx512 => std::arch::is_x86_feature_detected!("avx512f") && fma,
            }
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            self == Width::Baseline
        }
    }

    /// The widest this CPU has.
    pub fn available() -> Width {
        [Width::Avx512, Width::Avx2].into_iter().find(|w| w.supported()).unwrap_or(Width::Baseline)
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
        if width.supported() {
            match width {
                // SAFETY: the CPU has AVX-512F and FMA (`supported`).
                Width::Avx512 => return unsafe { avx512(f) },
                // SAFETY: the CPU has AVX2 and FMA (`supported`).
                Width::Avx2 => return unsafe { avx2(f) },
                Width::Baseline => {}
            }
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
