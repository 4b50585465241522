//! What the window asks a file for: each [`FileRequest`] is one purpose, with its dialog's
//! title, filters and kind in one table ([`FileRequest::spec`]), which the desktop's dialog
//! and lightbench's own both show.

/// What a file is asked for.
#[derive(Clone, Debug, PartialEq)]
pub enum FileRequest {
    OpenScene,
    SaveScene {
        suggested: String,
    },
    LoadTexture {
        object: usize,
    },
    /// A normal map (`bump` false) or a bump map for the object.
    LoadRelief {
        object: usize,
        bump: bool,
    },
    AddMesh,
    SaveCapture {
        shot: usize,
        suggested: String,
    },
    SaveAllCaptures,
    ShaderFolder,
}

/// What a dialog picks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pick {
    /// A file that is there.
    Open,
    /// A file name to write (an existing file is replaced once confirmed).
    Save,
    /// A folder.
    Folder,
}

/// A choice of file type: its name and the extensions it takes (the first is added to a name
/// typed without one).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Filter {
    pub name: &'static str,
    pub extensions: &'static [&'static str],
}

/// One dialog: what both the desktop's and lightbench's own show.
#[derive(Clone, Debug, PartialEq)]
pub struct DialogSpec {
    pub title: &'static str,
    pub pick: Pick,
    pub filters: &'static [Filter],
    pub suggested: Option<String>,
}

const SCENES: &[Filter] = &[Filter {
    name: "lightbench scene or capture",
    extensions: &["json", "png", "exr"],
}];
const SCENE_FILES: &[Filter] = &[Filter {
    name: "lightbench scene",
    extensions: &["json"],
}];
const IMAGES: &[Filter] = &[Filter {
    name: "image (PNG, JPEG)",
    extensions: &["png", "jpg", "jpeg"],
}];
const MESHES: &[Filter] = &[Filter {
    name: "mesh (OBJ, glTF)",
    extensions: &["obj", "gltf", "glb"],
}];
const CAPTURES: &[Filter] = &[
    Filter {
        name: "PNG (keeps the scene)",
        extensions: &["png"],
    },
    Filter {
        name: "JPEG",
        extensions: &["jpg", "jpeg"],
    },
    Filter {
        name: "EXR (linear light before tone mapping, keeps the scene)",
        extensions: &["exr"],
    },
];

/// What kind of file a request is for: each kind's dialogs start in the folder the last one of
/// that kind was chosen in (a scene is not looked for in the shader lab's folder).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FileKind {
    Scene,
    Texture,
    Mesh,
    Picture,
    ShaderFolder,
}

impl FileRequest {
    pub fn kind(&self) -> FileKind {
        match self {
            FileRequest::OpenScene | FileRequest::SaveScene { .. } => FileKind::Scene,
            FileRequest::LoadTexture { .. } | FileRequest::LoadRelief { .. } => FileKind::Texture,
            FileRequest::AddMesh => FileKind::Mesh,
            FileRequest::SaveCapture { .. } | FileRequest::SaveAllCaptures => FileKind::Picture,
            FileRequest::ShaderFolder => FileKind::ShaderFolder,
        }
    }

    pub fn spec(&self) -> DialogSpec {
        let (title, pick, filters, suggested) = match self {
            FileRequest::OpenScene => ("Open scene", Pick::Open, SCENES, None),
            FileRequest::SaveScene { suggested } => {
                ("Save scene", Pick::Save, SCENE_FILES, Some(suggested))
            }
            FileRequest::LoadTexture { .. } => ("Load texture", Pick::Open, IMAGES, None),
            FileRequest::LoadRelief { bump: false, .. } => {
                ("Load normal map", Pick::Open, IMAGES, None)
            }
            FileRequest::LoadRelief { bump: true, .. } => {
                ("Load bump map", Pick::Open, IMAGES, None)
            }
            FileRequest::AddMesh => ("Add mesh", Pick::Open, MESHES, None),
            FileRequest::SaveCapture { suggested, .. } => {
                ("Save capture", Pick::Save, CAPTURES, Some(suggested))
            }
            FileRequest::SaveAllCaptures => ("Save all captures to…", Pick::Folder, &[][..], None),
            FileRequest::ShaderFolder => ("Folder for the shaders", Pick::Folder, &[][..], None),
        };
        DialogSpec {
            title,
            pick,
            filters,
            suggested: suggested.cloned(),
        }
    }
}
