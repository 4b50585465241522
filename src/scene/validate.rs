//! Every value of a scene against its range, the error naming the field and the value.

use glam::Vec3;

use super::{
    BuiltinTexture, EXPOSURE_EV_RANGE, Light, MAX_INTENSITY, MAX_MAP_SIZE, MAX_NORMAL_BIAS,
    MAX_QUADS, MAX_SHADOW_BIAS, MAX_SLOPE_BIAS, MAX_UV_SCALE, MIN_MAP_SIZE, MIN_UV_SCALE, Object,
    ROUGHNESS_RANGE, Scene, SceneError, Shadow, Shape, Surface,
};

/// The most far may be over near: the depth buffer's precision (32-bit floats, not reversed)
/// then still parts surfaces a thousandth of their distance apart across the view.
pub const MAX_FAR_OVER_NEAR: f32 = 1e6;

impl Scene {
    /// Checks every value against its range; the error names the field and the value.
    pub fn validate(&self) -> Result<(), SceneError> {
        let ev = self.exposure_ev;
        if !EXPOSURE_EV_RANGE.contains(&ev) {
            return Err(SceneError::invalid(
                "exposure_ev",
                format!(
                    "must be a number of stops from {} to {}, got {ev}",
                    EXPOSURE_EV_RANGE.start(),
                    EXPOSURE_EV_RANGE.end()
                ),
            ));
        }
        let c = &self.camera;
        finite_vec("camera.eye", c.eye)?;
        finite_vec("camera.target", c.target)?;
        finite_vec("camera.up", c.up)?;
        if !(c.fov_y_deg > 0.0 && c.fov_y_deg < 180.0) {
            return Err(SceneError::invalid(
                "camera.fov_y_deg",
                format!("must be between 0 and 180 degrees, got {}", c.fov_y_deg),
            ));
        }
        positive("camera.near", c.near)?;
        if !(c.far.is_finite() && c.far > c.near) {
            return Err(SceneError::invalid(
                "camera.far",
                format!("must be greater than near ({}), got {}", c.near, c.far),
            ));
        }
        // Past this the depth buffer cannot tell the floor from what stands on it: the image
        // was garbled, and the inspector's ray and the GPU disagreed on what a pixel shows.
        if c.far > c.near * MAX_FAR_OVER_NEAR {
            return Err(SceneError::invalid(
                "camera.far",
                format!(
                    "must be at most {MAX_FAR_OVER_NEAR} times near ({}) for the depth buffer to tell surfaces apart, got {}; raise near or lower far",
                    c.near, c.far
                ),
            ));
        }
        let forward = c.target - c.eye;
        if c.target == c.eye {
            return Err(SceneError::invalid(
                "camera.target",
                format!(
                    "must differ from the eye, got {:?} for both",
                    c.eye.to_array()
                ),
            ));
        }
        if forward.length() < 1e-6 {
            return Err(SceneError::invalid(
                "camera.target",
                format!(
                    "is too close to the eye ({:?} and {:?}): they must be at least 1e-6 apart",
                    c.target.to_array(),
                    c.eye.to_array()
                ),
            ));
        }
        if forward.normalize().cross(c.up).length() < 1e-4 {
            return Err(SceneError::invalid(
                "camera.up",
                format!(
                    "must not point along the view direction, got {:?}",
                    c.up.to_array()
                ),
            ));
        }

        if self.lights.len() > crate::limits::MAX_LIGHTS {
            return Err(SceneError::invalid(
                "lights",
                format!(
                    "{} lights, at most {} allowed",
                    self.lights.len(),
                    crate::limits::MAX_LIGHTS
                ),
            ));
        }
        for (i, light) in self.lights.iter().enumerate() {
            validate_light(&format!("lights[{i}]"), light)?;
        }
        let shadowed = || self.lights_drawn().map(|(_, l)| l).filter(|l| l.shadows);
        let side = shadowed()
            .map(|l| l.shadow.map_size as u64)
            .max()
            .unwrap_or(0);
        let layers: u64 = shadowed().map(|l| l.kind.shadow_layers() as u64).sum();
        let bytes = side * side * 4 * layers;
        let max = crate::limits::MAX_SHADOW_MAP_BYTES;
        if bytes > max {
            return Err(SceneError::invalid(
                "lights",
                format!(
                    "the shadow maps would take {} MiB ({layers} maps of {side}×{side}), more than the {} MiB allowed: lower a light's shadow.map_size, or shadow fewer point lights (each takes six maps)",
                    bytes >> 20,
                    max >> 20
                ),
            ));
        }

        if self.objects.len() > crate::limits::MAX_OBJECTS {
            return Err(SceneError::invalid(
                "objects",
                format!(
                    "{} objects, at most {} allowed",
                    self.objects.len(),
                    crate::limits::MAX_OBJECTS
                ),
            ));
        }
        for (i, object) in self.objects.iter().enumerate() {
            object.validate(&format!("objects[{i}]"))?;
        }
        let quads = self.quads();
        if quads > crate::limits::MAX_SCENE_QUADS {
            return Err(SceneError::invalid(
                "objects",
                format!(
                    "{quads} quads in all (the segments of every object), at most {} allowed",
                    crate::limits::MAX_SCENE_QUADS
                ),
            ));
        }
        Ok(())
    }
}

