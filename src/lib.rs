//! lightbench: a lighting workbench for the course's Phong model.
//!
//! ```text
//!  scene file (JSON) ──► Scene (plain data) ◄── the window's panels edit it
//!                           │
//!                           ▼
//!          Renderer::render(&Scene, &Target, encoder)   ◄── one code path
//!         ┌─────────────────┼──────────────────┬───────────────────────┐
//!         ▼                 ▼                  ▼                       ▼
//!   viewport callback   captures (tiles,   CLI `render`         tests (GPU pixels vs the
//!   (window, `app`)     `capture`)         (headless)           CPU formula in `shading`)
//! ```
//!
//! The modules, lowest first: each uses only the modules before it in [`LAYERS`] (a test reads
//! every file's paths and fails on one that uses a later module, or on files that use one
//! another).
//!
//! - `page_files` (the web page's only): the files a page has, in memory; `page_worker` (the
//!   page's only): its worker, a second instance of its WebAssembly that does the jobs no steps
//!   can cut (a mesh file read, a picture decoded) while the page draws.
//! - [`limits`]: every limit on time and memory, stated once; [`color`]: sRGB bytes and the
//!   sRGB curve, once; [`guard`]: decoders that panic on damaged input, answered as damaged;
//!   [`output`]: writing files whole or not at all; [`text`]: the labels lightbench draws.
//! - [`scene`]: the scene as plain serde data by concept (camera, lights, materials, shading
//!   modes, objects, what it names outside itself, validation, the file format, errors in its
//!   words, edits of one field).
//! - [`assets`]: textures decoded, built-in and from files.
//! - [`relief`]: normal and bump maps made into what the shader reads, and the CPU reference
//!   of how it samples them and bends N.
//! - [`mesh`]: parametric surfaces, the teapot, mesh files, their models, and the one ray
//!   caster.
//! - [`shadow`]: where each shadowed light's map looks from, a point looked up in it (the CPU
//!   twin of the shader's), and the exact shadow by a ray to the light.
//! - [`tone`]: exposure and the tone mappers (the CPU reference of the shader's).
//! - [`brdf`]: the specular models (the course's Phong and Blinn-Phong, their normalized forms,
//!   GGX), one light's term each and its directional albedo.
//! - [`shading`]: the CPU reference of the shader's maths.
//! - [`render`]: wgpu: the device's shared [`render::GpuCache`] and its pipelines, one view's
//!   [`render::Renderer`], targets, readback.
//! - [`inspect`]: one pixel's colour taken apart in the formula's terms (the pixel inspector).
//! - [`capture`]: any size in tiles, supersampling, transparency: pixels, not files.
//! - [`compare`]: 2 to 4 panes of one scene, each with its own exponent and shading.
//! - [`sweep`]: contact sheets that vary one or two fields.
//! - [`picture`]: what a picture file is (metadata, PNG, previews) and making one.
//! - [`app`] and [`cli`]: the eframe window and the command line.

#[cfg(feature = "window")]
pub mod app;
pub mod assets;
pub mod brdf;
pub mod capture;
pub mod cli;
pub mod color;
pub mod compare;
pub mod guard;
pub mod inspect;
pub mod limits;
pub mod mesh;
pub mod output;
#[cfg(target_arch = "wasm32")]
pub mod page_files;
#[cfg(target_arch = "wasm32")]
pub mod page_worker;
pub mod picture;
pub mod relief;
pub mod render;
pub mod scene;
pub mod shading;
pub mod shadow;
pub mod sweep;
pub mod text;
pub mod tone;

/// The library's modules, lowest first: each may use only those before it.
pub const LAYERS: &[&str] = &[
    "page_files",
    "page_worker",
    "limits",
    "color",
    "guard",
    "output",
    "text",
    "scene",
    "assets",
    "relief",
    "mesh",
    "shadow",
    "tone",
    "brdf",
    "shading",
    "render",
    "inspect",
    "capture",
    "compare",
    "sweep",
    "picture",
    "app",
    "cli",
];
