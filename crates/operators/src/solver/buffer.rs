//! Large factor buffers backed by huge pages where the OS offers them.
//!
//! A mesh factor of tens of megabytes is written once, page by page: with 4 KiB pages that is
//! thousands of page faults, each clearing its page, and they showed as 5–10 % of a one-shot
//! factor-and-solve. Asking Linux for transparent huge pages (`madvise(MADV_HUGEPAGE)`, which
//! is what the common `enabled = madvise` setting waits for) before the first write makes it a
//! few dozen 2 MiB faults.
//! Buffers beyond [`HUGE_MAX_BYTES`] keep ordinary pages (see there). Elsewhere, or when the
//! call fails, the buffer is an ordinary vector.

use super::cholesky::FactorScalar;

/// Below this many bytes a buffer is left to the allocator's ordinary pages.
const HUGE_MIN_BYTES: usize = 4 << 20;
/// Above this many bytes too: with the `defrag = madvise` setting a fault in an
/// advised range compacts memory synchronously when no huge page is free, and a factor of
/// hundreds of megabytes met that often, making the largest factors slower and their time
/// erratic, while factors of tens of megabytes gain (the measurements: `docs/solver.md`).
const HUGE_MAX_BYTES: usize = 64 << 20;

/// A vector of `len` zeros for a factor's values, its pages huge where the OS supports it.
///
/// The zeros come from the allocator's zeroed allocation: a buffer this large is a fresh
/// mapping whose pages the OS zeroes on first touch, so no pass writes zeros ahead of the
/// factor (on the 1M-face LSCM factor that pass was hundreds of megabytes).
pub fn factor_values<T: FactorScalar>(len: usize) -> Vec<T> {
    let Ok(layout) = std::alloc::Layout::array::<T>(len) else {
        // Too large to allocate at all: let the vector report it.
        return vec![T::ZERO; len];
    };
    if layout.size() == 0 {
        return Vec::new();
    }
    // SAFETY: `layout` has a non-zero size. `FactorScalar` is sealed to `f64` and `c64`, for
    // which all-zero bytes are the value zero, so the zeroed allocation holds `len` valid
    // values, allocated by the global allocator with `T`'s layout as `Vec` requires.
    #[allow(unsafe_code)]
    unsafe {
        let ptr = std::alloc::alloc_zeroed(layout);
        if ptr.is_null() {
            std::alloc::handle_alloc_error(layout);
        }
        if (HUGE_MIN_BYTES..=HUGE_MAX_BYTES).contains(&layout.size()) {
            advise_huge(ptr, layout.size());
        }
        Vec::from_raw_parts(ptr.cast::<T>(), len, len)
    }
}

#[cfg(target_os = "linux")]
fn advise_huge(ptr: *mut u8, bytes: usize) {
    const PAGE: usize = 4096;
    let start = (ptr as usize).next_multiple_of(PAGE);
    let end = (ptr as usize + bytes) / PAGE * PAGE;
    if end > start {
        // SAFETY: the range lies inside the vector's own allocation (rounded inwards to whole
        // pages); MADV_HUGEPAGE only changes how its pages are backed, never their contents,
        // and a failure (EINVAL where THP is unavailable) leaves the mapping as it was.
        #[allow(unsafe_code)]
        unsafe {
            libc::madvise(start as *mut libc::c_void, end - start, libc::MADV_HUGEPAGE);
        }
    }
}

#[cfg(not(target_os = "linux"))]
fn advise_huge(_ptr: *mut u8, _bytes: usize) {}

#[cfg(test)]
mod tests {
    #[test]
    fn buffers_are_zeroed_at_any_size() {
        for len in [0, 1, 1000, 1 << 20] {
            let v = super::factor_values::<f64>(len);
            assert_eq!(v.len(), len);
            assert!(v.iter().all(|&x| x == 0.0));
        }
        let c = super::factor_values::<faer::c64>(1 << 19);
        assert!(c.iter().all(|x| x.re == 0.0 && x.im == 0.0));
    }
}
