//! What the tests share: the binary as a user runs it, and the GPU adapter (a test that finds
//! none fails and says what it saw).
// The memory test compiles its own copy and uses part of it.
#![allow(dead_code)]

use std::path::Path;
use std::process::{Command, Output};

use lightbench::render::Gpu;

/// `lightbench ARGS` run in `dir`.
pub fn lightbench(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_lightbench"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the binary runs")
}

pub fn gpu() -> Gpu {
    Gpu::new().unwrap_or_else(|e| panic!("a GPU test needs an adapter: {e}"))
}

/// Asserts a failure: exit code 1, one line on stderr starting `error: ` and containing `words`.
/// `output` is a success; else its stderr says why.
pub fn assert_success(output: &Output) {
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
}

pub fn assert_error(output: &Output, words: &[&str]) {
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "stderr: {stderr}");
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 1, "one line of error, got: {stderr}");
    assert!(lines[0].starts_with("error: "), "{stderr}");
    for w in words {
        assert!(
            lines[0].contains(w),
            "the error should mention {w}: {stderr}"
        );
    }
    assert!(!stderr.contains("panicked"), "{stderr}");
}

/// A sphere of radius 1 as OBJ text: the renderer's own sphere grid of `around` × `down` quads,
/// with no normals and no texture coordinates. Its seam is written twice (s = 0 and s = 1,
/// 10⁻¹⁶ apart), and the poles' quads are triangles with two corners in one place.
pub fn sphere_obj(around: u32, down: u32) -> String {
    use lightbench::mesh::{SphereSurface, grid};
    let mesh = grid(
        &SphereSurface { radius: 1.0 },
        [around, down],
        lightbench::scene::NormalSource::Analytic,
    );
    obj_of(&mesh)
}

/// A mesh's positions and triangles as OBJ text.
pub fn obj_of(mesh: &lightbench::mesh::Mesh) -> String {
    use std::fmt::Write;
    let mut obj = String::new();
    for v in &mesh.vertices {
        let [x, y, z] = v.position;
        writeln!(obj, "v {x} {y} {z}").unwrap();
    }
    for t in mesh.indices.chunks_exact(3) {
        writeln!(obj, "f {} {} {}", t[0] + 1, t[1] + 1, t[2] + 1).unwrap();
    }
    obj
}

/// The cube of `tests/fixtures/meshes/cube.obj`: its corners and its triangles, in the order
/// its faces triangulate (each quad a b c d as a b c and a c d).
pub fn cube() -> (Vec<[f32; 3]>, Vec<u32>) {
    let positions = vec![
        [-1.0, -1.0, -1.0],
        [1.0, -1.0, -1.0],
        [1.0, 1.0, -1.0],
        [-1.0, 1.0, -1.0],
        [-1.0, -1.0, 1.0],
        [1.0, -1.0, 1.0],
        [1.0, 1.0, 1.0],
        [-1.0, 1.0, 1.0],
    ];
    let quads = [
        [5, 6, 7, 8],
        [2, 1, 4, 3],
        [1, 5, 8, 4],
        [6, 2, 3, 7],
        [8, 7, 3, 4],
        [1, 2, 6, 5],
    ];
    let indices = quads
        .iter()
        .flat_map(|[a, b, c, d]| [a, b, c, a, c, d].map(|i| i - 1))
        .collect();
    (positions, indices)
}

/// A glTF 2.0 document of one mesh (one primitive, no material) on one node of `scale`, its
/// buffer at `uri` (None: the binary chunk of a .glb).
fn gltf_document(
    positions: &[[f32; 3]],
    indices: &[u32],
    scale: f32,
    uri: Option<String>,
) -> String {
    let (lo, hi) = positions
        .iter()
        .fold(([f32::MAX; 3], [f32::MIN; 3]), |(lo, hi), p| {
            (
                [0, 1, 2].map(|k| lo[k].min(p[k])),
                [0, 1, 2].map(|k| hi[k].max(p[k])),
            )
        });
    let position_bytes = positions.len() * 12;
    let total = position_bytes + indices.len() * 4;
    let uri = uri.map_or(String::new(), |u| format!(r#""uri": "{u}", "#));
    format!(
        r#"{{"asset": {{"version": "2.0"}}, "scene": 0, "scenes": [{{"nodes": [0]}}],
"nodes": [{{"mesh": 0, "scale": [{scale}, {scale}, {scale}]}}],
"meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0}}, "indices": 1}}]}}],
"buffers": [{{{uri}"byteLength": {total}}}],
"bufferViews": [{{"buffer": 0, "byteOffset": 0, "byteLength": {position_bytes}, "target": 34962}},
 {{"buffer": 0, "byteOffset": {position_bytes}, "byteLength": {}, "target": 34963}}],
"accessors": [{{"bufferView": 0, "componentType": 5126, "count": {}, "type": "VEC3", "min": {lo:?}, "max": {hi:?}}},
 {{"bufferView": 1, "componentType": 5125, "count": {}, "type": "SCALAR"}}]}}"#,
        indices.len() * 4,
        positions.len(),
        indices.len()
    )
}

fn gltf_buffer(positions: &[[f32; 3]], indices: &[u32]) -> Vec<u8> {
    let mut bin: Vec<u8> = positions
        .iter()
        .flatten()
        .flat_map(|c| c.to_le_bytes())
        .collect();
    bin.extend(indices.iter().flat_map(|i| i.to_le_bytes()));
    bin
}

