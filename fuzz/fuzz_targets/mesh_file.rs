//! Mesh files: any bytes, read as an OBJ or as glTF (the first byte chooses), give a model
//! within the triangle limit whose indices are all in range and whose normals are unit, or an
//! error, never a panic.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use lightbench::scene::{MeshFile, MeshNormals};

fuzz_target!(|data: &[u8]| {
    let Some((&choice, bytes)) = data.split_first() else {
        return;
    };
    // Files it names (an MTL, a buffer) are looked for where there are none.
    let path = match choice % 3 {
        0 => Path::new("/nonexistent/fuzz.obj"),
        1 => Path::new("/nonexistent/fuzz.gltf"),
        _ => Path::new("/nonexistent/fuzz.glb"),
    };
    let options = MeshFile {
        normals: [MeshNormals::File, MeshNormals::Smooth, MeshNormals::Flat][choice as usize / 3 % 3],
        crease_deg: (choice / 9) as f32 * 7.0,
        fit: choice & 0x80 == 0,
        ..MeshFile::default()
    };
    if let Ok(model) = lightbench::mesh::file::from_bytes(bytes, path, &options, &|_| {}) {
        let mesh = &model.mesh;
        assert!(model.triangles() <= lightbench::limits::MAX_MESH_TRIANGLES);
        assert!(mesh.indices.iter().all(|&i| (i as usize) < mesh.vertices.len()));
        for v in &mesh.vertices {
            let n = glam::Vec3::from(v.normal);
            assert!((n.length() - 1.0).abs() < 1e-3, "normal {n}");
        }
        let end = model.parts.last().map_or(0, |p| p.indices.end);
        assert_eq!(end as usize, mesh.indices.len());
    }
});
