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
//! - [`scene`]: the scene as serde data, with validation.
//! - [`mesh`]: parametric surfaces and their normals.
//! - [`shading`]: the CPU reference of the shader's maths.
//! - [`render`]: wgpu: pipelines, GPU meshes and textures, targets, readback.
//! - [`capture`]: any size in tiles, supersampling, transparency, PNGs that carry their scene.
//! - [`compare`]: 2 to 4 panes of one scene, each with its own exponent and shading.
//! - [`sweep`]: contact sheets that vary one or two fields, with text drawn by lightbench.
//! - [`app`]: the eframe window: viewport, panels, undo, gallery.
//! - [`output`]: writing images to disk, whole or not at all.
//! - [`cli`]: the command line.

pub mod app;
pub mod assets;
pub mod capture;
pub mod cli;
pub mod compare;
pub mod mesh;
pub mod output;
pub mod render;
pub mod scene;
pub mod shading;
pub mod sweep;
