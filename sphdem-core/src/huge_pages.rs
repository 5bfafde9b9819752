//! Large arrays on transparent huge pages.
//!
//! A step streams arrays of several megabytes (the grains' motion, their predicted contact
//! states, the lists): with 4 KiB pages each array spans a thousand pages and more, and a pass
//! over the arrays of a step needs more translations than the TLB of a core holds (on a Zen 1
//! EPYC, 1 536 L2 TLB entries, 6 MiB of 4 KiB pages). With 2 MiB pages it needs a few dozen.
//! Linux gives an anonymous mapping huge pages where it is advised to (`MADV_HUGEPAGE`) when
//! `/sys/kernel/mm/transparent_hugepage/enabled` is `madvise` (the usual default) or `always`;
//! with `never`, or on other systems, the advice is not given or ignored and nothing changes.
//!
//! [`HugePages`] is the process's global allocator (cargo feature `huge-pages`, on by default;
//! a program with its own global allocator turns it off): an allocation of at least
//! [`HUGE_PAGE`] bytes is aligned to a huge page and advised, any smaller one goes to the system
//! allocator as it is. Results do not depend on it (no arithmetic reads an address).

use std::alloc::{GlobalAlloc, Layout, System};

/// The size of a huge page on x86-64 and aarch64 Linux: allocations of at least this size are
/// aligned to it and advised.
pub const HUGE_PAGE: usize = 2 << 20;

/// The global allocator of this module: the system allocator, with allocations of at least
/// [`HUGE_PAGE`] bytes aligned to a huge page and advised for huge pages.
pub struct HugePages;

/// The layout the system allocator is given for `layout`: aligned to a huge page if it is
/// at least one (none if that rounds the size beyond what a layout can hold).
#[inline]
fn system_layout(layout: Layout) -> Option<Layout> {
    if layout.size() >= HUGE_PAGE && layout.align() < HUGE_PAGE {
        Layout::from_size_align(layout.size(), HUGE_PAGE).ok()
    } else {
        Some(layout)
    }
}

/// Advise the `size` bytes from `p` (a huge-page-aligned allocation) for huge pages.
#[inline]
fn advise(p: *mut u8, size: usize) {
    #[cfg(target_os = "linux")]
    // SAFETY: [p, p + size) is one allocation, page-aligned; the advice changes no content
    unsafe {
        libc::madvise(p.cast(), size, libc::MADV_HUGEPAGE);
    }
    #[cfg(not(target_os = "linux"))]
    let _ = (p, size);
}

/// A block for `layout` from the system allocator's `system_alloc` (`alloc` or `alloc_zeroed`),
/// aligned to a huge page and advised for huge pages if it is at least one.
///
/// # Safety
/// The contract of [`GlobalAlloc::alloc`] (a layout of non-zero size).
#[inline]
unsafe fn allocate(layout: Layout, system_alloc: unsafe fn(&System, Layout) -> *mut u8) -> *mut u8 {
    let Some(system) = system_layout(layout) else {
        return std::ptr::null_mut();
    };
    // SAFETY: the caller's contract (a non-zero size), which `system` keeps
    let p = unsafe { system_alloc(&System, system) };
    if !p.is_null() && system.size() >= HUGE_PAGE {
        advise(p, system.size());
    }
    p
}

// SAFETY: every block comes from the system allocator, and is returned to it with the layout
// it was allocated with ([`system_layout`] of the caller's layout, a function of it alone; a
// layout it has none for is never allocated).
unsafe impl GlobalAlloc for HugePages {
    #[inline]
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // SAFETY: the caller's contract
        unsafe { allocate(layout, <System as GlobalAlloc>::alloc) }
    }

    #[inline]
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        // SAFETY: the caller's contract
        unsafe { allocate(layout, <System as GlobalAlloc>::alloc_zeroed) }
    }

    #[inline]
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` was allocated with `system_layout(layout)` (see the impl), which exists
        if let Some(system) = system_layout(layout) {
            unsafe { System.dealloc(ptr, system) }
        }
    }

    #[inline]
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if layout.size() < HUGE_PAGE && new_size < HUGE_PAGE {
            // SAFETY: both layouts are the system's own
            return unsafe { System.realloc(ptr, layout, new_size) };
        }
        // SAFETY: the caller's contract: `new_size`, rounded up to `layout.align()`, does not
        // overflow isize
        let new_layout = unsafe { Layout::from_size_align_unchecked(new_size, layout.align()) };
        // SAFETY: a new block, the old one's bytes copied into it up to the smaller size, then
        // the old one returned
        unsafe {
            let new = self.alloc(new_layout);
            if !new.is_null() {
                std::ptr::copy_nonoverlapping(ptr, new, layout.size().min(new_size));
                self.dealloc(ptr, layout);
            }
            new
        }
    }
}

#[cfg(feature = "huge-pages")]
#[global_allocator]
static ALLOCATOR: HugePages = HugePages;

#[cfg(test)]
mod tests {
    use super::HUGE_PAGE;

    #[test]
    fn large_arrays_sit_on_huge_page_boundaries_and_keep_their_contents_when_they_grow() {
        // a small vector growing past the threshold, then a large one growing further and
        // shrinking below it: the contents survive each move
        let mut v: Vec<u64> = (0..1000).collect();
        v.extend(1000..(HUGE_PAGE as u64 / 8 + 10));
        if cfg!(feature = "huge-pages") {
            assert_eq!(
                v.as_ptr() as usize % HUGE_PAGE,
                0,
                "a large array is aligned"
            );
        }
        v.reserve_exact(3 * HUGE_PAGE / 8);
        assert!(v.iter().enumerate().all(|(i, &x)| x == i as u64));
        v.truncate(100);
        v.shrink_to_fit();
        assert!(v.iter().enumerate().all(|(i, &x)| x == i as u64));
        let zeroed = vec![0u32; HUGE_PAGE];
        assert!(zeroed.iter().all(|&x| x == 0));
        if cfg!(feature = "huge-pages") {
            assert_eq!(zeroed.as_ptr() as usize % HUGE_PAGE, 0);
        }
    }
}
