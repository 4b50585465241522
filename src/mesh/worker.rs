//! Mesh files read by the web page's worker (`page_worker`), so that the page draws while a
//! large one is read (a grid of 320,000 triangles: its OBJ parsed, its normals and MikkTSpace's
//! tangents made, its BVH built, seconds in all). The page hands over the file and what it is
//! read with; the worker reads it with the desktop's readers and answers with the model packed
//! (`mesh::packed`); the page only copies it in.

#[cfg(target_arch = "wasm32")]
use super::{MeshFileError, Model};
use super::{file, packed};
#[cfg(target_arch = "wasm32")]
use crate::scene::MeshFile;

/// The worker's job that reads a mesh file.
pub const JOB: &str = "mesh";

/// Reads the mesh file at `path` as `options` say, in the worker; in the page itself where
/// there is none. `progress` hears the share done, 0 to 1.
#[cfg(target_arch = "wasm32")]
pub async fn read(
    path: &std::path::Path,
    options: &MeshFile,
    progress: impl Fn(f32) + 'static,
) -> Result<Model, MeshFileError> {
    use crate::page_worker::Outcome;
    let fail = MeshFileError::at(path);
    let asked = MeshFile {
        path: path.display().to_string(),
        ..options.clone()
    };
    let progress = std::rc::Rc::new(progress);
    let told = progress.clone();
    let input = packed::pack_options(&asked);
    let files = crate::page_worker::file_and_named(path);
    match crate::page_worker::run(JOB, &input, files, move |share| told(share)).await {
        Outcome::Answer(Ok(model)) => packed::unpack(&model).map_err(fail),
        Outcome::Answer(Err(message)) => Err(fail(message)),
        Outcome::GaveUp => Err(fail("it is damaged (its reader gave up on it)".into())),
        Outcome::NoWorker => file::load(path, options, &|share| progress(share)),
    }
}

/// The worker's side of [`JOB`]: reads the file `input` names (packed options) from the files
/// handed over, and packs its model; why not, in the words after the file's name.
pub fn answer(input: &[u8], progress: &dyn Fn(f32)) -> Result<Vec<u8>, String> {
    let options = packed::unpack_options(input)?;
    let model = file::load(std::path::Path::new(&options.path), &options, progress)
        .map_err(|e| e.message)?;
    Ok(packed::pack(&model))
}
