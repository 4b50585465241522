//! Every limit lightbench keeps to bound time and memory, stated once. Each is named in the
//! error a person gets when they pass it.

/// The largest side of a picture (a capture, a compare picture, a sheet), in pixels.
pub const MAX_PICTURE_SIDE: u32 = 65_536;

/// The most pixels a picture made whole in memory may have (a JPEG, a compare picture, a
/// contact sheet): 2^28 pixels, 1 GiB of RGBA. A PNG capture is streamed in tiles and not
/// bound by it.
#[cfg(not(target_arch = "wasm32"))]
pub const MAX_IN_MEMORY_PIXELS: u64 = 1 << 28;
/// In the web page, 2^26 pixels (8192 × 8192), 256 MiB of RGBA, any picture: the page's memory
/// is WebAssembly's (4 GiB at most, a browser may give a tab less) and holds every file the
/// page has, a PNG it writes too.
#[cfg(target_arch = "wasm32")]
pub const MAX_IN_MEMORY_PIXELS: u64 = 1 << 26;

/// The web page's files (those given to it and those it wrote: pictures, downloads) are in its
/// memory: at most 1 GiB of them together (kept by `page_files`, the layer below).
#[cfg(target_arch = "wasm32")]
pub use crate::page_files::MAX_FILES_BYTES as MAX_PAGE_FILES_BYTES;

/// The largest image put on the clipboard, in pixels (it is copied whole, twice).
pub const MAX_CLIPBOARD_PIXELS: u64 = 8192 * 8192;

/// The most entries lightbench's own file dialog lists in one folder (the rest can be typed).
pub const MAX_FOLDER_ENTRIES: usize = 10_000;

/// The largest metadata chunk read back from a picture: a scene is a few kilobytes.
pub const MAX_METADATA_BYTES: usize = 4 << 20;

/// The largest scene file read, in bytes: a scene of the most objects is far smaller.
pub const MAX_SCENE_FILE_BYTES: u64 = 16 << 20;

/// The largest texture file read, in bytes (its decoded pixels are bounded separately).
pub const MAX_TEXTURE_FILE_BYTES: u64 = 512 << 20;

/// The largest side of a texture, in pixels.
pub const MAX_TEXTURE_SIDE: u32 = 16384;

/// The most memory decoding one texture may take.
pub const MAX_TEXTURE_BYTES: u64 = 1 << 30;

/// The largest side of a normal or bump map: held as half floats, 8 bytes a texel, on the GPU
/// and for the CPU's reference (512 MiB each at the most).
pub const MAX_RELIEF_SIDE: u32 = 8192;

/// Opening a scene whose textures have more pixels than this decodes them on a thread of its
/// own, so the window keeps drawing (2048 × 2048: about 50 ms of decoding here).
pub const DECODE_IN_BACKGROUND_PIXELS: u64 = 2048 * 2048;

/// The largest tessellation accepted for one object, in quads (2048 × 2048).
pub const MAX_QUADS: u64 = 2048 * 2048;

/// The most quads of all a scene's objects together: two of the largest objects (about 1 GiB
/// of meshes on the CPU and the GPU together).
pub const MAX_SCENE_QUADS: u64 = 2 * MAX_QUADS;

/// The most triangles of all a scene's objects together, its meshes' included.
pub const MAX_SCENE_TRIANGLES: u64 = 2 * MAX_SCENE_QUADS;

/// The most objects a scene may have.
pub const MAX_OBJECTS: usize = 1000;

/// The most triangles one mesh file may have.
pub const MAX_MESH_TRIANGLES: u64 = 5_000_000;

/// The memory reading a mesh file takes at its peak, per triangle (the file's text, the
/// reader's tables, the corners with their normals and tangents, MikkTSpace's tables, the mesh,
/// its ray-cast tree, its copy for the GPU): measured 820 MB for an OBJ grid of a million
/// triangles with texture coordinates (614 MB without, where no tangents are made). The
/// largest mesh takes about 4.5 GB; a file is refused before it is parsed where that would not
/// fit in [`memory_left`].
pub const MESH_BYTES_PER_TRIANGLE: u64 = 896;

