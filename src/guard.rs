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
    done: std::rc::Rc<std::cell::RefCell<Option<T>>>,
}

impl<T> Work<T> {
    /// Waits for the work; None where it panicked.
    pub fn join(self) -> Option<T> {
        #[cfg(not(target_arch = "wasm32"))]
        return self.thread.join().ok();
        #[cfg(target_arch = "wasm32")]
        loop {
            if let Some(done) = self.done.borrow_mut().take() {
                return Some(done);
            }
            if !run_started() {
                return None;
            }
        }
    }
}

#[cfg(target_arch = "wasm32")]
thread_local! {
    /// The page's work started and not yet done, oldest first.
    static STARTED: std::cell::RefCell<std::collections::VecDeque<Box<dyn FnOnce()>>> =
        Default::default();
}

/// The web page's oldest work started by [`spawn`], done now; whether more is waiting. The
/// workbench calls it at the start of a frame, so the frame before it was painted with the
/// work's progress bar (the page has one thread: the work holds the page while it runs).
#[cfg(target_arch = "wasm32")]
pub fn run_started() -> bool {
    // Taken out first: the work may start more.
    let next = STARTED.with(|s| s.borrow_mut().pop_front());
    let Some(work) = next else { return false };
    work();
    STARTED.with(|s| !s.borrow().is_empty())
}

/// Whether the web page has work started and not yet done (the page then draws another frame).
#[cfg(target_arch = "wasm32")]
pub fn waiting() -> bool {
    STARTED.with(|s| !s.borrow().is_empty())
}

/// Runs `work` on a thread of its own with [`WORKER_STACK_BYTES`] of stack. The web page has
/// one thread: there the work waits for the next frame's start ([`run_started`]), so the frame
/// that started it is painted first, with its progress bar.
pub fn spawn<T: Send + 'static>(work: impl FnOnce() -> T + Send + 'static) -> Work<T> {
    #[cfg(not(target_arch = "wasm32"))]
    return Work {
        thread: std::thread::Builder::new()
            .stack_size(WORKER_STACK_BYTES)
            .spawn(work)
            .expect("the system cannot start a thread"),
    };
    #[cfg(target_arch = "wasm32")]
    {
        let done = std::rc::Rc::new(std::cell::RefCell::new(None));
        let slot = done.clone();
        STARTED.with(|s| {
            s.borrow_mut()
                .push_back(Box::new(move || *slot.borrow_mut() = Some(work())))
        });
        Work { done }
    }
}

/// How long a step of the web page's own long work may hold the page before it lets the page
/// draw a frame (and take input).
#[cfg(target_arch = "wasm32")]
const FRAME_BUDGET: web_time::Duration = web_time::Duration::from_millis(33);

/// Where long work written as steps (a capture's tiles, a sheet's cells, compare's panes) may
/// let the page draw: the web page has one thread, and its work yields to the browser at
/// [`Pace::breathe`] once a step has held the page past [`FRAME_BUDGET`]. Work on a thread of
/// its own (the desktop's, the command line's) never waits there.
pub struct Pace {
    /// When the page last drew; None: this work never waits.
    #[cfg(target_arch = "wasm32")]
    since: Option<web_time::Instant>,
}

impl Pace {
    /// Work that never waits: on a thread of its own, or done at once ([`at_once`]).
    pub fn never() -> Self {
        Pace {
            #[cfg(target_arch = "wasm32")]
            since: None,
        }
    }

    /// Between two steps: in the web page's own work past its budget, the page draws a frame
    /// before the next step.
    pub async fn breathe(&mut self) {
        #[cfg(target_arch = "wasm32")]
        if let Some(since) = self.since
            && since.elapsed() >= FRAME_BUDGET
        {
            next_task().await;
            self.since = Some(web_time::Instant::now());
        }
    }
}

/// Until the browser's next task: the page paints and handles input in between.
#[cfg(target_arch = "wasm32")]
async fn next_task() {
    let promise = js_sys::Promise::new(&mut |resolve, _| {
        let timed = web_sys::window().map(|w| w.set_timeout_with_callback(&resolve));
        if !matches!(timed, Some(Ok(_))) {
            let _ = resolve.call0(&wasm_bindgen::JsValue::NULL);
        }
    });
    let _ = wasm_bindgen_futures::JsFuture::from(promise).await;
}

