//! Every test of lightbench but the memory test (`tests/memory.rs`, a process of its own so
//! that only it is counted), in one binary: one link of the GPU and window stack, not sixteen
//! (the library and the binary have no test binaries of their own: `test = false`).
//! Each module is what one binary was; run one with `cargo test --test suite NAME::`.

mod common;

mod assets_and_shaders;
mod brdf;
mod capture;
mod cli;
mod compare;
mod docs;
mod exr;
mod gpu;
mod hardening;
mod inspect;
mod layers;
mod lights;
mod lobe;
mod mesh_files;
mod meshes;
mod pixels_unchanged;
mod properties;
mod quality;
mod relief;
mod scene_file;
mod shadows;
mod sweep;
mod tone;
mod workbench;
