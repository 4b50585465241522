//! The pixel inspector: why one pixel has its colour, in the course's terms. A ray through the
//! pixel's centre finds the triangle the GPU drew there; what the rasteriser interpolates
//! (position, normal, Gouraud's vertex terms) is interpolated the same way, and
//! [`shading`](crate::shading) gives every vector, factor and term of the formula, then the
//! stored colour it predicts. The window's panel and `lightbench inspect` show the same values.

use std::path::Path;
use std::sync::Arc;

use glam::{DVec3, Vec3, Vec4};
use serde::Serialize;

use crate::brdf::Microfacet;
use crate::mesh::{Caster, Hit, Model};
use crate::relief;
use crate::render::uniforms;
use crate::scene::{
    ColorSpace, LightKind, MeshNormals, NormalSource, Scene, Shading, Shows, SpecularModel,
    Surface, ToneMapping,
};
use crate::shading::{self, LightDetail, LightTerms, Lighting, Reflectance};
use crate::tone;

/// Where the surface colour C of an inspection comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SurfaceSource {
    /// The object's colour, or the checker's cell at the pixel centre: exact.
    Material,
    /// The surface as the GPU sampled it at this pixel (an unlit render): textures are
    /// filtered over the pixel's footprint, which no CPU formula here repeats.
    Gpu,
    /// A texture not yet sampled (the pointer's readout): C is taken as white.
    Unknown,
}

/// One light's part of one pixel, as [`shading::light_detail`] gives it, with C multiplied in.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LightPart {
    /// The light's index in the scene's list.
    pub light: usize,
    pub kind: LightKind,
    /// Its diffuse colour Ld in the working colour space, 0..1, as every colour here is.
    pub color: Vec3,
    pub l: Vec3,
    /// "R" (Phong) or "H" (Blinn-Phong).
    pub mirror_name: &'static str,
    pub mirror: Vec3,
    pub distance: Option<f32>,
    pub attenuation: f32,
    pub spot: f32,
    pub n_dot_l: f32,
    /// R·V or N·H.
    pub cosine: f32,
    /// GGX's D, Vis and F at the pixel; None for the Phong models.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub microfacet: Option<Microfacet>,
    /// Where the light casts shadows: how much of it reaches the point, exactly and by its
    /// shadow map; the terms below are the exact visibility's.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shadow: Option<ShadowPart>,
    /// Ka⊙La⊙C, att·spot·v·Kd⊙Ld⊙C·max(N·L, 0), att·spot·v·Ks⊙Ls·max(R·V, 0)^n (v the
    /// visibility, 1 without shadows); working colour space. For Gouraud: each interpolated
    /// from the triangle's corners, as the GPU does.
    pub ambient: Vec3,
    pub diffuse: Vec3,
    pub specular: Vec3,
}

/// How much of a light reaches a point where it casts shadows, 0 (in shadow) to 1: the exact
/// answer, by a ray from the point to the light through every object's BVH, and the shadow
/// map's (its filter's share of lit taps), where they differ, what the map's bias and
/// resolution do.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ShadowPart {
    pub exact: f32,
    /// None until read from the GPU's map (`lightbench inspect`, the window's inspector).
    pub map: Option<f32>,
}

