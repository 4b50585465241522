#[cfg(not(target_arch = "wasm32"))]
use std::process::ExitCode;

/// The command line and the window.
#[cfg(not(target_arch = "wasm32"))]
fn main() -> ExitCode {
    // Mesa's Vulkan device-select layer probes for a Wayland display and complains on stderr
    // when there is none; wgpu chooses the adapter itself, so the layer is not needed.
    if std::env::var_os("NODEVICE_SELECT").is_none() {
        // SAFETY: first thing in main, before any other thread exists.
        unsafe { std::env::set_var("NODEVICE_SELECT", "1") };
    }
    let log = env_logger::Builder::from_env(
        env_logger::Env::default()
            // naga's errors are a shader's, said once in lightbench's words.
            .default_filter_or("lightbench=warn,wgpu_core=error,wgpu_hal=off,naga=off"),
    )
    .build();
    // rfd's errors are how the window knows the desktop's file dialog could not be shown,
    // whether or not the log shows them.
    log::set_max_level(log.filter().max(log::LevelFilter::Error));
    #[cfg(feature = "window")]
    let log = lightbench::app::NotingDialogErrors(log);
    let _ = log::set_boxed_logger(Box::new(log));
    // A panic is a bug, but the user still gets one line and exit code 1, not a trace.
    std::panic::set_hook(Box::new(|info| {
        eprintln!("error: internal error (please report it): {info}");
        std::process::exit(1);
    }));
    // Stopped by SIGINT, SIGTERM or SIGHUP: no half-written output is left behind (a file
    // being written is a temporary one until it is complete). SIGKILL cannot be caught.
    let _ = ctrlc::set_handler(|| {
        lightbench::output::remove_temporaries();
        std::process::exit(130);
    });
    match lightbench::cli::run(std::env::args_os()) {
        Ok(Some(text)) => {
            print!("{text}");
            ExitCode::SUCCESS
        }
        Ok(None) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {error}");
            ExitCode::FAILURE
        }
    }
}

/// The web page (web/build): the workbench on the page's canvas; started in the page's worker
/// (web/page_worker.js), the jobs it does: mesh files read, pictures decoded.
#[cfg(all(target_arch = "wasm32", feature = "window"))]
fn main() {
    if lightbench::page_worker::in_worker() {
        lightbench::page_worker::serve(|job, input, progress| match job {
            lightbench::mesh::worker::JOB => lightbench::mesh::worker::answer(input, progress),
            lightbench::render::PICTURE_JOB => lightbench::render::answer_picture(input),
            _ => Err(format!("the page's worker has no job called {job}")),
        });
    } else {
        lightbench::app::web::start();
    }
}
