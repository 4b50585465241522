//! What every picture lightbench writes carries: its [`Metadata`] (the scene, the capture
//! settings, a compare picture's panes or a sheet's sweep, as plain data), the JSON it is
//! written as and read back from (one limit for both), and [`PictureError`].

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::capture::{CaptureError, CaptureSettings};
use crate::compare::Compare;
use crate::limits::{self, MAX_METADATA_BYTES};
use crate::output::OutputError;
use crate::scene::{Scene, SceneError};
use crate::sweep::{SweepError, SweepSpec};

/// The PNG text chunk (iTXt) keyword, and the EXR header's string attribute, that holds a
/// picture's [`Metadata`].
pub const METADATA_KEYWORD: &str = "lightbench";

/// What a picture's PNG carries: enough to make it again.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Metadata {
    pub lightbench_version: String,
    pub capture: CaptureSettings,
    pub scene: Scene,
    /// A contact sheet's sweep; its cells render with `capture`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sweep: Option<SweepSpec>,
    /// A picture of compare mode's panes.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub compare: Option<Compare>,
    /// The scene shader, where it was not the built-in one (the shader lab): `--from` draws
    /// with it again.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shader: Option<crate::render::shaders::CustomShader>,
}

impl Metadata {
    /// A capture of `scene` with `settings`; texture paths made absolute, so `--from` finds
    /// them from anywhere.
    pub fn of_capture(scene: &Scene, base_dir: &Path, settings: &CaptureSettings) -> Metadata {
        Metadata {
            lightbench_version: env!("CARGO_PKG_VERSION").to_string(),
            capture: settings.clone(),
            scene: scene.with_file_paths(base_dir, None),
            sweep: None,
            compare: None,
            shader: None,
        }
    }

    /// A picture of compare mode's panes.
    pub fn of_compare(
        scene: &Scene,
        base_dir: &Path,
        compare: &Compare,
        settings: &CaptureSettings,
    ) -> Metadata {
        Metadata {
            compare: Some(compare.clone()),
            ..Metadata::of_capture(scene, base_dir, settings)
        }
    }

    /// A contact sheet: the base scene, the cells' settings and the spec.
    pub fn of_sweep(scene: &Scene, base_dir: &Path, spec: &SweepSpec) -> Metadata {
        Metadata {
            sweep: Some(spec.clone()),
            ..Metadata::of_capture(scene, base_dir, &spec.cell_settings())
        }
    }

    /// What the picture shows, in a few words: "1280x720, no supersampling, opaque".
    pub fn describe(&self) -> String {
        let c = &self.capture;
        if let Some(spec) = &self.sweep {
            return format!(
                "a sweep of {} cells of {}x{}",
                spec.columns() * spec.rows(),
                spec.cell[0],
                spec.cell[1]
            );
        }
        if let Some(compare) = &self.compare {
            return format!("{} panes in {}x{}", compare.panes.len(), c.width, c.height);
        }
        let supersample = if c.supersample == 1 {
            "no supersampling".to_string()
        } else {
            format!("supersample {0}×{0}", c.supersample)
        };
        format!(
            "{}x{}, {supersample}, {}",
            c.width,
            c.height,
            if c.transparent {
                "transparent"
            } else {
                "opaque"
            }
        )
    }
}

/// Why a picture was not made, read or written. A cancel is its own variant.
#[derive(Debug, thiserror::Error)]
pub enum PictureError {
    #[error("cancelled")]
    Cancelled,
    #[error(transparent)]
    Capture(CaptureError),
    #[error(transparent)]
    Sweep(SweepError),
    #[error(transparent)]
    Output(#[from] OutputError),
    #[error(transparent)]
    TooLarge(#[from] limits::TooLargeForMemory),
    #[error(transparent)]
    Metadata(#[from] PngError),
    /// A picture file that cannot be used: the path, and why.
    #[error("{path}: {message}")]
    File { path: String, message: String },
}

impl From<CaptureError> for PictureError {
    fn from(e: CaptureError) -> PictureError {
        match e {
            CaptureError::Cancelled => PictureError::Cancelled,
            other => PictureError::Capture(other),
        }
    }
}

impl From<SweepError> for PictureError {
    fn from(e: SweepError) -> PictureError {
        match e {
            SweepError::Capture(CaptureError::Cancelled) => PictureError::Cancelled,
            other => PictureError::Sweep(other),
        }
    }
}

/// `metadata` as the JSON a picture carries: what lightbench writes, it reads back, so the
/// reader's limit is the writer's.
pub(super) fn metadata_json(metadata: &Metadata) -> Result<String, PngError> {
    let json = serde_json::to_string(metadata).expect("metadata serialises");
    if json.len() > MAX_METADATA_BYTES {
        return Err(PngError::MetadataTooLarge { bytes: json.len() });
    }
    Ok(json)
}

/// Why a picture's PNG (or EXR) cannot be made.
#[derive(Debug, thiserror::Error)]
pub enum PngError {
    #[error(
        "the scene is too large to embed in the picture ({:.1} MiB of metadata, at most {} MiB)",
        *.bytes as f64 / (1 << 20) as f64,
        MAX_METADATA_BYTES >> 20
    )]
    MetadataTooLarge { bytes: usize },
    #[error("{0}")]
    Png(#[from] png::EncodingError),
}

/// A picture's metadata from its JSON `text`, checked as what a person types is.
pub(super) fn metadata_of(text: &str, name: &str) -> Result<Metadata, PictureError> {
    let error = |message: String| PictureError::File {
        path: name.to_string(),
        message,
    };
    let metadata: Metadata = serde_json::from_str(text)
        .map_err(|e| error(format!("malformed lightbench metadata: {e}")))?;
    metadata
        .scene
        .validate()
        .map_err(|e: SceneError| error(format!("its scene is invalid: {e}")))?;
    // What a picture says passes the same checks as what a person types.
    metadata.capture.check().map_err(|e| error(e.to_string()))?;
    if let Some(spec) = &metadata.sweep {
        spec.check_against(&metadata.scene)
            .map_err(|e| error(format!("its sweep is invalid: {e}")))?;
    }
    if let Some(compare) = &metadata.compare {
        compare
            .check(&metadata.scene)
            .map_err(|e| error(format!("its compare panes are invalid: {e}")))?;
    }
    Ok(metadata)
}