/// Everything one pixel's colour depends on.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Inspection {
    pub pixel: [u32; 2],
    pub size: [u32; 2],
    pub object: usize,
    /// "Sphere 2", as the panels name it.
    pub object_label: String,
    /// The material's preset name, "Course" for the course's, the file's material name, or
    /// "custom".
    pub material: String,
    pub shading: Shading,
    pub color_space: ColorSpace,
    /// Which normal this is, in words: "finite differences, interpolated" (the vertex
    /// normals' source), "the triangle's face normal" (flat), "…, per corner" (Gouraud).
    pub normal_source: String,
    pub position: Vec3,
    /// The texture coordinates (s, t) there, before the material's repeat.
    pub uv: [f32; 2],
    /// Unit: the normal the lighting uses (bent by the relief map where there is one).
    pub normal: Vec3,
    /// Unit: the surface's own normal, before any relief map (where it is `normal`).
    pub surface_normal: Vec3,
    /// The unit tangent frame: T along s, B up the texture (B = w·(N × T)); None where the
    /// surface has no texture coordinates there.
    pub tangent: Option<Vec3>,
    pub bitangent: Option<Vec3>,
    /// The relief map that bends N, in words ("normal map builtin:bumps_normal, strength
    /// 1"); None without one, or where the mode reads none (Gouraud, the unlit modes).
    pub relief: Option<String>,
    /// Unit, from the surface towards the eye.
    pub view: Vec3,
    /// C in the working colour space.
    pub surface: Vec3,
    pub surface_source: SurfaceSource,
    pub lights: Vec<LightPart>,
    /// The lights' terms summed, C multiplied in: the parts of the colour.
    pub ambient: Vec3,
    pub diffuse: Vec3,
    pub specular: Vec3,
    /// The working colour the mode makes of them (before exposure, tone mapping, clamping and
    /// encoding).
    pub sum: Vec3,
    /// In the lit modes: `sum` after exposure (what an HDR capture holds, what false colour
    /// measures), and after the tone mapper; None where the mode shows colours as they are.
    pub exposed: Option<Vec3>,
    pub tone_mapped: Option<Vec3>,
    pub exposure_ev: f32,
    pub tone_mapping: ToneMapping,
    pub false_colour: bool,
    /// The stored colour the CPU formula predicts, 0 to 255 (alpha is the opacity).
    pub predicted: [u8; 4],
    /// Whether a neighbouring pixel centre lies on another object or triangle (or far nearer
    /// or farther): there the rasteriser's coverage and MSAA, not the formula, decide.
    pub at_edge: bool,
    /// Below 1 the pixel blends over what is behind it, which the formula leaves out.
    pub opacity: f32,
    /// What the prediction is: "built-in formula" (always the CPU copy of the built-in
    /// shader; with a custom shader the difference says what it changed).
    pub formula: &'static str,
    /// The pixel the GPU wrote, and its largest channel difference from `predicted`.
    pub gpu: Option<[u8; 4]>,
    pub difference: Option<u8>,
}

/// What the prediction is, with the built-in shader drawing and with another.
pub const BUILT_IN_FORMULA: &str = "built-in formula";
pub const BUILT_IN_FORMULA_CUSTOM_SHADER: &str = "built-in formula (a custom shader draws)";

impl Inspection {
    /// Says whether a custom shader draws: the prediction is still the built-in formula's,
    /// and the difference from the GPU's pixel is then what the custom shader changed.
    pub fn drawn_by_custom_shader(mut self, custom: bool) -> Inspection {
        self.formula = if custom {
            BUILT_IN_FORMULA_CUSTOM_SHADER
        } else {
            BUILT_IN_FORMULA
        };
        self
    }

    /// Records the GPU's pixel and its difference from the prediction.
    pub fn with_gpu(mut self, pixel: [u8; 4]) -> Inspection {
        self.difference = Some(
            (0..4)
                .map(|c| self.predicted[c].abs_diff(pixel[c]))
                .max()
                .unwrap_or(0),
        );
        self.gpu = Some(pixel);
        self
    }
}

/// The ray through a point of an image of `size` pixels (pixel centres at +0.5), from the
/// near plane: origin and unit direction.
pub fn pixel_ray(scene: &Scene, size: [u32; 2], at: [f64; 2]) -> (DVec3, DVec3) {
    let [w, h] = size.map(|s| s.max(1) as f32);
    let ndc = [
        (2.0 * at[0] as f32 / w) - 1.0,
        1.0 - (2.0 * at[1] as f32 / h),
    ];
    scene.camera.ray(w / h, ndc)
}

fn interpolate(values: [Vec3; 3], w: [f64; 3]) -> Vec3 {
    values[0] * w[0] as f32 + values[1] * w[1] as f32 + values[2] * w[2] as f32
}

