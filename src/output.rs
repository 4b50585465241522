//! Writing images: PNG, JPEG or EXR by the file's extension, whole or not at all (a temporary
//! file in the same folder, renamed over the target only once it is complete).

use std::io::Write;
use std::path::Path;

use image::RgbaImage;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ImageFormat {
    Png,
    Jpeg {
        quality: u8,
    },
    /// OpenEXR: the lit value in linear light (after exposure, before tone mapping).
    Exr {
        float: ExrFloat,
    },
}

/// The floats an EXR holds.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ExrFloat {
    /// 16-bit (half): what most tools expect, half the size.
    #[default]
    Half,
    /// 32-bit.
    Full,
}

impl ExrFloat {
    /// 16 or 32.
    pub fn bits(self) -> u32 {
        match self {
            ExrFloat::Half => 16,
            ExrFloat::Full => 32,
        }
    }

    /// 16 → half, 32 → full; any other number is an error that says what is allowed.
    pub fn from_bits(bits: u32) -> Result<ExrFloat, String> {
        match bits {
            16 => Ok(ExrFloat::Half),
            32 => Ok(ExrFloat::Full),
            other => Err(format!(
                "an EXR holds 16-bit (half) or 32-bit floats, got {other}"
            )),
        }
    }
}

#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    #[error("cannot tell the image format of {0}: name it .png, .jpg, .jpeg or .exr")]
    UnknownFormat(String),
    #[error("JPEG quality must be 1 to 100, got {0}")]
    JpegQuality(u8),
    #[error("cannot encode {path}: {message}")]
    Encode { path: String, message: String },
    #[error("cannot write {path}: {message}")]
    Write { path: String, message: String },
}

impl ImageFormat {
    /// The format `path`'s extension names (an EXR in half floats).
    pub fn from_path(path: &Path, jpeg_quality: u8) -> Result<ImageFormat, OutputError> {
        let extension = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match extension.as_deref() {
            Some("png") => Ok(ImageFormat::Png),
            Some("jpg" | "jpeg") if (1..=100).contains(&jpeg_quality) => Ok(ImageFormat::Jpeg {
                quality: jpeg_quality,
            }),
            Some("jpg" | "jpeg") => Err(OutputError::JpegQuality(jpeg_quality)),
            Some("exr") => Ok(ImageFormat::Exr {
                float: ExrFloat::Half,
            }),
            _ => Err(OutputError::UnknownFormat(path.display().to_string())),
        }
    }
}

/// Encodes `image` as a JPEG of `quality` into memory (JPEG has no alpha: it is dropped).
pub fn encode_jpeg(image: &RgbaImage, quality: u8) -> Result<Vec<u8>, image::ImageError> {
    let mut bytes = Vec::new();
    let rgb = image::DynamicImage::ImageRgba8(image.clone()).to_rgb8();
    image::codecs::jpeg::JpegEncoder::new_with_quality(&mut bytes, quality).encode_image(&rgb)?;
    Ok(bytes)
}

/// A file being written: a temporary file in the target's folder, renamed over the target by
/// [`AtomicFile::commit`]. Dropped without a commit, it vanishes and the target is untouched.
#[cfg(not(target_arch = "wasm32"))]
pub struct AtomicFile {
    path: std::path::PathBuf,
    file: tempfile::NamedTempFile,
    _registration: Registration,
}

fn write_error(path: &Path, e: std::io::Error) -> OutputError {
    // tempfile appends the temporary file's name, which means nothing to the user.
    let message = e.to_string();
    let message = message
        .split(" at path ")
        .next()
        .unwrap_or_default()
        .to_string();
    OutputError::Write {
        path: path.display().to_string(),
        message,
    }
}

