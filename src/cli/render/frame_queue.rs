//! The bounded queue from a render loop to its writer thread. It counts the frames that
//! wait in it, so the writer can tell whether it keeps up with the renderer: it does while
//! it had to wait for the frame it writes and no other frame has come since. A writer that
//! keeps up yields its core every few EXR blocks (see `priority`); one that is behind keeps
//! it, since the renderer will wait for it anyway.

use anyhow::{anyhow, Result};
use std::cell::Cell;
use std::rc::Rc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc::{sync_channel, Receiver, SyncSender, TryRecvError};
use std::sync::Arc;

/// The render loop's end of a [`frame_queue`].
pub struct FrameSender<T> {
    sender: SyncSender<T>,
    waiting: Arc<AtomicUsize>,
}

/// The writer thread's end of a [`frame_queue`].
pub struct FrameReceiver<T> {
    receiver: Receiver<T>,
    waiting: Arc<AtomicUsize>,
}

/// A queue that holds up to `bound` items beyond the one the writer has taken.
pub fn frame_queue<T>(bound: usize) -> (FrameSender<T>, FrameReceiver<T>) {
    let (sender, receiver) = sync_channel(bound);
    let waiting = Arc::new(AtomicUsize::new(0));
    (
        FrameSender {
            sender,
            waiting: waiting.clone(),
        },
        FrameReceiver { receiver, waiting },
    )
}

impl<T> FrameSender<T> {
    /// Queues an item; blocks while the queue is full. An error when the writer has gone.
    pub fn send(&self, item: T) -> Result<()> {
        self.waiting.fetch_add(1, Ordering::Relaxed);
        self.sender.send(item).map_err(|_| {
            self.waiting.fetch_sub(1, Ordering::Relaxed);
            anyhow!("the writer thread stopped")
        })
    }
}

impl<T> FrameReceiver<T> {
    /// The items as they come, until every sender is gone. The calling thread runs at the
    /// writer's lower priority from now on and yields its core between EXR blocks while it
    /// keeps up ([`super::priority::yield_to_renderer`]).
    pub fn into_writer_iter(self) -> impl Iterator<Item = T> {
        let waited = Rc::new(Cell::new(true));
        let (was_waited, behind) = (waited.clone(), self.waiting.clone());
        super::priority::yield_to_renderer(move || {
            was_waited.get() && behind.load(Ordering::Relaxed) == 0
        });
        std::iter::from_fn(move || {
            let item = match self.receiver.try_recv() {
                Ok(item) => {
                    waited.set(false);
                    item
                }
                Err(TryRecvError::Empty) => {
                    let item = self.receiver.recv().ok()?;
                    waited.set(true);
                    item
                }
                Err(TryRecvError::Disconnected) => return None,
            };
            self.waiting.fetch_sub(1, Ordering::Relaxed);
            Some(item)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn items_arrive_in_order_and_the_count_returns_to_zero() {
        let (sender, receiver) = frame_queue::<u32>(2);
        let waiting = sender.waiting.clone();
        let writer = std::thread::spawn(move || receiver.into_writer_iter().collect::<Vec<_>>());
        for i in 0..50 {
            sender.send(i).unwrap();
        }
        drop(sender);
        assert_eq!(writer.join().unwrap(), (0..50).collect::<Vec<_>>());
        assert_eq!(waiting.load(Ordering::Relaxed), 0);
    }

    #[test]
    fn sending_to_a_gone_writer_is_an_error_and_not_counted() {
        let (sender, receiver) = frame_queue::<u32>(2);
        drop(receiver);
        assert!(sender.send(1).is_err());
        assert_eq!(sender.waiting.load(Ordering::Relaxed), 0);
    }
}