/// The pixel at `pixel` of an image of `size` pixels of `scene`, or None where no object is.
/// `gpu_surface` is the stored colour an unlit render drew there (then C is the GPU's sample,
/// textures included); without it C comes from the material (white for a texture).
pub fn inspect(
    scene: &Scene,
    models: &[Option<Arc<Model>>],
    base_dir: &Path,
    size: [u32; 2],
    pixel: [u32; 2],
    gpu_surface: Option<[u8; 4]>,
) -> Option<Inspection> {
    let centre = [pixel[0] as f64 + 0.5, pixel[1] as f64 + 0.5];
    let (origin, dir) = pixel_ray(scene, size, centre);
    let caster = Caster::new(scene, models);
    let hit = caster.cast(origin, dir)?;
    let model = models[hit.object].as_ref()?;
    let object = &scene.objects[hit.object];
    let part = model.part_of(hit.triangle);
    let material = model.part_material(part, object);
    let space = scene.color_space;
    let world = object.world_from_object();
    let normal_matrix = world.inverse().transpose();
    let tri = &model.mesh.indices[hit.triangle * 3..hit.triangle * 3 + 3];
    let vertices = [0, 1, 2].map(|k| model.mesh.vertices[tri[k] as usize]);
    // As the vertex shader makes them: world positions, inverse-transpose normals normalised.
    let positions = vertices.map(|v| world.transform_point3(Vec3::from(v.position)));
    let corner_normals = vertices.map(|v| {
        normal_matrix
            .transform_vector3(Vec3::from(v.normal))
            .normalize()
    });
    let w = hit.weights;
    let position = (origin + hit.distance * dir).as_vec3();
    let uv = interpolate(vertices.map(|v| Vec3::new(v.uv[0], v.uv[1], 0.0)), w);
    let mode = scene.shading.info();
    let mut surface_normal = interpolate(corner_normals, w).normalize();
    if mode.face_normal {
        let [a, b, c] = positions;
        let face = (b - a).cross(c - a).normalize();
        surface_normal = if face.dot(surface_normal) >= 0.0 {
            face
        } else {
            -face
        };
    }
    // The tangent as the vertex stage turns it (with the object, its handedness flipped by a
    // mirroring transform), interpolated.
    let mirror = world.determinant().signum();
    let corner_tangents = vertices.map(|v| {
        let t = Vec4::from(v.tangent);
        world.transform_vector3(t.truncate()).extend(t.w * mirror)
    });
    let tangent = corner_tangents[0] * w[0] as f32
        + corner_tangents[1] * w[1] as f32
        + corner_tangents[2] * w[2] as f32;
    let frame = relief::frame(surface_normal, tangent);
    let bent = material
        .relief
        .as_ref()
        .filter(|_| matches!(mode.shows, Shows::Lighting | Shows::Normal) && !mode.per_vertex)
        .and_then(|r| {
            let file = model
                .uses_file_material(part, object)
                .then_some(model.as_ref());
            let map = crate::render::relief_map(&r.source(base_dir), r.kind, file).ok()?;
            let repeat_t = material.uv_scale != crate::scene::UV_ONCE;
            let uv = glam::Vec2::new(uv.x, uv.y) * glam::Vec2::from(material.uv_scale);
            let m = map.sample(uv, repeat_t);
            Some((
                relief::bent_normal(surface_normal, tangent, m, r.strength, r.y_sign()),
                r.describe(),
            ))
        });
    let (normal, relief) = match bent {
        Some((n, words)) => (n, Some(words)),
        None => (surface_normal, None),
    };
    let (surface, surface_source) = match (gpu_surface, &material.surface) {
        (_, Surface::Color(c)) => (
            shading::color_to_working(*c, space),
            SurfaceSource::Material,
        ),
        (Some(stored), _) => (
            shading::to_working(
                Vec3::new(stored[0] as f32, stored[1] as f32, stored[2] as f32) / 255.0,
                space,
            ),
            SurfaceSource::Gpu,
        ),
        (None, Surface::Checker(ch)) => {
            let other = shading::checker_is_other(ch.cells, [uv.x, uv.y]);
            let c = if other { ch.other } else { ch.color };
            (shading::color_to_working(c, space), SurfaceSource::Material)
        }
        (None, Surface::Texture(_)) => (Vec3::ONE, SurfaceSource::Unknown),
    };
    let eye = scene.camera.eye;
    let view = (eye - position).normalize();
    let lit_by = scene.shading.lit_by();
    let k = Reflectance::of(&material);
    let lighting = Lighting::new(&scene.lights, space);
    let lit: Vec<usize> = scene.lights_drawn().map(|(i, _)| i).collect();
    let [a, b, c] = positions;
    let face = (b - a).cross(c - a).normalize_or_zero();
    let lights: Vec<LightPart> = lighting
        .sources
        .iter()
        .zip(&lit)
        .map(|(source, &index)| {
            let light = &scene.lights[index];
            // The exact shadow at a point: the source with its share that gets there.
            let reaching = |p: Vec3| {
                let v = if light.shadows {
                    crate::shadow::exact_visibility(&caster, light, p, face)
                } else {
                    1.0
                };
                (v, source.reaching(v))
            };
            let (exact, source_here) = reaching(position);
            let shadow = light.shadows.then_some(ShadowPart { exact, map: None });
            let at_pixel = shading::light_detail(&source_here, &k, normal, position, view, lit_by);
            // Gouraud's terms are the corners', interpolated; the vectors are shown here.
            let terms = if mode.per_vertex {
                // Gouraud's visibility is the corners' too: the GPU looks it up per vertex.
                let corner: [LightDetail; 3] = [0, 1, 2].map(|i| {
                    let v = (eye - positions[i]).normalize();
                    shading::light_detail(
                        &reaching(positions[i]).1,
                        &k,
                        corner_normals[i],
                        positions[i],
                        v,
                        SpecularModel::Phong,
                    )
                });
                LightTerms {
                    ambient: at_pixel.terms.ambient,
                    diffuse: interpolate(corner.map(|c| c.terms.diffuse), w),
                    specular: interpolate(corner.map(|c| c.terms.specular), w),
                }
            } else {
                at_pixel.terms
            };
            LightPart {
                light: index,
                kind: source.kind,
                color: source.diffuse,
                l: at_pixel.l,
                mirror_name: if lit_by.half_vector() { "H" } else { "R" },
                mirror: at_pixel.mirror,
                distance: at_pixel.distance,
                attenuation: at_pixel.attenuation,
                spot: at_pixel.spot,
                n_dot_l: at_pixel.n_dot_l,
                cosine: at_pixel.cosine,
                microfacet: at_pixel.microfacet,
                shadow,
                ambient: terms.ambient * surface,
                diffuse: terms.diffuse * surface,
                specular: terms.specular,
            }
        })
        .collect();
    let total = |f: fn(&LightPart) -> Vec3| lights.iter().map(f).sum::<Vec3>();
    let terms = LightTerms {
        ambient: total(|l| l.ambient),
        diffuse: total(|l| l.diffuse),
        specular: total(|l| l.specular),
    };
    // C is in the terms already: the mode's sum of them, with C = 1.
    let output = shading::Output::of(scene);
    let (sum, exposed, stored) = match mode.shows {
        Shows::Normal => {
            let shown = shading::normal_colour(normal);
            (shown, None, shown)
        }
        Shows::Tangent => {
            let shown = shading::normal_colour(frame.map_or(Vec3::ZERO, |(t, _)| t));
            (shown, None, shown)
        }
        Shows::Surface => (surface, None, shading::to_stored(surface, space)),
        Shows::Lighting => {
            let sum = terms.colour(scene.shading, Vec3::ONE);
            let exposed = output.exposed(sum);
            let stored = if scene.false_colour {
                tone::false_colour(exposed, pixel.map(|p| p as i32))
            } else {
                output.lit(sum)
            };
            (sum, Some(exposed), stored)
        }
    };
    let tone_mapped = exposed.map(|e| tone::tone_map(scene.tone_mapping, e));
    let byte = |v: f32| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
    let predicted = [
        byte(stored.x),
        byte(stored.y),
        byte(stored.z),
        byte(object.opacity),
    ];
    let at_edge = at_an_edge(scene, &caster, size, centre, &hit);
    Some(Inspection {
        pixel,
        size,
        object: hit.object,
        object_label: format!("{} {}", object.shape.kind().label(), hit.object + 1),
        material: material_name(model, part, object, &material),
        shading: scene.shading,
        color_space: space,
        normal_source: normal_source(scene, object),
        position,
        uv: [uv.x, uv.y],
        normal,
        surface_normal,
        tangent: frame.map(|(t, _)| t),
        bitangent: frame.map(|(_, b)| b),
        relief,
        view,
        surface,
        surface_source,
        lights,
        ambient: terms.ambient,
        diffuse: terms.diffuse,
        specular: terms.specular,
        sum,
        exposed,
        tone_mapped,
        exposure_ev: scene.exposure_ev,
        tone_mapping: scene.tone_mapping,
        false_colour: scene.false_colour,
        predicted,
        at_edge,
        opacity: object.opacity,
        formula: BUILT_IN_FORMULA,
        gpu: None,
        difference: None,
    })
}

