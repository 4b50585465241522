//! What a scene names outside itself, as names and paths: textures (built in, files, images
//! inside mesh files) and mesh files. Nothing here reads a file; `assets` decodes textures and
//! `mesh` reads meshes.

use std::path::{Path, PathBuf};

/// The textures built into the binary, by the name `builtin:NAME` gives them.
#[derive(
    Clone,
    Copy,
    Debug,
    PartialEq,
    Eq,
    Hash,
    strum::VariantArray,
    strum::IntoStaticStr,
    strum::EnumString,
)]
#[strum(serialize_all = "snake_case")]
pub enum BuiltinTexture {
    /// The course's wooden floor, planks running along s.
    Wood,
    /// The wood made to tile along s and t (the course's floor, repeated).
    Planks,
    /// A planet in equirectangular projection, for the sphere.
    Sphere,
    /// A normal map of bricks in running bond, for a `normal_map`.
    BricksNormal,
    /// A normal map of 8 × 8 round bumps, for a `normal_map`.
    BumpsNormal,
    /// The same bumps as heights, for a `bump_map`.
    BumpsHeight,
}

/// What a picture is read as: the surface colour C, or a relief map's normals or heights (the
/// same file read two ways is two textures on the GPU).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Role {
    Colour,
    Normals,
    Heights,
}

impl Role {
    /// The material's field that names it.
    pub fn field(self) -> &'static str {
        match self {
            Role::Colour => "texture",
            Role::Normals => "normal_map",
            Role::Heights => "bump_map",
        }
    }
}

impl BuiltinTexture {
    /// What it is made to be read as (the Material panel offers it there).
    pub const fn role(self) -> Role {
        match self {
            BuiltinTexture::Wood | BuiltinTexture::Planks | BuiltinTexture::Sphere => Role::Colour,
            BuiltinTexture::BricksNormal | BuiltinTexture::BumpsNormal => Role::Normals,
            BuiltinTexture::BumpsHeight => Role::Heights,
        }
    }

    pub const ALL: &'static [BuiltinTexture] = <BuiltinTexture as strum::VariantArray>::VARIANTS;

    /// Its name in `builtin:NAME`.
    pub fn name(self) -> &'static str {
        self.into()
    }

    pub fn named(name: &str) -> Option<BuiltinTexture> {
        name.parse().ok()
    }

    /// "builtin:wood, builtin:planks, builtin:sphere", for error messages.
    pub fn names() -> String {
        BuiltinTexture::ALL
            .iter()
            .map(|t| format!("builtin:{}", t.name()))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// Where a texture named in a scene lives.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum TextureSource {
    /// `builtin:NAME`; a name that is none of [`BuiltinTexture`] is an error when it is read.
    Builtin(String),
    File(PathBuf),
    /// Image `image` inside a glTF file (its binary chunk or a data: URI), named
    /// `FILE#imageN`.
    Embedded {
        file: PathBuf,
        image: usize,
    },
}

/// How an image inside a glTF file is named: `model.glb#image0`.
const EMBEDDED_MARK: &str = "#image";

impl TextureSource {
    /// `builtin:NAME`, or a path resolved against `base_dir` (the scene file's folder).
    pub fn resolve(spec: &str, base_dir: &Path) -> TextureSource {
        if let Some(name) = spec.strip_prefix("builtin:") {
            return TextureSource::Builtin(name.to_string());
        }
        if let Some((file, image)) = spec.rsplit_once(EMBEDDED_MARK)
            && let Ok(image) = image.parse()
            && MeshFormat::of(Path::new(file)).is_ok()
        {
            return TextureSource::Embedded {
                file: base_dir.join(file),
                image,
            };
        }
        TextureSource::File(base_dir.join(spec))
    }
}

impl std::fmt::Display for TextureSource {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            TextureSource::Builtin(name) => write!(f, "builtin:{name}"),
            TextureSource::File(path) => write!(f, "{}", path.display()),
            TextureSource::Embedded { file, image } => {
                write!(f, "{}{EMBEDDED_MARK}{image}", file.display())
            }
        }
    }
}

/// The mesh file formats lightbench reads, told by a file's extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MeshFormat {
    /// `.obj`, with its MTL.
    Obj,
    /// `.gltf` with its buffers, or `.glb`.
    Gltf,
}

impl MeshFormat {
    /// The format of the file at `path`, or why lightbench does not read it as a mesh.
    pub fn of(path: &Path) -> Result<MeshFormat, NotAMesh> {
        let extension = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match extension.as_deref() {
            Some("obj") => Ok(MeshFormat::Obj),
            Some("gltf" | "glb") => Ok(MeshFormat::Gltf),
            Some(other) => Err(NotAMesh::Extension(other.to_string())),
            None => Err(NotAMesh::NoExtension),
        }
    }
}

/// Why a file is not read as a mesh: its extension.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum NotAMesh {
    #[error("lightbench reads OBJ (.obj) and glTF (.gltf, .glb) meshes, not .{0} files")]
    Extension(String),
    #[error(
        "lightbench reads OBJ (.obj) and glTF (.gltf, .glb) meshes; this file has no extension"
    )]
    NoExtension,
}