/// How many more bytes this process may take: the least of what its address-space limit
/// leaves (`ulimit -v`) and what the system has available; None where neither is known.
pub fn memory_left() -> Option<u64> {
    let field = |text: &str, name: &str| {
        text.lines()
            .find_map(|l| l.strip_prefix(name))
            .and_then(|rest| rest.split_whitespace().next()?.parse::<u64>().ok())
    };
    let read = |file| std::fs::read_to_string(file).unwrap_or_default();
    let available = field(&read("/proc/meminfo"), "MemAvailable:").map(|kb| kb << 10);
    let limit = field(&read("/proc/self/limits"), "Max address space");
    let used = field(&read("/proc/self/status"), "VmSize:").map(|kb| kb << 10);
    let under_limit = limit.zip(used).map(|(l, u)| l.saturating_sub(u));
    match (available, under_limit) {
        (Some(a), Some(l)) => Some(a.min(l)),
        (a, l) => a.or(l),
    }
}

/// The largest mesh file read (an OBJ of the most triangles is about 300 MiB).
pub const MAX_MESH_FILE_BYTES: u64 = 1 << 30;

/// Materials an OBJ's MTL files may define in all (each MTL is read once however often the OBJ
/// names it).
pub const MAX_MTL_MATERIALS: usize = 10_000;

/// Opening a mesh file larger than this reads it on a thread of its own, with progress.
pub const LOAD_IN_BACKGROUND_BYTES: u64 = 1 << 20;

/// Lights a scene may have: what the shader's uniform holds (OpenGL's classic minimum).
pub const MAX_LIGHTS: usize = 8;

/// How long one draw (a frame, a tile) may take on the GPU before it is abandoned with an
/// error: 60 s, or `LIGHTBENCH_DRAW_SECONDS` (a slow machine's large tiles). A 2048 × 2048
/// tile of the course's scene takes about a second on a CPU rasteriser.
pub fn draw_seconds() -> u64 {
    std::env::var("LIGHTBENCH_DRAW_SECONDS")
        .ok()
        .and_then(|s| s.trim().parse().ok())
        .filter(|&s| s > 0)
        .unwrap_or(60)
}

/// The most memory a view's shadow maps take: every shadowed light's layers (a point light's
/// six) at the largest `map_size` among them, 4 bytes a texel. One 8192 map is 256 MiB.
pub const MAX_SHADOW_MAP_BYTES: u64 = 1 << 30;

/// What a picture made whole in memory takes at its peak, per pixel (measured at 8192 × 8192
/// over the process's own): a JPEG, its RGBA pixels, their RGB copy and the encoder's, 12
/// bytes; a compare picture or a sheet, the panes' and the whole's, 8; a capture held whole, 4.
pub const JPEG_BYTES_PER_PIXEL: u64 = 12;
pub const COMPOSED_BYTES_PER_PIXEL: u64 = 8;
pub const RGBA_BYTES_PER_PIXEL: u64 = 4;

/// A picture too large to make whole in memory: the error that names the rule it breaks.
#[derive(Debug, thiserror::Error)]
#[error(
    "a {width}x{height} {what} is made whole in memory, about {:.1} GB, {}: {advice}",
    *.bytes as f64 / 1e9,
    match .left {
        Some(left) => format!("and this process may take {:.1} GB more", *left as f64 / 1e9),
        None => format!("more than its {} megapixels allowed", MAX_IN_MEMORY_PIXELS >> 20),
    }
)]
pub struct TooLargeForMemory {
    pub width: u32,
    pub height: u32,
    pub bytes: u64,
    /// What the process may take, where that is what it breaks (else the pixels' limit).
    pub left: Option<u64>,
    pub what: &'static str,
    pub advice: &'static str,
}