impl Object {
    fn validate(&self, at: &str) -> Result<(), SceneError> {
        finite_vec(&format!("{at}.position"), self.position)?;
        finite_vec(&format!("{at}.rotation_deg"), self.rotation_deg)?;
        if !self.scale.is_finite() || self.scale.min_element() <= 0.0 {
            return Err(SceneError::invalid(
                format!("{at}.scale"),
                format!(
                    "each component must be a finite number > 0, got {:?}",
                    self.scale.to_array()
                ),
            ));
        }
        if !(0.0..=1.0).contains(&self.opacity) {
            return Err(SceneError::invalid(
                format!("{at}.opacity"),
                format!("must be between 0 and 1, got {}", self.opacity),
            ));
        }
        match &self.shape {
            Shape::Plane { size } => {
                if !size.iter().all(|s| s.is_finite() && *s > 0.0) {
                    return Err(SceneError::invalid(
                        format!("{at}.size"),
                        format!("each side must be a finite number > 0, got {size:?}"),
                    ));
                }
            }
            Shape::Sphere { radius } => positive(&format!("{at}.radius"), *radius)?,
            Shape::Torus {
                major_radius,
                minor_radius,
            } => {
                positive(&format!("{at}.major_radius"), *major_radius)?;
                positive(&format!("{at}.minor_radius"), *minor_radius)?;
            }
            Shape::Teapot { size } => positive(&format!("{at}.size"), *size)?,
            Shape::Mesh(file) => {
                if file.path.trim().is_empty() {
                    return Err(SceneError::invalid(
                        format!("{at}.path"),
                        "must name an OBJ, .gltf or .glb file, got \"\"",
                    ));
                }
                if !(0.0..=180.0).contains(&file.crease_deg) {
                    return Err(SceneError::invalid(
                        format!("{at}.crease_deg"),
                        format!("must be between 0 and 180 degrees, got {}", file.crease_deg),
                    ));
                }
            }
        }
        let kind = self.shape.kind();
        let min = kind.min_segments();
        let [s, t] = self.segments;
        if s < min[0] || t < min[1] {
            return Err(SceneError::invalid(
                format!("{at}.segments"),
                format!("a {} needs at least {min:?}, got [{s}, {t}]", kind.name()),
            ));
        }
        if self.quads() > MAX_QUADS {
            let per_patch = match kind.grids() {
                1 => String::new(),
                n => format!(" (on each of its {n} patches)"),
            };
            return Err(SceneError::invalid(
                format!("{at}.segments"),
                format!("[{s}, {t}]{per_patch} is more than {MAX_QUADS} quads"),
            ));
        }
        let m = &self.material;
        match &m.surface {
            Surface::Color(_) => {}
            Surface::Texture(path) => texture_name(&format!("{at}.material.texture"), path)?,
            Surface::Checker(checker) => {
                if checker.cells.contains(&0) {
                    return Err(SceneError::invalid(
                        format!("{at}.material.checker.cells"),
                        format!("each count must be at least 1, got {:?}", checker.cells),
                    ));
                }
            }
        }
        if let Some(relief) = &m.relief {
            let (map, strength) = relief.fields();
            texture_name(&format!("{at}.material.{map}"), &relief.map)?;
            let range = relief.strength_range();
            if !range.contains(&relief.strength) {
                return Err(SceneError::invalid(
                    format!("{at}.material.{strength}"),
                    format!(
                        "must be between {} and {}, got {}",
                        range.start(),
                        range.end(),
                        relief.strength
                    ),
                ));
            }
        }
        reflectances(&format!("{at}.material"), m.ambient, m.diffuse, m.specular)?;
        positive(&format!("{at}.material.shininess"), m.shininess)?;
        roughness(&format!("{at}.material.roughness"), m.roughness)?;
        if let Some(mesh) = self.shape.mesh_file() {
            let over = &mesh.over;
            let at = format!("{at}.material.over");
            let unset = |k: Option<Vec3>| k.unwrap_or(Vec3::ZERO);
            reflectances(
                &at,
                unset(over.ambient),
                unset(over.diffuse),
                unset(over.specular),
            )?;
            if let Some(n) = over.shininess {
                positive(&format!("{at}.shininess"), n)?;
            }
            roughness(&format!("{at}.roughness"), over.roughness)?;
        }
        if !m
            .uv_scale
            .iter()
            .all(|r| r.is_finite() && (MIN_UV_SCALE..=MAX_UV_SCALE).contains(r))
        {
            return Err(SceneError::invalid(
                format!("{at}.material.uv_scale"),
                format!(
                    "the texture's repeats along s and t must each be between {MIN_UV_SCALE} and {MAX_UV_SCALE}, got {:?}",
                    m.uv_scale
                ),
            ));
        }
        Ok(())
    }
}

