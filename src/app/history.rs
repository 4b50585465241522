//! Undo and redo over edits of the scene and of compare mode's panes. Moving the view (orbit,
//! pan, zoom) is navigation, not an edit: it is never undone, and undoing an edit leaves the
//! view where it is.

use crate::compare::Compare;
use crate::scene::Scene;

/// How many edits are kept.
const DEPTH: usize = 200;

/// What an edit changes: the scene and the panes.
#[derive(Clone)]
struct Snapshot {
    scene: Scene,
    compare: Compare,
}

pub struct History {
    undo: Vec<Snapshot>,
    redo: Vec<Snapshot>,
    /// As of the last edit that was recorded.
    committed: Snapshot,
}

/// Whether two scenes differ by more than where the camera is.
/// Called every frame: compares in place, no copy. The exhaustive patterns make a new field of
/// `Scene` or `Camera` a compile error here until it is decided whether it is an edit.
fn same_edit(a: &Scene, b: &Scene) -> bool {
    let Scene {
        camera,
        lights,
        shading,
        color_space,
        normals,
        background,
        objects,
    } = a;
    let crate::scene::Camera {
        eye: _,
        target: _,
        up: _,
        fov_y_deg,
        near,
        far,
    } = camera;
    *fov_y_deg == b.camera.fov_y_deg
        && *near == b.camera.near
        && *far == b.camera.far
        && *lights == b.lights
        && *shading == b.shading
        && *color_space == b.color_space
        && *normals == b.normals
        && *background == b.background
        && *objects == b.objects
}

/// `scene` with the camera placed where `view` has it.
fn with_view_of(mut scene: Scene, view: &Scene) -> Scene {
    scene.camera.eye = view.camera.eye;
    scene.camera.target = view.camera.target;
    scene.camera.up = view.camera.up;
    scene
}

impl History {
    pub fn new(scene: &Scene, compare: &Compare) -> History {
        History {
            undo: Vec::new(),
            redo: Vec::new(),
            committed: Snapshot {
                scene: scene.clone(),
                compare: compare.clone(),
            },
        }
    }

    /// Records `scene` and `compare` as one edit if they changed since the last one. While
    /// `interacting` (a drag is under way) nothing is recorded, so a whole drag is one step.
    /// Whether an edit was recorded.
    pub fn record(&mut self, scene: &Scene, compare: &Compare, interacting: bool) -> bool {
        if interacting
            || (same_edit(&self.committed.scene, scene) && self.committed.compare == *compare)
        {
            return false;
        }
        let now = Snapshot {
            scene: scene.clone(),
            compare: compare.clone(),
        };
        let previous = std::mem::replace(&mut self.committed, now);
        self.undo.push(previous);
        if self.undo.len() > DEPTH {
            self.undo.remove(0);
        }
        self.redo.clear();
        true
    }

    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }

    /// Steps back one edit; true if there was one.
    pub fn undo(&mut self, scene: &mut Scene, compare: &mut Compare) -> bool {
        // An edit still in progress is recorded first, so undo takes back exactly that.
        self.record(scene, compare, false);
        let Some(previous) = self.undo.pop() else {
            return false;
        };
        self.redo
            .push(std::mem::replace(&mut self.committed, previous));
        self.restore(scene, compare);
        true
    }

    /// Steps forward one undone edit; true if there was one.
    pub fn redo(&mut self, scene: &mut Scene, compare: &mut Compare) -> bool {
        let Some(next) = self.redo.pop() else {
            return false;
        };
        self.undo.push(std::mem::replace(&mut self.committed, next));
        self.restore(scene, compare);
        true
    }

    fn restore(&self, scene: &mut Scene, compare: &mut Compare) {
        *scene = with_view_of(self.committed.scene.clone(), scene);
        *compare = self.committed.compare.clone();
    }
}
