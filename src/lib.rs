//! lightbench: a lighting workbench for the course's Phong model.
//!
//! ```text
//!  scene file (JSON) ──► Scene (plain data)
//!                           │
//!                           ▼
//!          Renderer::render(&Scene, &Target, encoder)   ◄── one code path
//!                 ┌─────────┴──────────┐
//!                 ▼                    ▼
//!        CLI `render` (headless)   tests (GPU pixels vs the CPU formula in `shading`)
//! ```
//!
//! - [`scene`]: the scene as serde data, with validation.
//! - [`mesh`]: parametric surfaces and their normals.
//! - [`shading`]: the CPU reference of the shader's maths.
//! - [`render`]: wgpu: pipelines, GPU meshes and textures, targets, readback.
//! - [`output`]: writing images to disk, whole or not at all.

pub mod app;
pub mod assets;
pub mod capture;
pub mod cli;
pub mod mesh;
pub mod output;
pub mod render;
pub mod scene;
pub mod shading;
