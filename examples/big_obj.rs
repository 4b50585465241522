//! Writes a sphere of about N triangles as an OBJ (no normals, no texture coordinates): the
//! renderer's own sphere grid, for measuring how lightbench reads and draws a large mesh:
//!
//!     cargo run --release --example big_obj -- 1000000 big.obj

use std::io::Write;

use lightbench::mesh::{SphereSurface, grid};
use lightbench::scene::NormalSource;

fn main() -> std::io::Result<()> {
    let mut args = std::env::args().skip(1);
    let triangles: u64 = args
        .next()
        .and_then(|n| n.parse().ok())
        .unwrap_or(1_000_000);
    let out = args.next().unwrap_or_else(|| "big.obj".into());
    // around × down quads, two triangles each, around = 2 × down.
    let down = ((triangles as f64 / 4.0).sqrt().round() as u32).max(2);
    let mesh = grid(
        &SphereSurface { radius: 1.0 },
        [2 * down, down],
        NormalSource::Analytic,
    );
    let mut file = std::io::BufWriter::new(std::fs::File::create(&out)?);
    writeln!(file, "# a sphere of {} triangles", mesh.indices.len() / 3)?;
    for v in &mesh.vertices {
        let [x, y, z] = v.position;
        writeln!(file, "v {x:.6} {y:.6} {z:.6}")?;
    }
    for t in mesh.indices.chunks_exact(3) {
        writeln!(file, "f {} {} {}", t[0] + 1, t[1] + 1, t[2] + 1)?;
    }
    file.flush()
}