/// Whether a neighbouring pixel centre meets another object, another triangle where that
/// shows (flat, Gouraud), another checker cell (MSAA mixes both cells' colours, lit, in the pixel), or a
/// surface far nearer or farther.
fn at_an_edge(
    scene: &Scene,
    caster: &Caster<'_>,
    size: [u32; 2],
    centre: [f64; 2],
    hit: &Hit,
) -> bool {
    let cell = |h: &Hit| {
        let model = caster.models[h.object].as_ref()?;
        let material = model.part_material(model.part_of(h.triangle), &scene.objects[h.object]);
        let Surface::Checker(checker) = material.surface else {
            return None;
        };
        let tri = &model.mesh.indices[h.triangle * 3..h.triangle * 3 + 3];
        let uv = interpolate(
            [0, 1, 2].map(|k| {
                let [s, t] = model.mesh.vertices[tri[k] as usize].uv;
                Vec3::new(s, t, 0.0)
            }),
            h.weights,
        );
        Some((
            (uv.x * checker.cells[0] as f32).floor() as i64,
            (uv.y * checker.cells[1] as f32).floor() as i64,
        ))
    };
    let here = cell(hit);
    // Flat's normal and Gouraud's terms change from one triangle to the next.
    let mode = scene.shading.info();
    let kinks = mode.face_normal || mode.per_vertex;
    [(-1.0, 0.0), (1.0, 0.0), (0.0, -1.0), (0.0, 1.0)]
        .iter()
        .any(|(dx, dy)| {
            let (origin, dir) = pixel_ray(scene, size, [centre[0] + dx, centre[1] + dy]);
            match caster.cast(origin, dir) {
                None => true,
                Some(n) => {
                    n.object != hit.object
                        || (kinks && n.triangle != hit.triangle)
                        || (n.distance - hit.distance).abs() > 0.02 * hit.distance
                        || cell(&n) != here
                }
            }
        })
}

