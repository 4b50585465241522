//! What stops a command.

use crate::output::OutputError;
use crate::render::RenderError;
use crate::scene::SceneError;

/// Anything that stops a command, shown as one line `error: ...`.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    #[error("{0}")]
    Usage(String),
    #[error(transparent)]
    Scene(#[from] SceneError),
    #[error(transparent)]
    Render(#[from] RenderError),
    #[error(transparent)]
    Output(#[from] OutputError),
    #[error(transparent)]
    Capture(#[from] crate::capture::CaptureError),
    #[error(transparent)]
    Sweep(#[from] crate::sweep::SweepError),
    #[error(transparent)]
    Picture(#[from] crate::picture::PictureError),
    #[error(transparent)]
    Shader(#[from] crate::render::shaders::ShaderError),
    #[error("{0}")]
    Window(String),
}
