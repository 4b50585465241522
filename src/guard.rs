//! Running a decoder or parser that panics on some damaged input it should refuse: the panic
//! is answered as "damaged", with nothing printed, so the person gets one line and loses
//! nothing.

thread_local! {
    /// Whether this thread is inside [`without_panic`]: its panics are answered, not printed.
    static QUIET: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Runs `work`, which panics on some damaged input it should refuse (the png crate 0.18.1 does
/// on a palette image whose data runs short, found by the texture fuzz target): None for a
/// panic, with nothing printed, so the person gets the one-line error and nothing is lost.
pub fn without_panic<T>(work: impl FnOnce() -> T) -> Option<T> {
    static HOOK: std::sync::Once = std::sync::Once::new();
    HOOK.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !QUIET.with(|q| q.get()) {
                previous(info);
            }
        }));
    });
    QUIET.with(|q| q.set(true));
    let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(work));
    QUIET.with(|q| q.set(false));
    outcome.ok()
}

/// The stack of the window's work threads: the main thread's 8 MiB, not a spawned thread's
/// 2 MiB, so a parser that recurses on deep input (naga on a long expression: the shader
/// checks bound it for 8 MiB) fails no sooner there than on the command line.
#[cfg(not(target_arch = "wasm32"))]
const WORKER_STACK_BYTES: usize = 8 << 20;

/// Work started by [`spawn`], and what it gives back once done.
pub struct Work<T> {
    #[cfg(not(target_arch = "wasm32"))]
    thread: std::thread::JoinHandle<T>,
    #[cfg(target_arch = "wasm32")]
    done: T,
}

impl<T> Work<T> {
    /// Waits for the work; None where it panicked.
    pub fn join(self) -> Option<T> {
        #[cfg(not(target_arch = "wasm32"))]
        return self.thread.join().ok();
        #[cfg(target_arch = "wasm32")]
        return Some(self.done);
    }
}

/// Runs `work` on a thread of its own with [`WORKER_STACK_BYTES`] of stack. The web page has
/// one thread: there the work is done before this returns (what it sends is there the next
/// frame, as on the desktop).
pub fn spawn<T: Send + 'static>(work: impl FnOnce() -> T + Send + 'static) -> Work<T> {
    #[cfg(not(target_arch = "wasm32"))]
    return Work {
        thread: std::thread::Builder::new()
            .stack_size(WORKER_STACK_BYTES)
            .spawn(work)
            .expect("the system cannot start a thread"),
    };
    #[cfg(target_arch = "wasm32")]
    return Work { done: work() };
}
