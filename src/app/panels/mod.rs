//! The panels: every field of the scene, each control labelled and explained in the course's
//! terms, one file a panel (and the widgets they share in `widgets.rs`). They edit the scene in
//! place; the app records edits for undo.

mod camera;
mod compare;
mod lights;
mod material;
mod objects;
mod shading;
mod shadows;
mod widgets;

pub use camera::camera_ui;
pub use compare::compare_ui;
pub use lights::lights_ui;
pub use material::material_ui;
pub use objects::objects_ui;
pub use shading::{shading_ui, viewport_quality_ui};
pub use shadows::shadows_ui;

/// What a panel asks the app to do beyond editing the scene.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum PanelAction {
    /// Pick a texture file for this object.
    LoadTexture(usize),
    /// A normal map (or a bump map) from a file for the object.
    LoadRelief {
        object: usize,
        bump: bool,
    },
    /// Pick a mesh file (OBJ, glTF) to add.
    AddMesh,
    Select(usize),
    /// An object was removed (its name, to say how to bring it back).
    Removed(String),
}
