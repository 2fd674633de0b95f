//! Giving the core back between EXR blocks. On a CPU rasteriser (lavapipe) a frame's
//! threads wait on each other many times a frame. A writer thread that holds a core when one
//! of them wakes can keep it for the rest of its scheduler slice, however low its priority,
//! and the whole pass waits. A thread that calls [`yield_between_blocks`] yields its core
//! (`sched_yield`) after every few blocks it makes, so a woken rasteriser thread gets the
//! core within a few blocks' time. Yielding when no other thread waits costs one system call.
//!
//! Yielding also hands the core to every other busy process, so a writer that yields on a
//! loaded machine falls behind. The caller says when yielding is worth it (a condition
//! checked at each due block): the writer of `sumi render` yields only while it keeps up
//! with the renderer; once it is behind, the renderer will wait for it anyway, and it keeps
//! the core.

use std::cell::{Cell, RefCell};

/// When a thread yields: after every `every` blocks, while `worth_it` says so.
struct Courtesy {
    every: u32,
    worth_it: Box<dyn Fn() -> bool>,
}

thread_local! {
    /// This thread's setting (none: it never yields).
    static COURTESY: RefCell<Option<Courtesy>> = const { RefCell::new(None) };
    /// Blocks made on this thread since its last yield.
    static SINCE: Cell<u32> = const { Cell::new(0) };
}

/// Makes the calling thread yield its core after every `every` blocks of the EXR files it
/// writes with [`super::write_exr_streamed`], when `worth_it` returns true at such a block.
/// `every` 0 (and the default): never.
pub fn yield_between_blocks(every: u32, worth_it: impl Fn() -> bool + 'static) {
    COURTESY.with(|c| {
        *c.borrow_mut() = (every > 0).then(|| Courtesy {
            every,
            worth_it: Box::new(worth_it),
        })
    });
    SINCE.with(|s| s.set(0));
}

/// Counts one block made on this thread; yields and returns true when it is the `every`-th
/// since the last yield and the thread's condition holds.
pub(super) fn block_made() -> bool {
    let due = COURTESY.with(|c| {
        c.borrow().as_ref().is_some_and(|c| {
            let n = SINCE.with(|s| {
                let n = s.get() + 1;
                s.set(n % c.every);
                n
            });
            n == c.every && (c.worth_it)()
        })
    });
    if due {
        std::thread::yield_now();
    }
    due
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::rc::Rc;

    #[test]
    fn a_thread_yields_after_every_nth_block_while_its_condition_holds() {
        let yields = |blocks: usize| (0..blocks).filter(|_| block_made()).count();
        assert_eq!(yields(20), 0, "never by default");
        let worth_it = Rc::new(Cell::new(true));
        let condition = || {
            let w = worth_it.clone();
            move || w.get()
        };
        yield_between_blocks(3, condition());
        let pattern: Vec<bool> = (0..7).map(|_| block_made()).collect();
        assert_eq!(
            pattern,
            [false, false, true, false, false, true, false],
            "the third block, then every third"
        );
        worth_it.set(false);
        assert_eq!(yields(12), 0, "not while the condition is false");
        worth_it.set(true);
        assert_eq!(yields(6), 2);
        yield_between_blocks(1, condition());
        assert_eq!(yields(5), 5);
        let other = std::thread::spawn(|| (0..9).filter(|_| block_made()).count());
        assert_eq!(
            other.join().unwrap(),
            0,
            "the setting is the calling thread's"
        );
        yield_between_blocks(0, condition());
        assert_eq!(yields(9), 0);
    }
}
