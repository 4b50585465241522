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
const WORKER_STACK_BYTES: usize = 8 << 20;

/// Runs `work` on a thread of its own with [`WORKER_STACK_BYTES`] of stack.
pub fn spawn<T: Send + 'static>(
    work: impl FnOnce() -> T + Send + 'static,
) -> std::thread::JoinHandle<T> {
    std::thread::Builder::new()
        .stack_size(WORKER_STACK_BYTES)
        .spawn(work)
        .expect("the system cannot start a thread")
}