#[cfg(not(target_arch = "wasm32"))]
impl AtomicFile {
    /// A file that will replace `path`. A symbolic link is followed: its target is written
    /// (the link stays a link); an existing file's permissions are kept. The new file replaces
    /// the old one by name, so other hard links to the old one keep the old contents.
    pub fn create(path: &Path) -> Result<AtomicFile, OutputError> {
        let target = follow_links(path);
        // A device, a pipe or a folder is never replaced by a picture (as root, a link to
        // /dev/null would have replaced /dev/null).
        if let Ok(meta) = std::fs::metadata(&target)
            && !meta.is_file()
        {
            return Err(OutputError::Write {
                path: path.display().to_string(),
                message: format!(
                    "{} is not a regular file (a device, a pipe or a folder): give a file's name",
                    target.display()
                ),
            });
        }
        let dir = match target.parent() {
            Some(dir) if !dir.as_os_str().is_empty() => dir,
            _ => Path::new("."),
        };
        if !dir.is_dir() {
            return Err(OutputError::Write {
                path: path.display().to_string(),
                message: format!("the folder {} does not exist", dir.display()),
            });
        }
        remove_stale_parts(dir);
        let mut builder = tempfile::Builder::new();
        // Named for this process, so that a later run can tell one left by a process that is
        // gone (stopped by a signal that cannot be caught, or by SIGQUIT) and remove it.
        let prefix = format!("{PART_PREFIX}{}-", std::process::id());
        builder.prefix(&prefix).suffix(PART_SUFFIX);
        // An image is not a secret: the usual permissions (0666 less the umask), not 0600;
        // or those of the file it replaces.
        #[cfg(unix)]
        builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
        let file = builder.tempfile_in(dir).map_err(|e| write_error(path, e))?;
        if let Ok(existing) = std::fs::metadata(&target) {
            file.as_file()
                .set_permissions(existing.permissions())
                .map_err(|e| write_error(path, e))?;
        }
        Ok(AtomicFile {
            path: target,
            _registration: Registration::new(file.path()),
            file,
        })
    }

    pub fn as_file_mut(&mut self) -> &mut std::fs::File {
        self.file.as_file_mut()
    }

    /// Flushes to disk and puts the file in place.
    pub fn commit(self) -> Result<(), OutputError> {
        let path = self.path;
        self.file
            .as_file()
            .sync_all()
            .map_err(|e| write_error(&path, e))?;
        self.file
            .persist(&path)
            .map_err(|e| write_error(&path, e.error))?;
        Ok(())
    }
}

/// A temporary file's place in [`TEMPORARIES`], given up when dropped: committed or not, the
/// file is then no longer this process's to clean up.
#[cfg(not(target_arch = "wasm32"))]
struct Registration(std::path::PathBuf);

#[cfg(not(target_arch = "wasm32"))]
impl Registration {
    fn new(path: &Path) -> Registration {
        temporaries().push(path.to_path_buf());
        Registration(path.to_path_buf())
    }
}

#[cfg(not(target_arch = "wasm32"))]
impl Drop for Registration {
    fn drop(&mut self) {
        temporaries().retain(|f| *f != self.0);
    }
}

/// Where `path` leads: the file a chain of symbolic links ends at (even if it does not exist
/// yet), or `path` itself.
#[cfg(not(target_arch = "wasm32"))]
fn follow_links(path: &Path) -> std::path::PathBuf {
    let mut at = path.to_path_buf();
    for _ in 0..40 {
        match std::fs::read_link(&at) {
            Ok(next) => {
                at = match at.parent() {
                    Some(dir) if next.is_relative() => dir.join(next),
                    _ => next,
                }
            }
            Err(_) => break,
        }
    }
    at
}

/// What lightbench's temporary files are called: `.lightbench-PID-XXXXXX.part`.
#[cfg(not(target_arch = "wasm32"))]
const PART_PREFIX: &str = ".lightbench-";
#[cfg(not(target_arch = "wasm32"))]
const PART_SUFFIX: &str = ".part";