fn material_name(
    model: &Model,
    part: usize,
    object: &crate::scene::Object,
    material: &crate::scene::Material,
) -> String {
    let from_file = object.shape.mesh_file().is_some_and(|m| m.file_materials);
    match model.parts[part].material.as_ref() {
        Some(file) if from_file && !file.name.is_empty() => {
            format!("{} (from the file)", file.name)
        }
        _ => material.reflectance_name(),
    }
}

fn normal_source(scene: &Scene, object: &crate::scene::Object) -> String {
    let vertex = match object.shape.mesh_file() {
        Some(mesh) => match mesh.normals {
            MeshNormals::File => "the file's normals",
            MeshNormals::Smooth => "smooth normals",
            MeshNormals::Flat => "flat normals",
        },
        None => match scene.normals {
            NormalSource::FiniteDifference => "finite differences",
            NormalSource::Analytic => "analytic normals",
        },
    };
    let mode = scene.shading.info();
    if mode.face_normal {
        "the triangle's face normal".to_string()
    } else if mode.per_vertex {
        format!("{vertex}, per corner")
    } else {
        format!("{vertex}, interpolated")
    }
}

/// The stored pixel `pixel` of `scene` rendered at `size` with `msaa` samples, as a file
/// would hold it: only that pixel is drawn (a one-pixel tile of the whole image's view, which
/// covers the same samples as the whole render).
pub async fn gpu_pixel(
    renderer: &mut crate::render::Renderer,
    scene: &Scene,
    base_dir: &Path,
    size: [u32; 2],
    msaa: u32,
    pixel: [u32; 2],
) -> Result<[u8; 4], crate::render::RenderError> {
    renderer.prepare(scene, base_dir)?;
    let target = renderer.new_target(1, 1, msaa, crate::render::Pixels::Display)?;
    let origin = [pixel[0] as i32, pixel[1] as i32];
    let view = uniforms::View::tile(scene, size[0], size[1], origin, [1, 1]);
    renderer.submit_render_view(scene, &target, &view)?;
    Ok(renderer.read(&target).await?.get_pixel(0, 0).0)
}