/// Runs work written as steps to its end at once (it waits nowhere, its [`Pace`] being
/// [`Pace::never`]): the command line's and the tests' way, and a work thread's.
pub fn at_once<F: std::future::Future>(work: F) -> F::Output {
    let mut work = std::pin::pin!(work);
    let mut context = std::task::Context::from_waker(std::task::Waker::noop());
    loop {
        if let std::task::Poll::Ready(done) = work.as_mut().poll(&mut context) {
            return done;
        }
    }
}

/// Starts work written as steps: on a thread of its own, done at once there; in the web page,
/// step by step on its one thread, the page drawing between steps (its progress bar moving).
pub fn spawn_in_steps<T, F>(work: impl FnOnce(Pace) -> F + Send + 'static) -> Work<T>
where
    T: Send + 'static,
    F: std::future::Future<Output = T> + 'static,
{
    #[cfg(not(target_arch = "wasm32"))]
    return spawn(move || at_once(work(Pace::never())));
    #[cfg(target_arch = "wasm32")]
    {
        let done = std::rc::Rc::new(std::cell::RefCell::new(None));
        let slot = done.clone();
        let pace = Pace {
            since: Some(web_time::Instant::now()),
        };
        wasm_bindgen_futures::spawn_local(async move {
            let outcome = work(pace).await;
            *slot.borrow_mut() = Some(outcome);
        });
        Work { done }
    }
}

/// Work that a frame starts and a later frame takes up, the frame never waiting for it: the
/// GPU's readbacks for the panels (the inspector's pixel, a shadow map's picture). Done at once
/// on the desktop (wgpu waits for the GPU there) and with WebGL; the browser's WebGPU hands a
/// readback over only after the page yields, so there the page goes on drawing and `wake` is
/// called once the work is done.
pub enum Soon<T> {
    Done(Option<T>),
    #[cfg(target_arch = "wasm32")]
    Waiting(std::rc::Rc<std::cell::RefCell<Option<T>>>),
}

impl<T: 'static> Soon<T> {
    pub fn start(
        work: impl std::future::Future<Output = T> + 'static,
        wake: impl FnOnce() + 'static,
    ) -> Soon<T> {
        #[cfg(not(target_arch = "wasm32"))]
        {
            let _ = wake;
            Soon::Done(Some(at_once(work)))
        }
        #[cfg(target_arch = "wasm32")]
        {
            let slot = std::rc::Rc::new(std::cell::RefCell::new(None));
            let done = slot.clone();
            let later = move |value| {
                *done.borrow_mut() = Some(value);
                wake();
            };
            match now_or_later(work, later) {
                Some(value) => Soon::Done(Some(value)),
                None => Soon::Waiting(slot),
            }
        }
    }

    /// What the work gave, once (None before it is done, and after it was taken).
    pub fn take(&mut self) -> Option<T> {
        match self {
            Soon::Done(done) => done.take(),
            #[cfg(target_arch = "wasm32")]
            Soon::Waiting(slot) => slot.borrow_mut().take(),
        }
    }
}

/// `work`'s outcome if it is done at once (always, off the web: it is run to its end there);
/// else, in the web page, None now, and `later` is given the outcome once the browser has
/// answered what the work waits for (the GPU's WebGPU answers only after the page yields).
pub fn now_or_later<T: 'static>(
    work: impl std::future::Future<Output = T> + 'static,
    later: impl FnOnce(T) + 'static,
) -> Option<T> {
    #[cfg(not(target_arch = "wasm32"))]
    {
        let _ = later;
        Some(at_once(work))
    }
    #[cfg(target_arch = "wasm32")]
    {
        let mut work = Box::pin(work);
        let mut context = std::task::Context::from_waker(std::task::Waker::noop());
        match work.as_mut().poll(&mut context) {
            std::task::Poll::Ready(done) => Some(done),
            std::task::Poll::Pending => {
                wasm_bindgen_futures::spawn_local(async move { later(work.await) });
                None
            }
        }
    }
}