/// How old a temporary file of a process that is gone must be before it is removed (a process
/// just started could have taken the number of one that stopped).
#[cfg(not(target_arch = "wasm32"))]
const STALE_PART_SECONDS: u64 = 60;

/// Removes from `dir` the temporary files lightbench processes that are no longer running left
/// there, older than [`STALE_PART_SECONDS`]. Where it cannot tell whether a process runs (no
/// `/proc`), it removes nothing.
#[cfg(not(target_arch = "wasm32"))]
fn remove_stale_parts(dir: &Path) {
    let proc = Path::new("/proc/self");
    if !proc.exists() {
        return;
    }
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let own = std::process::id();
    for entry in entries.flatten().take(crate::limits::MAX_FOLDER_ENTRIES) {
        let name = entry.file_name();
        let Some(name) = name.to_str() else { continue };
        let Some(pid) = name
            .strip_prefix(PART_PREFIX)
            .filter(|n| n.ends_with(PART_SUFFIX))
            .and_then(|rest| rest.split_once('-'))
            .and_then(|(pid, _)| pid.parse::<u32>().ok())
        else {
            continue;
        };
        let gone = pid != own && !Path::new(&format!("/proc/{pid}")).exists();
        let old = entry
            .metadata()
            .and_then(|m| m.modified())
            .ok()
            .and_then(|t| t.elapsed().ok())
            .is_some_and(|age| age.as_secs() >= STALE_PART_SECONDS);
        let is_file = entry.file_type().is_ok_and(|t| t.is_file());
        if gone && old && is_file {
            let _ = std::fs::remove_file(entry.path());
        }
    }
}

/// Temporary files being written, removed if the process is stopped by a signal.
static TEMPORARIES: std::sync::Mutex<Vec<std::path::PathBuf>> = std::sync::Mutex::new(Vec::new());

fn temporaries() -> std::sync::MutexGuard<'static, Vec<std::path::PathBuf>> {
    TEMPORARIES.lock().unwrap_or_else(|p| p.into_inner())
}

/// Removes every temporary file still being written: for a process stopped by SIGINT,
/// SIGTERM or SIGHUP (SIGKILL cannot be caught).
pub fn remove_temporaries() {
    let files = std::mem::take(&mut *temporaries());
    for file in files {
        let _ = std::fs::remove_file(file);
    }
}

/// The web page's file being written: kept in memory, it becomes the page's file (a download,
/// where it is one) when committed, whole; dropped, nothing was written.
#[cfg(target_arch = "wasm32")]
pub struct AtomicFile {
    path: std::path::PathBuf,
    bytes: std::io::Cursor<Vec<u8>>,
}

#[cfg(target_arch = "wasm32")]
impl AtomicFile {
    pub fn create(path: &Path) -> Result<AtomicFile, OutputError> {
        Ok(AtomicFile {
            path: path.to_path_buf(),
            bytes: std::io::Cursor::new(Vec::new()),
        })
    }

    pub fn as_file_mut(&mut self) -> &mut std::io::Cursor<Vec<u8>> {
        &mut self.bytes
    }

    pub fn commit(self) -> Result<(), OutputError> {
        crate::page_files::put(&self.path, self.bytes.into_inner().into()).map_err(|message| {
            OutputError::Write {
                path: self.path.display().to_string(),
                message,
            }
        })
    }
}

/// Writes `bytes` to `path` atomically: either the whole file appears or nothing changes.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let mut file = AtomicFile::create(path)?;
    file.as_file_mut()
        .write_all(bytes)
        .map_err(|e| write_error(path, e))?;
    file.commit()
}

/// Encodes `image` as a JPEG and writes it to `path`, whole or not at all.
pub fn save_jpeg(image: &RgbaImage, path: &Path, quality: u8) -> Result<(), OutputError> {
    let bytes = encode_jpeg(image, quality).map_err(|e| OutputError::Encode {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    write_atomically(path, &bytes)
}
