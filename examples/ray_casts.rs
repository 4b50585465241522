//! What a ray cast costs (picking, the inspector's readout and arrows): the BVH of a sphere of
//! about N triangles, made once, against trying every triangle.
//!
//!   cargo run --release --example ray_casts -- [TRIANGLES]

use web_time::Instant;

use glam::{DMat4, DVec3};
use lightbench::mesh::{Model, SphereSurface, grid, ray_hit_detail};
use lightbench::scene::NormalSource;

fn main() {
    let triangles: u32 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(1_000_000);
    // A grid of a × a/2 quads, two triangles each.
    let around = ((triangles as f64).sqrt().round() as u32).max(4);
    let mesh = grid(
        &SphereSurface { radius: 1.0 },
        [around, around / 2],
        NormalSource::Analytic,
    );
    let model = Model::whole(mesh);
    println!("{} triangles", model.triangles());
    let started = Instant::now();
    model.prepare_ray_casts();
    println!(
        "BVH made in {:.0} ms",
        started.elapsed().as_secs_f64() * 1e3
    );
    // Rays from the eye at (0, 0, 4) through points of a 2x2 square round the sphere.
    let eye = DVec3::new(0.0, 0.0, 4.0);
    let rays: Vec<DVec3> = (0..1000)
        .map(|i| {
            let (x, y) = ((i % 40) as f64 / 20.0 - 1.0, (i / 40) as f64 / 12.5 - 1.0);
            (DVec3::new(x * 1.2, y * 1.2, 0.0) - eye).normalize()
        })
        .collect();
    let started = Instant::now();
    let mut hits = 0;
    for dir in &rays {
        hits += usize::from(
            model
                .ray_hit(DMat4::IDENTITY, eye, *dir, lightbench::mesh::Faces::Front)
                .is_some(),
        );
    }
    let bvh = started.elapsed().as_secs_f64() / rays.len() as f64;
    println!(
        "BVH: {:.1} µs a ray ({hits} of {} hit)",
        bvh * 1e6,
        rays.len()
    );
    let started = Instant::now();
    let few = &rays[..20];
    for dir in few {
        ray_hit_detail(
            &model.mesh,
            glam::Mat4::IDENTITY,
            eye.as_vec3(),
            dir.as_vec3(),
        );
    }
    let brute = started.elapsed().as_secs_f64() / few.len() as f64;
    println!(
        "every triangle: {:.1} ms a ray ({:.0} times slower)",
        brute * 1e3,
        brute / bvh
    );
}
