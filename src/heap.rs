//! The process's heap while rendering on a CPU device. lavapipe's threads (its vertex stage
//! and its rasterisers) allocate and free several megabytes a frame for a dense mesh.
//! glibc's allocator hands the free memory at the top of a heap back to the system as
//! soon as it exceeds a threshold (which it raises and lowers as blocks come and go), so the
//! next frame faults every page in again: about 3,500 page faults a frame for the demo bust
//! at 1080p, paid inside the base pass. [`keep_freed_memory`] fixes the threshold high
//! instead, so freed memory is reused.

/// Free memory at the top of a heap is handed back to the system only beyond this much.
#[cfg(all(target_os = "linux", target_env = "gnu"))]
pub const KEPT_FREE_MEMORY: i32 = 256 << 20;

/// Makes the process's allocator (glibc) keep up to [`KEPT_FREE_MEMORY`] of free memory per
/// heap for reuse. Fixing the threshold also stops glibc's dynamic raising of the size from
/// which blocks get their own mapping (128 KiB): such blocks are still unmapped when freed,
/// so the peak memory does not grow. The `sumi` CLI calls this first; a program that links
/// sumi chooses for itself, as it changes the whole process's allocator. Returns whether the
/// allocator took the setting (false on other C libraries and systems, where it does
/// nothing).
pub fn keep_freed_memory() -> bool {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        // SAFETY: `mallopt` takes two integers; glibc applies them under its own lock.
        unsafe { libc::mallopt(libc::M_TRIM_THRESHOLD, KEPT_FREE_MEMORY) == 1 }
    }
    #[cfg(not(all(target_os = "linux", target_env = "gnu")))]
    {
        false
    }
}

#[cfg(test)]
mod tests {
    #[test]
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    fn glibc_takes_the_setting() {
        assert!(super::keep_freed_memory());
        // A block above glibc's mapping threshold (128 KiB) is still usable after it.
        let block = vec![7u8; 4 << 20];
        assert_eq!(
            block.iter().map(|&b| b as usize).sum::<usize>(),
            7 * (4 << 20)
        );
    }
}
