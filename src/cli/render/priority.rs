//! The writer thread's scheduling priority. On lavapipe the renderer's threads keep every
//! core busy through a frame, so a writer at their priority takes its time from the
//! rasteriser; a lower one makes it run in the gaps (readback, submission, the waits
//! between passes) and take turns only when it falls behind: once two frames wait for it,
//! the render loop blocks and the writer has the cores. A lower priority alone does not hand
//! a core back when a rasteriser thread wakes (the writer keeps it for the rest of its
//! scheduler slice), so the writer also yields its core every few EXR blocks while it keeps
//! up with the renderer (`frame_queue`).

/// How much lower than the renderer the writer runs (`nice` steps, Linux).
#[cfg(target_os = "linux")]
const WRITER_NICENESS: libc::c_int = 10;

/// EXR blocks (one line each with RLE) the writer makes between two yields of its core: a
/// 1080p line takes it a few microseconds.
pub const BLOCKS_PER_YIELD: u32 = 8;

/// Lowers the calling thread's priority by [`WRITER_NICENESS`] where the system allows a
/// per-thread one (Linux: `setpriority` on the thread id); elsewhere, or when refused, the
/// thread keeps its priority (a speed matter only). The thread also yields its core after
/// every [`BLOCKS_PER_YIELD`] EXR blocks it writes while `keeping_up` returns true
/// (`sumi::capture::yield_between_blocks`).
pub fn yield_to_renderer(keeping_up: impl Fn() -> bool + 'static) {
    sumi::capture::yield_between_blocks(BLOCKS_PER_YIELD, keeping_up);
    #[cfg(target_os = "linux")]
    // SAFETY: `gettid` and `setpriority` take plain integers and touch no memory of ours.
    unsafe {
        let tid = libc::gettid();
        let current = libc::getpriority(libc::PRIO_PROCESS, tid as libc::id_t);
        libc::setpriority(
            libc::PRIO_PROCESS,
            tid as libc::id_t,
            current.saturating_add(WRITER_NICENESS),
        );
    }
}
