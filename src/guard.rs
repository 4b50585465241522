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
