//! What a picture asks to be trusted with beyond its scene's values. A picture may come from
//! anyone, and sending one must not run code on the receiver's machine, show them their own
//! files, or keep their machine busy for minutes: its own shader, files outside its folder and
//! a capture that costs more than [`MAX_UNASKED_DRAWN_PIXELS`] are used only with the user's
//! say-so (`--trust-picture` on the command line; the window asks).

use std::path::{Component, Path, PathBuf};

use super::Metadata;
use crate::render::shaders::CustomShader;
use crate::scene::{Shape, TextureSource, folder_of as folder};

/// The most pixels a picture's capture may have drawn (its size times the supersampling's
/// square) before the user is asked: about 16 s on a CPU rasteriser. 8192 × 8192, or 4096 ×
/// 4096 supersampled twice.
pub const MAX_UNASKED_DRAWN_PIXELS: u64 = 1 << 26;

/// What a picture asks for.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Asks {
    /// The shader it was drawn with, where it is not the built-in one.
    pub shader: Option<CustomShader>,
    /// The files its scene names outside its folder, as named.
    pub outside: Vec<String>,
    /// The pixels its capture draws, where more than [`MAX_UNASKED_DRAWN_PIXELS`].
    pub drawn_pixels: Option<u64>,
}

impl Asks {
    pub fn is_empty(&self) -> bool {
        *self == Asks::default()
    }

    /// Each ask, as a line for a person.
    pub fn lines(&self, picture: &Path) -> Vec<String> {
        let mut lines = Vec::new();
        if let Some(shader) = &self.shader {
            lines.push(format!(
                "it was drawn with a shader of its own (from {}), which is code that runs on \
                 this GPU",
                shader.origin()
            ));
        }
        for file in &self.outside {
            lines.push(format!(
                "it names {file}, outside its folder ({})",
                folder(picture).display()
            ));
        }
        if let Some(pixels) = self.drawn_pixels {
            lines.push(format!(
                "its capture draws {} megapixels, more than the {} a picture may without asking",
                pixels / 1_000_000,
                MAX_UNASKED_DRAWN_PIXELS / 1_000_000
            ));
        }
        lines
    }
}

/// What the picture at `picture`, whose metadata is `metadata`, asks for. Nothing is read: a
/// path outside the folder is refused before it is tried, so the answer says nothing of
/// whether such a file exists.
pub fn asks(metadata: &Metadata, picture: &Path) -> Asks {
    let dir = folder(picture);
    let mut outside = Vec::new();
    for object in &metadata.scene.objects {
        // Each file as the scene names it, and where that leads.
        let pictures =
            object
                .material
                .pictures(&dir)
                .filter_map(|(named, source, _)| match source {
                    TextureSource::File(file) | TextureSource::Embedded { file, .. } => {
                        Some((named.to_string(), file))
                    }
                    TextureSource::Builtin(_) => None,
                });
        let mesh = match &object.shape {
            Shape::Mesh(mesh) => Some((mesh.path.clone(), dir.join(&mesh.path))),
            _ => None,
        };
        for (named, file) in pictures.chain(mesh) {
            if !inside(&dir, &file) && !outside.contains(&named) {
                outside.push(named);
            }
        }
    }
    let capture = &metadata.capture;
    let drawn = u64::from(capture.width)
        * u64::from(capture.height)
        * u64::from(capture.supersample).pow(2);
    Asks {
        shader: metadata.shader.clone(),
        outside,
        drawn_pixels: (drawn > MAX_UNASKED_DRAWN_PIXELS).then_some(drawn),
    }
}

/// Whether `file` lies in `dir` or below it: by its name (`..` and absolute paths leading out
/// are outside, whether or not they exist), and where it exists, by where its links lead.
fn inside(dir: &Path, file: &Path) -> bool {
    let (Ok(dir), Ok(file)) = (std::path::absolute(dir), std::path::absolute(file)) else {
        return false;
    };
    let (dir, file) = (lexical(&dir), lexical(&file));
    if !file.starts_with(&dir) {
        return false;
    }
    match (std::fs::canonicalize(&dir), std::fs::canonicalize(&file)) {
        (Ok(dir), Ok(file)) => file.starts_with(dir),
        // Not there: reading it fails, inside the folder.
        _ => true,
    }
}

/// `path` with `.` and `..` folded away by name.
fn lexical(path: &Path) -> PathBuf {
    let mut folded = PathBuf::new();
    for part in path.components() {
        match part {
            Component::CurDir => {}
            Component::ParentDir => {
                folded.pop();
            }
            other => folded.push(other),
        }
    }
    folded
}
