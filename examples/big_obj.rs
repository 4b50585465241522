//! Writes a sphere of about N triangles as an OBJ (no normals, no texture coordinates), for
//! measuring how lightbench reads and draws a large mesh:
//!
//!     cargo run --release --example big_obj -- 1000000 big.obj

use std::io::Write;

fn main() -> std::io::Result<()> {
    let mut args = std::env::args().skip(1);
    let triangles: u64 = args
        .next()
        .and_then(|n| n.parse().ok())
        .unwrap_or(1_000_000);
    let out = args.next().unwrap_or_else(|| "big.obj".into());
    // around × down quads, two triangles each, around = 2 × down.
    let down = ((triangles as f64 / 4.0).sqrt().round() as u64).max(2);
    let around = 2 * down;
    let mut file = std::io::BufWriter::new(std::fs::File::create(&out)?);
    writeln!(file, "# a sphere of {} triangles", 2 * around * down)?;
    for j in 0..=down {
        let theta = std::f64::consts::PI * j as f64 / down as f64;
        for i in 0..around {
            let phi = std::f64::consts::TAU * i as f64 / around as f64;
            let p = [
                theta.sin() * phi.cos(),
                theta.cos(),
                -theta.sin() * phi.sin(),
            ];
            writeln!(file, "v {:.6} {:.6} {:.6}", p[0], p[1], p[2])?;
        }
    }
    // The seam shares its vertices: column `around` is column 0.
    let index = |i: u64, j: u64| j * around + i % around + 1;
    for j in 0..down {
        for i in 0..around {
            let (a, b, c, d) = (
                index(i, j),
                index(i + 1, j),
                index(i, j + 1),
                index(i + 1, j + 1),
            );
            writeln!(file, "f {a} {c} {b}\nf {b} {c} {d}")?;
        }
    }
    file.flush()
}