/// Checks a picture of `width`×`height` made whole in memory, `bytes_per_pixel` at its peak,
/// against [`MAX_IN_MEMORY_PIXELS`] and against what the process may take
/// ([`memory_left`]); `what` and `advice` go into the error.
pub fn check_in_memory(
    width: u32,
    height: u32,
    bytes_per_pixel: u64,
    what: &'static str,
    advice: &'static str,
) -> Result<(), TooLargeForMemory> {
    let pixels = u64::from(width) * u64::from(height);
    let bytes = pixels * bytes_per_pixel;
    let left = memory_left().filter(|&left| bytes > left);
    if pixels <= MAX_IN_MEMORY_PIXELS && left.is_none() {
        return Ok(());
    }
    Err(TooLargeForMemory {
        width,
        height,
        bytes,
        left,
        what,
        advice,
    })
}

/// Why a file could not be read whole, in words the file's name goes before.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    #[error("it is a folder, not a file")]
    Folder,
    #[error("it is not a regular file (a pipe or a device cannot be read)")]
    NotRegular,
    #[error("it is {:.1} MiB, larger than the {} MiB allowed", *.size as f64 / f64::from(1 << 20), .max >> 20)]
    TooLarge { size: u64, max: u64 },
    #[error("{0}")]
    Io(#[from] std::io::Error),
}

/// A file opened to be read: the system's, or in the web page one it was given.
#[cfg(not(target_arch = "wasm32"))]
pub type OpenFile = std::fs::File;
#[cfg(target_arch = "wasm32")]
pub type OpenFile = std::io::Cursor<std::sync::Arc<[u8]>>;

/// Opens `path` to be read (where a stream is read, not the whole file at once).
pub fn open_file(path: &std::path::Path) -> std::io::Result<OpenFile> {
    #[cfg(not(target_arch = "wasm32"))]
    return std::fs::File::open(path);
    #[cfg(target_arch = "wasm32")]
    return crate::page_files::get(path)
        .map(std::io::Cursor::new)
        .ok_or_else(not_given);
}

/// Why the web page cannot read a file: it has only those it was given.
#[cfg(target_arch = "wasm32")]
fn not_given() -> std::io::Error {
    std::io::Error::new(
        std::io::ErrorKind::NotFound,
        "the page was not given it (pick or drop it together with the files that name it)",
    )
}

/// Reads a whole file of at most `max` bytes, in the web page from the files it was given.
#[cfg(target_arch = "wasm32")]
pub fn read_file(path: &std::path::Path, max: u64) -> Result<Vec<u8>, ReadError> {
    if crate::page_files::is_folder(path) {
        return Err(ReadError::Folder);
    }
    let bytes = crate::page_files::get(path).ok_or_else(not_given)?;
    if bytes.len() as u64 > max {
        return Err(ReadError::TooLarge {
            size: bytes.len() as u64,
            max,
        });
    }
    Ok(bytes.to_vec())
}

/// Reads a whole file of at most `max` bytes. Only regular files are read (a FIFO or a device
/// would block or never end), and the size is checked before reading, then enforced while
/// reading (a file that grows).
#[cfg(not(target_arch = "wasm32"))]
pub fn read_file(path: &std::path::Path, max: u64) -> Result<Vec<u8>, ReadError> {
    use std::io::Read;
    let meta = std::fs::metadata(path)?;
    if !meta.is_file() {
        return Err(if meta.is_dir() {
            ReadError::Folder
        } else {
            ReadError::NotRegular
        });
    }
    if meta.len() > max {
        return Err(ReadError::TooLarge {
            size: meta.len(),
            max,
        });
    }
    let file = std::fs::File::open(path)?;
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    file.take(max + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > max {
        return Err(ReadError::TooLarge {
            size: bytes.len() as u64,
            max,
        });
    }
    Ok(bytes)
}
