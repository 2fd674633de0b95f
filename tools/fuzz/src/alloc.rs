//! A counting global allocator: live heap, peak live heap and the largest single request,
//! which the runner resets before each input. Install it in a binary with
//! `#[global_allocator] static A: sumi_fuzz::alloc::Counting = sumi_fuzz::alloc::Counting;`.
//!
//! The counters are process-wide; the runner's main thread only waits while an input loads,
//! so what they show between a reset and a reading is (almost all) the input's work.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);
static LARGEST: AtomicUsize = AtomicUsize::new(0);
static INSTALLED: AtomicBool = AtomicBool::new(false);

/// Single requests above this are refused (null), which aborts the process rather than let
/// a hostile input take the machine down; the input is then left in the scratch folder.
pub const HARD_CAP: usize = 8 << 30;

/// A request that would take the live heap over this is refused too: the machine is shared,
/// and an input that decodes without bound must abort the fuzzer, not exhaust memory.
pub const LIVE_CAP: usize = 10 << 30;

fn refused(size: usize) -> bool {
    if size > HARD_CAP || LIVE.load(Ordering::Relaxed).saturating_add(size) > LIVE_CAP {
        LARGEST.fetch_max(size, Ordering::Relaxed);
        return true;
    }
    false
}

/// The counting allocator (a wrapper of the system allocator).
pub struct Counting;

fn grew(size: usize) {
    INSTALLED.store(true, Ordering::Relaxed);
    let live = LIVE.fetch_add(size, Ordering::Relaxed) + size;
    PEAK.fetch_max(live, Ordering::Relaxed);
    LARGEST.fetch_max(size, Ordering::Relaxed);
}

// SAFETY: every call is forwarded to `System` with the same layout; the counters are atomics.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if refused(layout.size()) {
            return std::ptr::null_mut();
        }
        let p = System.alloc(layout);
        if !p.is_null() {
            grew(layout.size());
        }
        p
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        if refused(layout.size()) {
            return std::ptr::null_mut();
        }
        let p = System.alloc_zeroed(layout);
        if !p.is_null() {
            grew(layout.size());
        }
        p
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout);
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if refused(new_size.saturating_sub(layout.size())) || new_size > HARD_CAP {
            return std::ptr::null_mut();
        }
        let p = System.realloc(ptr, layout, new_size);
        if !p.is_null() {
            LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
            grew(new_size);
        }
        p
    }
}

/// What the counters saw since the last [`reset`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Usage {
    /// Peak live heap above the live heap at the reset, in bytes.
    pub peak: usize,
    /// The largest single allocation (or reallocation) request, in bytes.
    pub largest: usize,
}

/// Whether [`Counting`] is the global allocator (it has counted something).
pub fn installed() -> bool {
    INSTALLED.load(Ordering::Relaxed)
}

/// Starts a new measurement; returns the baseline to pass to [`read`].
pub fn reset() -> usize {
    let live = LIVE.load(Ordering::Relaxed);
    PEAK.store(live, Ordering::Relaxed);
    LARGEST.store(0, Ordering::Relaxed);
    live
}

/// The usage since the [`reset`] that returned `baseline`.
pub fn read(baseline: usize) -> Usage {
    Usage {
        peak: PEAK.load(Ordering::Relaxed).saturating_sub(baseline),
        largest: LARGEST.load(Ordering::Relaxed),
    }
}
