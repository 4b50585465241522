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
//! The modules, in the order data flows; each imports only those above it:
//!
//! - [`limits`]: every limit on time and memory, stated once.
//! - [`scene`]: the scene as serde data, with validation; [`assets`]: textures and their decoding.
//! - [`mesh`]: parametric surfaces, their normals, and the meshes shared by GPU and picking.
//! - [`shading`]: the CPU reference of the shader's maths.
//! - [`render`]: wgpu: the device's shared [`render::GpuCache`], one view's
//!   [`render::Renderer`], targets, readback.
//! - [`inspect`]: one pixel's colour taken apart in the formula's terms (the pixel inspector).
//! - [`capture`]: any size in tiles, supersampling, transparency: pixels, not files.
//! - [`text`]: the labels lightbench draws itself.
//! - [`compare`]: 2 to 4 panes of one scene, each with its own exponent and shading.
//! - [`sweep`]: contact sheets that vary one or two fields.
//! - [`output`]: writing files whole or not at all.
//! - [`picture`]: what a picture file is (metadata, PNG, previews) and making one.
//! - [`cli`] and [`app`]: the command line and the eframe window.

#[cfg(feature = "window")]
pub mod app;
pub mod assets;
pub mod capture;
pub mod cli;
pub mod compare;
pub mod inspect;
pub mod limits;
pub mod mesh;
pub mod output;
pub mod picture;
pub mod render;
pub mod scene;
pub mod shading;
pub mod sweep;
pub mod text;
