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
pub(super) fn same_edit(a: &Scene, b: &Scene) -> bool {
    let Scene {
        camera,
        lights,
        shading,
        color_space,
        exposure_ev,
        tone_mapping,
        false_colour,
        shadow_diagnostic,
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
        && *exposure_ev == b.exposure_ev
        && *tone_mapping == b.tone_mapping
        && *false_colour == b.false_colour
        && *shadow_diagnostic == b.shadow_diagnostic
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

/// What differs between two steps, in a person's words: "Sphere 2: material.shininess",
/// "Light 2 added", "shading", "the compare panes".
fn what_changed(before: &Snapshot, after: &Snapshot) -> String {
    use serde_json::Value;
    let json = |scene: &Scene| serde_json::to_value(scene).unwrap_or(Value::Null);
    let (a, b) = (json(&before.scene), json(&after.scene));
    // The name of item `i` of a list: "Sphere 2", "Light 1".
    let name = |list: &str, i: usize, scene: &Scene| match list {
        "objects" => scene
            .objects
            .get(i)
            .map_or(format!("object {}", i + 1), |o| {
                format!("{} {}", o.shape.kind().label(), i + 1)
            }),
        _ => format!("Light {}", i + 1),
    };
    // The first path where two values differ, below `at`.
    fn first_difference(a: &Value, b: &Value, at: String) -> Option<String> {
        match (a, b) {
            (Value::Object(x), Value::Object(y)) => x
                .iter()
                .filter_map(|(k, v)| {
                    let here = if at.is_empty() {
                        k.clone()
                    } else {
                        format!("{at}.{k}")
                    };
                    match y.get(k) {
                        Some(w) => first_difference(v, w, here),
                        None => Some(here),
                    }
                })
                .next()
                .or_else(|| {
                    y.keys().find(|k| !x.contains_key(*k)).map(|k| {
                        if at.is_empty() {
                            k.clone()
                        } else {
                            format!("{at}.{k}")
                        }
                    })
                }),
            _ if a == b => None,
            _ => Some(at),
        }
    }
    for list in ["objects", "lights"] {
        let (x, y) = (a[list].as_array(), b[list].as_array());
        let (Some(x), Some(y)) = (x, y) else { continue };
        let first = (0..x.len().max(y.len())).find(|&i| x.get(i) != y.get(i));
        let Some(i) = first else { continue };
        return match (x.len(), y.len()) {
            (n, m) if m > n => format!("{} added", name(list, i, &after.scene)),
            (n, m) if m < n => format!("{} removed", name(list, i, &before.scene)),
            _ => match first_difference(&x[i], &y[i], String::new()) {
                Some(field) => format!("{}: {field}", name(list, i, &after.scene)),
                None => name(list, i, &after.scene),
            },
        };
    }
    match first_difference(&a, &b, String::new()) {
        Some(field) => field,
        None => "the compare panes".into(),
    }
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

    /// Steps back one edit; what it changed, if there was one.
    pub fn undo(&mut self, scene: &mut Scene, compare: &mut Compare) -> Option<String> {
        // An edit still in progress is recorded first, so undo takes back exactly that.
        self.record(scene, compare, false);
        let previous = self.undo.pop()?;
        let undone = std::mem::replace(&mut self.committed, previous);
        let said = what_changed(&self.committed, &undone);
        self.redo.push(undone);
        self.restore(scene, compare);
        Some(said)
    }

    /// Steps forward one undone edit; what it changes, if there was one.
    pub fn redo(&mut self, scene: &mut Scene, compare: &mut Compare) -> Option<String> {
        let next = self.redo.pop()?;
        let said = what_changed(&self.committed, &next);
        self.undo.push(std::mem::replace(&mut self.committed, next));
        self.restore(scene, compare);
        Some(said)
    }

    /// Every scene kept, the one now included, as `rewrite` makes it: a save that names the
    /// scene's files relative to its new folder names them so in every step too, so that
    /// undoing after a save finds the same files. Records nothing.
    pub fn rewrite(&mut self, rewrite: impl Fn(&Scene) -> Scene) {
        for snapshot in self
            .undo
            .iter_mut()
            .chain(&mut self.redo)
            .chain(std::iter::once(&mut self.committed))
        {
            snapshot.scene = rewrite(&snapshot.scene);
        }
    }

    fn restore(&self, scene: &mut Scene, compare: &mut Compare) {
        *scene = with_view_of(self.committed.scene.clone(), scene);
        *compare = self.committed.compare.clone();
    }
}
