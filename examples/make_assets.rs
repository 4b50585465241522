//! Remakes the built-in textures in `assets/`: `cargo run --example make_assets`.

use lightbench::assets::generate;

fn main() -> std::io::Result<()> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets");
    for (name, image) in [
        ("wood", generate::wood(512)),
        ("planks", generate::planks(512)),
        ("sphere", generate::sphere(1024)),
        ("bricks_normal", generate::bricks_normal(256)),
        ("bumps_normal", generate::bumps_normal(256)),
        ("bumps_height", generate::bumps_height(256)),
    ] {
        let path = dir.join(format!("{name}.png"));
        std::fs::write(&path, generate::png_bytes(&image))?;
        println!(
            "wrote {} ({}x{})",
            path.display(),
            image.width(),
            image.height()
        );
    }
    Ok(())
}
