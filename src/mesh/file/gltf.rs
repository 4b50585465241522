//! glTF 2.0: `.gltf` with its buffers (files or data: URIs), and `.glb`.

use std::path::{Path, PathBuf};

use glam::{Mat4, Vec2, Vec3, Vec4};

use super::soup::{Corner, Soup, absolute, check_triangles};
use crate::limits::MAX_MESH_FILE_BYTES;
use crate::mesh::FileMaterial;
use crate::scene::{Relief, Srgb, Surface, TextureSource};

/// The bytes of a data: URI (base64 only), or None if `uri` is not one.
fn data_uri(uri: &str) -> Option<Result<Vec<u8>, String>> {
    use base64::Engine;
    let rest = uri.strip_prefix("data:")?;
    let (header, data) = rest.split_once(',').unwrap_or((rest, ""));
    if !header.ends_with(";base64") {
        return Some(Err("a data: URI that is not base64".into()));
    }
    Some(
        base64::engine::general_purpose::STANDARD
            .decode(data)
            .map_err(|e| format!("a data: URI that is not valid base64 ({e})")),
    )
}

/// A relative URI as a file beside the glTF (percent-escapes decoded).
fn uri_file(dir: &Path, uri: &str) -> PathBuf {
    let mut bytes = Vec::with_capacity(uri.len());
    let raw = uri.as_bytes();
    let mut i = 0;
    while i < raw.len() {
        let hex = |b: u8| (b as char).to_digit(16);
        if raw[i] == b'%'
            && let (Some(h), Some(l)) = (
                raw.get(i + 1).copied().and_then(hex),
                raw.get(i + 2).copied().and_then(hex),
            )
        {
            bytes.push((h * 16 + l) as u8);
            i += 3;
        } else {
            bytes.push(raw[i]);
            i += 1;
        }
    }
    dir.join(String::from_utf8_lossy(&bytes).as_ref())
}

/// A glTF's buffers, each checked to hold the bytes it declares.
fn gltf_buffers(gltf: &gltf::Gltf, dir: &Path) -> Result<Vec<Vec<u8>>, String> {
    let mut buffers = Vec::new();
    for buffer in gltf.document.buffers() {
        let data = match buffer.source() {
            gltf::buffer::Source::Bin => gltf
                .blob
                .clone()
                .ok_or("it names a binary chunk it does not have")?,
            gltf::buffer::Source::Uri(uri) => match data_uri(uri) {
                Some(data) => data?,
                None => {
                    let file = uri_file(dir, uri);
                    crate::limits::read_file(&file, MAX_MESH_FILE_BYTES)
                        .map_err(|e| format!("its buffer {} cannot be read: {e}", file.display()))?
                }
            },
        };
        if data.len() < buffer.length() {
            return Err(format!(
                "it is truncated: buffer {} has {} of the {} bytes it declares",
                buffer.index(),
                data.len(),
                buffer.length()
            ));
        }
        buffers.push(data);
    }
    Ok(buffers)
}

/// Every mesh the default scene (else the first, else none: every mesh) places, with its
/// node's transform. The nodes are walked without recursion (a valid chain may be 100,000
/// deep), and each may be reached once: glTF's nodes form a tree, and a node that is its own
/// child, two nodes each other's, or one listed twice (a "diamond" that doubles at each level)
/// is refused before any copy is made.
fn gltf_instances(document: &gltf::Document) -> Result<Vec<(gltf::Mesh<'_>, Mat4)>, String> {
    let Some(scene) = document
        .default_scene()
        .or_else(|| document.scenes().next())
    else {
        return Ok(document.meshes().map(|m| (m, Mat4::IDENTITY)).collect());
    };
    let mut reached = vec![false; document.nodes().len()];
    let mut reach = |node: &gltf::Node<'_>| -> Result<(), String> {
        match reached.get_mut(node.index()) {
            Some(seen) if !*seen => {
                *seen = true;
                Ok(())
            }
            _ => Err(format!(
                "it is not a valid glTF file (node {} is reached twice: a child of two nodes, listed twice, or its own ancestor; glTF's nodes form a tree)",
                node.index()
            )),
        }
    };
    let mut out = Vec::new();
    let mut stack: Vec<(gltf::Node<'_>, Mat4)> = Vec::new();
    for node in scene.nodes() {
        reach(&node)?;
        stack.push((node, Mat4::IDENTITY));
    }
    // Depth first, in the file's order (the children pushed last first).
    stack.reverse();
    while let Some((node, parent)) = stack.pop() {
        let world = parent * Mat4::from_cols_array_2d(&node.transform().matrix());
        if let Some(mesh) = node.mesh() {
            out.push((mesh, world));
        }
        let first = stack.len();
        for child in node.children() {
            reach(&child)?;
            stack.push((child, world));
        }
        stack[first..].reverse();
    }
    Ok(out)
}

