//! Software prefetch for the streaming passes of a step.
//!
//! A pass such as the DEM drift reads five arrays at once, each element a few cache lines, and
//! does little work per element: the hardware prefetcher, which does not follow a stream across
//! a 4 KiB page boundary, leaves a miss at every page of every stream. Asking for the element a few ahead
//! (`_mm_prefetch` on x86-64, a hint that never faults; nothing elsewhere) overlaps those misses
//! with the work (dem_settling on a Zen 1 EPYC, see the README).

/// Bring every cache line of element `i` of `slice` towards the core (nothing if `i` is beyond
/// the end, or off x86-64).
#[inline(always)]
pub fn prefetch<T>(slice: &[T], i: usize) {
    #[cfg(target_arch = "x86_64")]
    if let Some(x) = slice.get(i) {
        use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
        let p = (x as *const T).cast::<i8>();
        for offset in (0..size_of::<T>()).step_by(64) {
            // SAFETY: a prefetch is a hint: it reads nothing into the program and never faults
            // (the address is within `x` anyway)
            unsafe { _mm_prefetch::<_MM_HINT_T0>(p.wrapping_add(offset)) };
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = (slice, i);
}
