//! Work the workbench does off the UI thread when it could take longer than a frame:
//! loading, analysis, the order sweep and the error models all go through `Job`.
//! A job started on a thread wakes the UI when it ends, so its result shows at once
//! rather than at the next mouse move.

use std::sync::mpsc::{Receiver, TryRecvError, channel};

/// Below this many measurements an analysis (or a sweep step, or the error models)
/// finishes within a frame, so it runs inline.
pub(crate) const INLINE_MEASUREMENTS: usize = 200_000;

/// Drops `value` on a thread of its own. Freeing a replaced report of a day's trial
/// (millions of residuals in hundreds of thousands of buffers) takes longer than a
/// frame; the UI thread only hands it over.
pub(crate) fn drop_off_thread<T: Send + 'static>(value: T) {
    std::thread::spawn(move || drop(value));
}

/// One piece of work, done inline or on a thread, for the inputs `key` names.
pub(crate) struct Job<K, T> {
    key: K,
    state: State<T>,
}

enum State<T> {
    /// Done inline; taken by the first poll.
    Done(Option<T>),
    Running(Receiver<T>),
}

/// What [`Job::poll`] found.
pub(crate) enum Poll<T> {
    Running,
    Done(T),
    /// The worker ended without a result (it panicked).
    Lost,
}

impl<K: PartialEq, T: Send + 'static> Job<K, T> {
    /// Runs `work` now when `inline`, else on a thread that repaints `waker` when done.
    pub fn start(
        key: K,
        inline: bool,
        waker: Option<&egui::Context>,
        work: impl FnOnce() -> T + Send + 'static,
    ) -> Self {
        if inline {
            return Job {
                key,
                state: State::Done(Some(work())),
            };
        }
        let (sender, receiver) = channel();
        let waker = waker.cloned();
        std::thread::spawn(move || {
            // The receiver is gone when a newer job replaced this one: nothing to tell.
            let _ = sender.send(work());
            if let Some(ctx) = waker {
                ctx.request_repaint();
            }
        });
        Job {
            key,
            state: State::Running(receiver),
        }
    }

    /// Whether this job is for these inputs.
    pub fn is_for(&self, key: &K) -> bool {
        self.key == *key
    }

    pub fn is_running(&self) -> bool {
        matches!(self.state, State::Running(_))
    }

    /// Takes the job out of `slot` once it has ended: its key, and its result (`None`
    /// when the worker ended without one). `None` while it runs or when there is none.
    pub fn take_ended(slot: &mut Option<Self>) -> Option<(K, Option<T>)> {
        let result = match slot.as_mut()?.poll() {
            Poll::Running => return None,
            Poll::Done(value) => Some(value),
            Poll::Lost => None,
        };
        slot.take().map(|job| (job.key, result))
    }

    /// Takes the result once it is there (once: a second poll finds it lost).
    pub fn poll(&mut self) -> Poll<T> {
        match &mut self.state {
            State::Done(value) => value.take().map_or(Poll::Lost, Poll::Done),
            State::Running(receiver) => match receiver.try_recv() {
                Ok(value) => Poll::Done(value),
                Err(TryRecvError::Empty) => Poll::Running,
                Err(TryRecvError::Disconnected) => Poll::Lost,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wait<T>(job: &mut Job<(), T>) -> Option<T>
    where
        T: Send + 'static,
    {
        for _ in 0..500 {
            match job.poll() {
                Poll::Running => std::thread::sleep(std::time::Duration::from_millis(2)),
                Poll::Done(value) => return Some(value),
                Poll::Lost => return None,
            }
        }
        None
    }

    #[test]
    fn a_job_on_a_thread_wakes_the_ui_when_it_ends() {
        let ctx = egui::Context::default();
        // A new context asks for its first frames; run them until it is idle.
        for _ in 0..10 {
            if !ctx.has_requested_repaint() {
                break;
            }
            let mut output = ctx.run_ui(egui::RawInput::default(), |_| {});
            output.textures_delta.clear();
        }
        assert!(!ctx.has_requested_repaint(), "idle before the job");
        let mut job = Job::start((), false, Some(&ctx), || 6 * 7);
        assert_eq!(wait(&mut job), Some(42));
        assert!(ctx.has_requested_repaint(), "the worker asked for a frame");
    }

    #[test]
    fn an_inline_job_is_done_at_once_and_a_lost_worker_is_reported() {
        let mut job = Job::start((), true, None, || "done");
        assert!(!job.is_running());
        assert!(matches!(job.poll(), Poll::Done("done")));
        let mut lost: Job<(), ()> = Job::start((), false, None, || panic!("worker fails"));
        assert!(wait(&mut lost).is_none());
    }
}