/// A GLB's header says the whole file's length: one that says less (or more) is damaged.
fn check_glb_length(bytes: &[u8]) -> Result<(), String> {
    if bytes.len() < 12 || !bytes.starts_with(b"glTF") {
        return Ok(());
    }
    let said = u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]) as usize;
    if said != bytes.len() {
        return Err(format!(
            "it is not a valid glTF file (its GLB header says {said} bytes, the file has {}: cut short or damaged)",
            bytes.len()
        ));
    }
    Ok(())
}

/// glTF's names for an accessor's element and component types.
fn dimensions_name(d: gltf::accessor::Dimensions) -> &'static str {
    use gltf::accessor::Dimensions::*;
    match d {
        Scalar => "SCALAR",
        Vec2 => "VEC2",
        Vec3 => "VEC3",
        Vec4 => "VEC4",
        Mat2 => "MAT2",
        Mat3 => "MAT3",
        Mat4 => "MAT4",
    }
}

fn data_type_name(t: gltf::accessor::DataType) -> &'static str {
    use gltf::accessor::DataType::*;
    match t {
        I8 => "BYTE",
        U8 => "UNSIGNED_BYTE",
        I16 => "SHORT",
        U16 => "UNSIGNED_SHORT",
        U32 => "UNSIGNED_INT",
        F32 => "FLOAT",
    }
}

/// Whether `accessor`, read as `role`, holds what lightbench reads (`dimensions` of one of
/// `types`) within its buffer: an error naming the accessor where not. Sparse accessors and
/// quantized attributes (KHR_mesh_quantization) are not read, and said so.
fn check_accessor(
    accessor: &gltf::Accessor<'_>,
    role: &str,
    buffers: &[Vec<u8>],
    dimensions: gltf::accessor::Dimensions,
    types: &[gltf::accessor::DataType],
) -> Result<(), String> {
    let name = format!("accessor {} ({role})", accessor.index());
    if accessor.sparse().is_some() {
        return Err(format!(
            "{name} is sparse, which lightbench does not read (not supported)"
        ));
    }
    let (d, t) = (accessor.dimensions(), accessor.data_type());
    if d != dimensions || !types.contains(&t) {
        let wanted: Vec<&str> = types.iter().map(|&t| data_type_name(t)).collect();
        return Err(format!(
            "it is not a valid glTF file for lightbench ({name} holds {} of {}; {role} must be {} of {})",
            dimensions_name(d),
            data_type_name(t),
            dimensions_name(dimensions),
            wanted.join(" or ")
        ));
    }
    let Some(view) = accessor.view() else {
        return Err(format!("it is damaged ({name} has no buffer view)"));
    };
    let buffer = buffers.get(view.buffer().index()).map_or(0, Vec::len) as u64;
    let size = accessor.size() as u64;
    let stride = view.stride().map_or(size, |s| s as u64);
    let count = accessor.count() as u64;
    let needed = match count {
        0 => 0,
        n => accessor.offset() as u64 + (n - 1).saturating_mul(stride).saturating_add(size),
    };
    let view_end = view.offset() as u64 + view.length() as u64;
    if needed > view.length() as u64 || view_end > buffer {
        return Err(format!(
            "it is damaged ({name} reaches past its buffer: {needed} bytes from {} in a view of {} ending at {view_end}, in a buffer of {buffer})",
            view.offset(),
            view.length()
        ));
    }
    Ok(())
}