/// [`inspect`] with the GPU's own pixel and its sample of the surface (an unlit render of
/// the same pixel): what `lightbench inspect` prints. None where no object is.
pub async fn inspect_on_gpu(
    renderer: &mut crate::render::Renderer,
    scene: &Scene,
    base_dir: &Path,
    size: [u32; 2],
    msaa: u32,
    pixel: [u32; 2],
) -> Result<(Option<Inspection>, [u8; 4]), crate::render::RenderError> {
    let drawn = gpu_pixel(renderer, scene, base_dir, size, msaa, pixel).await?;
    let unlit = Scene {
        shading: Shading::Unlit,
        ..scene.clone()
    };
    let surface = gpu_pixel(renderer, &unlit, base_dir, size, msaa, pixel).await?;
    let models = renderer.cache().meshes().of_scene(scene, base_dir, true);
    let custom = renderer.cache().has_custom_shader();
    let inspection = match inspect(scene, &models, base_dir, size, pixel, Some(surface)) {
        Some(i) => Some(
            i.with_gpu(drawn)
                .drawn_by_custom_shader(custom)
                .with_shadow_maps(renderer, scene)
                .await?,
        ),
        None => None,
    };
    Ok((inspection, drawn))
}

impl Inspection {
    /// Reads the shadow maps `renderer` last drew for `scene` (render it first) and adds each
    /// shadowed light's answer at this pixel beside the exact one.
    pub async fn with_shadow_maps(
        mut self,
        renderer: &crate::render::Renderer,
        scene: &Scene,
    ) -> Result<Inspection, crate::render::RenderError> {
        for part in &mut self.lights {
            let Some(shadow) = part.shadow.as_mut() else {
                continue;
            };
            // Its place among the lights drawn: the maps' order.
            let Some(place) = scene.drawn_place(part.light) else {
                continue;
            };
            let Some(Some(view)) = renderer.shadow_views().get(place) else {
                continue;
            };
            let light = &scene.lights[part.light];
            // Only the layer the point falls in (a point light's cube face).
            // The surface's own normal places the lookup, as in the shader.
            let moved = self.position + self.surface_normal * light.shadow.normal_bias;
            let Some(depths) = renderer
                .read_shadow_map(place, Some(view.layer_of(moved)))
                .await?
            else {
                continue;
            };
            let found = crate::shadow::look_up(
                view,
                &light.shadow,
                self.position,
                self.surface_normal,
                |l, x, y| depths.at(l, x, y),
            );
            shadow.map = Some(found.map_or(1.0, |f| f.visibility));
        }
        Ok(self)
    }
}