/// A texture's name at `at`: a path, or one of the built-in textures.
fn texture_name(at: &str, path: &str) -> Result<(), SceneError> {
    if path.trim().is_empty() {
        return Err(SceneError::invalid(
            at,
            "must name a file or builtin:NAME, got \"\"",
        ));
    }
    if let Some(name) = path.strip_prefix("builtin:")
        && BuiltinTexture::named(name).is_none()
    {
        return Err(SceneError::invalid(
            at,
            format!(
                "no built-in texture \"{path}\" (there are {})",
                BuiltinTexture::names()
            ),
        ));
    }
    Ok(())
}

/// A light's values, named under `at` ("lights[2]", or "light" for the old single light).
pub(super) fn validate_light(at: &str, light: &Light) -> Result<(), SceneError> {
    let kind = light.kind;
    let intensity = light.intensity;
    if !(0.0..=MAX_INTENSITY).contains(&intensity) {
        return Err(SceneError::invalid(
            format!("{at}.intensity"),
            format!(
                "must be a number from 0 to {MAX_INTENSITY} (what La, Ld and Ls are multiplied by), got {intensity}"
            ),
        ));
    }
    if kind.has_position() {
        finite_vec(&format!("{at}.position"), light.position)?;
        let [kc, kl, kq] = light.attenuation;
        if !light.attenuation.iter().all(|k| k.is_finite() && *k >= 0.0) || kc + kl + kq <= 0.0 {
            return Err(SceneError::invalid(
                format!("{at}.attenuation"),
                format!("[kc, kl, kq] must be finite, >= 0 and not all 0, got [{kc}, {kl}, {kq}]"),
            ));
        }
    }
    if kind.has_direction() {
        finite_vec(&format!("{at}.direction"), light.direction)?;
        if light.direction.length() < 1e-6 {
            return Err(SceneError::invalid(
                format!("{at}.direction"),
                format!(
                    "must not be zero (it is where the light travels), got {:?}",
                    light.direction.to_array()
                ),
            ));
        }
    }
    validate_shadow(&format!("{at}.shadow"), &light.shadow)?;
    if kind.has_cone() {
        let (inner, outer) = (light.inner_deg, light.outer_deg);
        if !(inner > 0.0 && inner < 90.0) {
            return Err(SceneError::invalid(
                format!("{at}.inner_deg"),
                format!("must be between 0 and 90 degrees, got {inner}"),
            ));
        }
        if !(outer > inner && outer < 90.0) {
            return Err(SceneError::invalid(
                format!("{at}.outer_deg"),
                format!(
                    "must be greater than inner_deg ({inner}) and less than 90 degrees, got {outer}"
                ),
            ));
        }
    }
    Ok(())
}