/// Every accessor a triangle primitive is read through, checked.
fn check_primitive(primitive: &gltf::Primitive<'_>, buffers: &[Vec<u8>]) -> Result<(), String> {
    use gltf::accessor::{DataType, Dimensions};
    if let Some(indices) = primitive.indices() {
        let types = [DataType::U8, DataType::U16, DataType::U32];
        check_accessor(&indices, "indices", buffers, Dimensions::Scalar, &types)?;
    }
    for (semantic, accessor) in primitive.attributes() {
        match semantic {
            gltf::Semantic::Positions => {
                check_accessor(
                    &accessor,
                    "POSITION",
                    buffers,
                    Dimensions::Vec3,
                    &[DataType::F32],
                )?;
            }
            gltf::Semantic::Normals => {
                check_accessor(
                    &accessor,
                    "NORMAL",
                    buffers,
                    Dimensions::Vec3,
                    &[DataType::F32],
                )?;
            }
            gltf::Semantic::TexCoords(0) => {
                let types = [DataType::F32, DataType::U8, DataType::U16];
                check_accessor(&accessor, "TEXCOORD_0", buffers, Dimensions::Vec2, &types)?;
            }
            gltf::Semantic::Tangents => {
                check_accessor(
                    &accessor,
                    "TANGENT",
                    buffers,
                    Dimensions::Vec4,
                    &[DataType::F32],
                )?;
            }
            _ => {}
        }
    }
    Ok(())
}

pub(super) fn read_gltf(bytes: &[u8], path: &Path, dir: &Path) -> Result<Soup, String> {
    check_glb_length(bytes)?;
    let gltf = gltf::Gltf::from_slice(bytes).map_err(|e| match e {
        gltf::Error::Validation(errors) => {
            let (at, what) = &errors[0];
            format!("it is not a valid glTF file ({at}: {what})")
        }
        other => format!("it is not a valid glTF file ({other})"),
    })?;
    let instances = gltf_instances(&gltf.document)?;
    let mut triangles = 0u64;
    for (mesh, _) in &instances {
        for primitive in mesh.primitives() {
            let count = match (
                primitive.indices(),
                primitive.get(&gltf::Semantic::Positions),
            ) {
                (Some(indices), _) => indices.count(),
                (None, Some(positions)) => positions.count(),
                (None, None) => 0,
            };
            triangles += count as u64 / 3;
        }
    }
    check_triangles(triangles)?;
    let buffers = gltf_buffers(&gltf, dir)?;

    let mut soup = Soup::default();
    // Part 0: primitives with no material; part i + 1: material i.
    soup.materials.push(None);
    for material in gltf.document.materials() {
        soup.materials
            .push(Some(gltf_material(&material, path, dir)));
        if let Some(info) = material.pbr_metallic_roughness().base_color_texture() {
            let image = info.texture().source();
            if !soup.images.iter().any(|(i, _)| *i == image.index())
                && let Some(bytes) = embedded_image(&image, &buffers)
            {
                soup.images
                    .push((image.index(), bytes.map(std::sync::Arc::from)));
            }
        }
    }
    let mut skipped_modes = 0;
    for (mesh, world) in instances {
        let normal_matrix = Mat4::from_mat3(glam::Mat3::from_mat4(world).inverse().transpose());
        // A mirroring transform turns the triangles' winding over: turn it back.
        let mirrored = world.determinant() < 0.0;
        for primitive in mesh.primitives() {
            if primitive.mode() != gltf::mesh::Mode::Triangles {
                skipped_modes += 1;
                continue;
            }
            check_primitive(&primitive, &buffers)?;
            let reader = primitive.reader(|b| buffers.get(b.index()).map(Vec::as_slice));
            let Some(positions) = reader.read_positions() else {
                continue;
            };
            let positions: Vec<Vec3> = positions
                .map(|p| world.transform_point3(Vec3::from(p)))
                .collect();
            let normals: Option<Vec<Vec3>> = reader.read_normals().map(|n| {
                n.map(|n| normal_matrix.transform_vector3(Vec3::from(n)))
                    .collect()
            });
            // A tangent turns with the position; a mirror turns its handedness over.
            let handedness = if mirrored { -1.0 } else { 1.0 };
            let tangents: Option<Vec<Vec4>> = reader.read_tangents().map(|t| {
                t.map(|[x, y, z, w]| {
                    world
                        .transform_vector3(Vec3::new(x, y, z))
                        .extend(w * handedness)
                })
                .collect()
            });
            let uvs: Option<Vec<Vec2>> = reader
                .read_tex_coords(0)
                .map(|uv| uv.into_f32().map(Vec2::from).collect());
            let indices: Vec<u32> = match reader.read_indices() {
                Some(indices) => indices.into_u32().collect(),
                None => (0..positions.len() as u32).collect(),
            };
            let part = primitive.material().index().map_or(0, |i| i as u32 + 1);
            for triangle in indices.chunks_exact(3) {
                let mut corners = [0, 1, 2].map(|k| {
                    let i = triangle[k] as usize;
                    Some(Corner {
                        position: *positions.get(i)?,
                        normal: normals
                            .as_ref()
                            .and_then(|n| n.get(i).copied())
                            .unwrap_or(Vec3::ZERO),
                        uv: uvs.as_ref().and_then(|uv| uv.get(i).copied()),
                        tangent: tangents.as_ref().and_then(|t| t.get(i).copied()),
                    })
                });
                if mirrored {
                    corners.swap(1, 2);
                }
                let [Some(a), Some(b), Some(c)] = corners else {
                    return Err(
                        "it is damaged (a triangle names a vertex that is not there)".into(),
                    );
                };
                soup.corners.extend([a, b, c]);
                soup.parts.push(part);
            }
        }
    }
    if skipped_modes > 0 {
        soup.warnings.push(format!(
            "{skipped_modes} primitives are points, lines or strips, not triangles: skipped"
        ));
    }
    Ok(soup)
}

