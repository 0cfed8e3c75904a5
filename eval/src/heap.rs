//! The process's heap policy: keep freed memory for reuse.
//!
//! burn's CPU backend allocates a fresh buffer, often of megabytes, for
//! every tensor of a training step and frees it soon after. glibc's malloc
//! by default serves such blocks with `mmap` and gives them back to the
//! system when freed (or trims the heap's top), so the next step touches
//! new zeroed pages: measured, a quarter of a training epoch went to page
//! faults and their zeroing (docs/notes/2026-12-21-training-heap.md). Blocks up to
//! 32 MB (glibc's largest threshold on 64-bit) now come from the heap, whose
//! top is given back only past 2 GB free. This changes where memory comes
//! from, never a result.

/// Sets the policy; call once, first thing in `main`. A no-op on targets
/// without glibc.
pub fn keep_freed_memory() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: mallopt only sets the allocator's tunables; called before any
    // other thread exists.
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, 32 << 20);
        libc::mallopt(libc::M_TRIM_THRESHOLD, libc::c_int::MAX);
    }
}