/// The mesh as a .glb: a JSON chunk and a binary chunk.
pub fn glb(positions: &[[f32; 3]], indices: &[u32], scale: f32) -> Vec<u8> {
    let mut json = gltf_document(positions, indices, scale, None).into_bytes();
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    let mut bin = gltf_buffer(positions, indices);
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let mut out = Vec::new();
    out.extend(b"glTF");
    out.extend(2u32.to_le_bytes());
    out.extend((total as u32).to_le_bytes());
    out.extend((json.len() as u32).to_le_bytes());
    out.extend(b"JSON");
    out.extend(json);
    out.extend((bin.len() as u32).to_le_bytes());
    out.extend(b"BIN\0");
    out.extend(bin);
    out
}

/// The mesh as a .gltf whose buffer is a base64 data: URI.
pub fn gltf_embedded(positions: &[[f32; 3]], indices: &[u32], scale: f32) -> String {
    use base64::Engine;
    let data = base64::engine::general_purpose::STANDARD.encode(gltf_buffer(positions, indices));
    gltf_document(
        positions,
        indices,
        scale,
        Some(format!("data:application/octet-stream;base64,{data}")),
    )
}

/// A plane lit straight on by a white directional light of `intensity`, Kd 0.5, no ambient,
/// no specular: its linear value is intensity × 0.5 in every channel.
pub fn lit_plane(intensity: f32) -> lightbench::scene::Scene {
    let mut scene = lightbench::scene::Scene::from_json(
        r##"{
            "camera": {"eye": [0, 4, 0.001], "target": [0, 0, 0], "fov_y_deg": 30},
            "objects": [{"kind": "plane", "position": [0, 0, 0], "size": [20, 20],
                         "material": {"color": "#ffffff", "ambient": [0, 0, 0],
                                      "diffuse": [0.5, 0.5, 0.5], "specular": [0, 0, 0]}}]
        }"##,
    )
    .unwrap();
    scene.lights = vec![lightbench::scene::Light {
        direction: glam::Vec3::new(0.0, -1.0, 0.0),
        ambient: lightbench::scene::Srgb::BLACK,
        diffuse: lightbench::scene::Srgb::WHITE,
        specular: lightbench::scene::Srgb::BLACK,
        intensity,
        ..lightbench::scene::Light::new(lightbench::scene::LightKind::Directional)
    }];
    scene
}

/// A lightbench PNG of 4 x 4 pixels carrying `metadata` (the pixels do not matter to it).
pub fn write_picture(path: &Path, metadata: &lightbench::picture::Metadata) {
    let image = image::RgbaImage::from_pixel(4, 4, image::Rgba([1, 2, 3, 255]));
    std::fs::write(
        path,
        lightbench::picture::png_bytes(&image, metadata).unwrap(),
    )
    .unwrap();
}

/// The built-in scene shader without its specular term: a shader whose image is known.
pub fn without_specular() -> String {
    let source = lightbench::render::SCENE_WGSL.replace(
        "working = t.ambient * c + t.diffuse * c + t.specular;",
        "working = t.ambient * c + t.diffuse * c + t.specular * 0.0;",
    );
    assert_ne!(source, lightbench::render::SCENE_WGSL);
    source
}

/// The built-in scene shader with a fragment stage that loops about 10^9 times a pixel.
pub fn looping() -> String {
    let entry = "fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {";
    let source = lightbench::render::SCENE_WGSL.replacen(
        entry,
        &format!(
            "{entry}\n    var spin = 0.0;\n    for (var i = 0u; i < 1000000000u; i++) {{ spin += sin(f32(i) * in.uv.x); }}\n    if spin > 1e30 {{ return vec4<f32>(spin); }}"
        ),
        1,
    );
    assert_ne!(source, lightbench::render::SCENE_WGSL);
    source
}

/// The built-in scene shader whose `vs_gouraud` writes 35 more values than the fragment stage
/// reads: every check passes, and the GPU refuses its pipeline (more inter-stage values than
/// any device takes), which only a per-vertex mode makes.
pub fn wide_gouraud() -> String {
    let extra: String = (5..40)
        .map(|i| format!("    @location({i}) extra{i}: vec4<f32>,\n"))
        .collect();
    let old = "@vertex\nfn vs_gouraud(in: VertexIn) -> VertexOut {\n    var out = placed(in);";
    let new = format!(
        "struct WideOut {{\n    @builtin(position) clip_position: vec4<f32>,\n    \
         @location(0) world_position: vec3<f32>,\n    @location(1) normal: vec3<f32>,\n    \
         @location(2) uv: vec2<f32>,\n    @location(3) vertex_diffuse: vec3<f32>,\n    \
         @location(4) vertex_specular: vec3<f32>,\n{extra}}}\n\
         @vertex\nfn vs_gouraud(in: VertexIn) -> WideOut {{\n    var wide: WideOut;\n    \
         wide.clip_position = placed(in).clip_position;\n    return wide;\n}}\n\
         fn gouraud_unused(in: VertexIn) -> VertexOut {{\n    var out = placed(in);"
    );
    let source = lightbench::render::SCENE_WGSL.replacen(old, &new, 1);
    assert_ne!(source, lightbench::render::SCENE_WGSL);
    source
}