/// A glTF material: its base colour (factor and texture) as the surface; the rest (it has no
/// Phong terms) comes from the object's material.
fn gltf_material(material: &gltf::Material<'_>, path: &Path, dir: &Path) -> FileMaterial {
    let pbr = material.pbr_metallic_roughness();
    let [r, g, b, _] = pbr.base_color_factor();
    let factor = Vec3::new(r, g, b);
    // An image's name as a texture: its file, or the image inside this one.
    let image_spec = |image: gltf::Image<'_>| match image.source() {
        gltf::image::Source::Uri { uri, .. } if !uri.starts_with("data:") => {
            absolute(&uri_file(dir, uri)).display().to_string()
        }
        _ => TextureSource::Embedded {
            file: absolute(path),
            image: image.index(),
        }
        .to_string(),
    };
    let texture = pbr
        .base_color_texture()
        .map(|info| Surface::Texture(image_spec(info.texture().source())));
    // glTF's normal maps are green up (OpenGL's); its scale is the strength.
    let relief = material.normal_texture().map(|normal| {
        Relief::normal(image_spec(normal.texture().source())).with_strength(normal.scale())
    });
    let name = material.name().unwrap_or_default().to_string();
    match texture {
        // The factor scales the texture: as Ka and Kd, since the texture is the colour C.
        Some(surface) => FileMaterial {
            name,
            surface: Some(surface),
            ambient: Some(factor),
            diffuse: Some(factor),
            relief,
            ..FileMaterial::default()
        },
        // The factor is linear; a colour is stored as sRGB.
        None => FileMaterial {
            name,
            surface: Some(Surface::Color(Srgb::from_linear(factor.to_array()))),
            ambient: Some(Vec3::ONE),
            diffuse: Some(Vec3::ONE),
            relief,
            ..FileMaterial::default()
        },
    }
}

/// The encoded bytes of an image inside the glTF (in a buffer, or a data: URI); None for an
/// image in a file of its own, which is a texture file like any other.
fn embedded_image(image: &gltf::Image<'_>, buffers: &[Vec<u8>]) -> Option<Result<Vec<u8>, String>> {
    match image.source() {
        gltf::image::Source::Uri { uri, .. } => data_uri(uri),
        gltf::image::Source::View { view, .. } => {
            let range = view.offset()..view.offset() + view.length();
            Some(
                buffers
                    .get(view.buffer().index())
                    .and_then(|b| b.get(range))
                    .map(<[u8]>::to_vec)
                    .ok_or_else(|| "its image data is outside its buffer".into()),
            )
        }
    }
}