/// Ka, Kd and Ks under `at`: each channel 0..1.
fn reflectances(at: &str, ambient: Vec3, diffuse: Vec3, specular: Vec3) -> Result<(), SceneError> {
    for (name, k) in [
        ("ambient", ambient),
        ("diffuse", diffuse),
        ("specular", specular),
    ] {
        if !k.to_array().iter().all(|c| (0.0..=1.0).contains(c)) {
            return Err(SceneError::invalid(
                format!("{at}.{name}"),
                format!(
                    "each of the 3 reflectances must be between 0 and 1, got {:?}",
                    k.to_array()
                ),
            ));
        }
    }
    Ok(())
}

fn finite_vec(field: &str, v: Vec3) -> Result<(), SceneError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(SceneError::invalid(
            field,
            format!("must be finite, got {:?}", v.to_array()),
        ))
    }
}

/// GGX's α, where one is given: within [`ROUGHNESS_RANGE`].
fn roughness(field: &str, alpha: Option<f32>) -> Result<(), SceneError> {
    match alpha {
        Some(alpha) if !ROUGHNESS_RANGE.contains(&alpha) => Err(SceneError::invalid(
            field,
            format!(
                "must be between {} and {} (GGX's α; leave it out to take it from the shininess), got {alpha}",
                ROUGHNESS_RANGE.start(),
                ROUGHNESS_RANGE.end()
            ),
        )),
        _ => Ok(()),
    }
}

pub(super) fn positive(field: &str, value: f32) -> Result<(), SceneError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(SceneError::invalid(
            field,
            format!("must be a finite number > 0, got {value}"),
        ))
    }
}

fn validate_shadow(at: &str, shadow: &Shadow) -> Result<(), SceneError> {
    let size = shadow.map_size;
    if !size.is_power_of_two() || !(MIN_MAP_SIZE..=MAX_MAP_SIZE).contains(&size) {
        return Err(SceneError::invalid(
            format!("{at}.map_size"),
            format!(
                "must be a power of two from {MIN_MAP_SIZE} to {MAX_MAP_SIZE} (texels a side), got {size}"
            ),
        ));
    }
    for (field, value, max, unit) in [
        (
            "bias",
            shadow.bias,
            MAX_SHADOW_BIAS,
            "a share of the map's depth range",
        ),
        (
            "slope_bias",
            shadow.slope_bias,
            MAX_SLOPE_BIAS,
            "texels times tan θ",
        ),
        (
            "normal_bias",
            shadow.normal_bias,
            MAX_NORMAL_BIAS,
            "scene units",
        ),
    ] {
        if !(0.0..=max).contains(&value) {
            return Err(SceneError::invalid(
                format!("{at}.{field}"),
                format!("must be a number from 0 to {max} ({unit}), got {value}"),
            ));
        }
    }
    Ok(())
}
