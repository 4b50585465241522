//! Sweeps and contact sheets: each cell is the plain render of its scene, the sheet's layout
//! and embedded spec, labels, and clear errors for fields and values that do not exist.

use std::path::Path;

use image::RgbaImage;
use lightbench::capture::Control;
use lightbench::render::Gpu;
use lightbench::scene::{Scene, Shading};
use lightbench::sweep::{self, Layout, SweepError, SweepSpec, Vary};
use lightbench::text::Font;

use crate::common;
use common::{gpu, lightbench};

fn spec(across: &str, down: Option<&str>, cell: [u32; 2]) -> SweepSpec {
    let scene = Scene::default();
    SweepSpec {
        across: Vary::parse(across, &scene).unwrap(),
        down: down.map(|d| Vary::parse(d, &scene).unwrap()),
        cell,
        msaa: 4,
        wrap: None,
        title: Default::default(),
    }
}

fn sheet(gpu: &Gpu, spec: &SweepSpec, jobs: usize) -> RgbaImage {
    Control::quiet(|control| {
        lightbench::guard::at_once(sweep::render_sheet(
            &lightbench::render::GpuCache::new(&gpu.device, &gpu.queue),
            &Scene::default(),
            Path::new("."),
            spec,
            jobs,
            control,
        ))
    })
    .unwrap()
    .0
}

fn layout(spec: &SweepSpec) -> Layout {
    let scene = Scene::default();
    Layout::new(&Font::default(), spec, &scene, &spec.cells(&scene).unwrap())
}

fn crop(image: &RgbaImage, (x, y): (u32, u32), [w, h]: [u32; 2]) -> RgbaImage {
    image::imageops::crop_imm(image, x, y, w, h).to_image()
}

/// Each cell is, pixel for pixel, `lightbench render` of that cell's scene at the cell size.
#[test]
fn a_cell_equals_a_single_render_of_its_scene() {
    let gpu = gpu();
    let spec = spec("exponent=1,64", Some("shading=phong,blinn_phong"), [97, 61]);
    let sheet = sheet(&gpu, &spec, 2);
    let layout = layout(&spec);
    let dir = tempfile::tempdir().unwrap();
    for cell in spec.cells(&Scene::default()).unwrap() {
        let file = dir.path().join("cell.json");
        std::fs::write(&file, cell.scene.to_json()).unwrap();
        let out = lightbench(
            &[
                "render",
                "--scene",
                "cell.json",
                "--size",
                "97x61",
                "--out",
                "cell.png",
            ],
            dir.path(),
        );
        common::assert_success(&out);
        let single = image::open(dir.path().join("cell.png")).unwrap().to_rgba8();
        let origin = layout.cell_origin(cell.column, cell.row);
        assert!(
            crop(&sheet, origin, spec.cell) == single,
            "cell {:?} differs from its render",
            cell.label
        );
    }
}

#[test]
fn cells_vary_what_the_spec_says_in_order() {
    let spec = spec(
        "exponent=1,4,16",
        Some("shading=phong,blinn_phong"),
        [64, 48],
    );
    let cells = spec.cells(&Scene::default()).unwrap();
    assert_eq!(cells.len(), 6);
    let c = &cells[4]; // second row, middle column
    assert_eq!((c.column, c.row), (1, 1));
    assert!(c.scene.objects.iter().all(|o| o.material.shininess == 4.0));
    assert_eq!(c.scene.shading, Shading::BlinnPhong);
    assert_eq!(c.label, ["light.exponent 4", "shading blinn_phong"]);
    // Everything else is the base scene's.
    let mut expected = Scene::default();
    for object in &mut expected.objects {
        object.material.shininess = 4.0;
    }
    expected.shading = Shading::BlinnPhong;
    assert_eq!(c.scene, expected);

    let positions = Vary::parse("light.position=0,5,5;5,5,0", &Scene::default()).unwrap();
    assert_eq!(positions.values, ["0,5,5", "5,5,0"]);
    let colours = Vary::parse("light.diffuse=#ff0000,#00ff00", &Scene::default()).unwrap();
    assert_eq!(colours.values.len(), 2);
}

/// Width: margins, cells and gaps; height: margins, title, and per row a cell and its caption.
#[test]
fn the_sheet_is_laid_out_in_rows_and_columns_and_carries_its_spec() {
    let gpu = gpu();
    let spec = spec(
        "exponent=2,8,32",
        Some("color_space=linear,gamma"),
        [80, 60],
    );
    let layout = layout(&spec);
    assert_eq!((layout.columns, layout.rows), (3, 2));
    assert_eq!(layout.width, 2 * layout.margin + 3 * 80 + 2 * layout.gap);
    assert_eq!(
        layout.height,
        2 * layout.margin + layout.title_height + 2 * (60 + layout.caption_height) + layout.gap
    );
    let sheet = sheet(&gpu, &spec, 1);
    assert_eq!(sheet.dimensions(), (layout.width, layout.height));
    // Cells do not overlap and stay inside.
    let (x, y) = layout.cell_origin(2, 1);
    assert!(x + 80 + layout.margin == layout.width);
    assert!(y + 60 + layout.caption_height + layout.margin == layout.height);

    // The PNG carries the spec and the scene.
    let dir = tempfile::tempdir().unwrap();
    let out = lightbench(
        &[
            "sweep",
            "--vary",
            "exponent=2,8,32",
            "--vary",
            "color_space=linear,gamma",
            "--cell",
            "80x60",
            "--out",
            "sheet.png",
        ],
        dir.path(),
    );
    common::assert_success(&out);
    let file = dir.path().join("sheet.png");
    let written = image::open(&file).unwrap().to_rgba8();
    assert!(
        written == sheet,
        "the command line's sheet is the library's"
    );
    let metadata = lightbench::picture::read_metadata(&file).unwrap();
    assert_eq!(metadata.sweep, Some(spec));
    assert_eq!(metadata.scene, Scene::default());
}

/// Rendering the cells on several workers changes nothing.
#[test]
fn parallel_cells_give_the_same_sheet() {
    let gpu = gpu();
    let spec = spec("exponent=1,8,64,512", None, [48, 32]);
    assert!(sheet(&gpu, &spec, 1) == sheet(&gpu, &spec, 3));
}

/// Labels are drawn: ink in every caption and the title, nothing drawn over the cells, and text
/// rasterised at the size asked for (crisp at any cell size).
#[test]
fn labels_are_drawn_under_each_cell_at_the_cells_scale() {
    let gpu = gpu();
    let spec = spec("exponent=1,64", None, [160, 120]);
    let layout = layout(&spec);
    let sheet = sheet(&gpu, &spec, 1);
    let ink = |x0: u32, y0: u32, w: u32, h: u32| {
        (y0..y0 + h)
            .flat_map(|y| (x0..x0 + w).map(move |x| (x, y)))
            .filter(|&(x, y)| sheet.get_pixel(x, y).0[0] > 150)
            .count()
    };
    for column in 0..2 {
        let (x, y) = layout.cell_origin(column, 0);
        assert!(
            ink(x, y + 120, 160, layout.caption_height) > 50,
            "caption {column}"
        );
    }
    assert!(ink(0, 0, layout.width, layout.margin + layout.title_height) > 200);

    let font = Font::default();
    let extent = |px: f32| {
        let mut image = RgbaImage::new(400, 100);
        font.draw(
            &mut image,
            0.0,
            0.0,
            px,
            "light.exponent 16",
            [255, 255, 255],
        );
        let rows: Vec<u32> = (0..100)
            .filter(|&y| (0..400).any(|x| image.get_pixel(x, y).0[0] > 128))
            .collect();
        rows.last().unwrap() - rows[0] + 1
    };
    let (small, large) = (extent(12.0), extent(48.0));
    assert!(
        (3.5..=4.5).contains(&(large as f32 / small as f32)),
        "text at 48 px is {large} rows, at 12 px {small}"
    );
    assert!((font.width("abcd", 40.0) - 4.0 * font.width("abcd", 10.0)).abs() < 0.5);
}

#[test]
fn bad_fields_and_values_are_clear_errors() {
    let scene = Scene::default();
    let error = |text: &str| Vary::parse(text, &scene).unwrap_err().to_string();
    let e = error("exponnet=1,2");
    assert!(
        e.contains("unknown field `exponnet`") && e.contains("light.exponent"),
        "{e}"
    );
    let e = error("exponent=1,abc");
    assert!(
        e.contains("light.exponent=abc") && e.contains("not a number"),
        "{e}"
    );
    let e = error("shading=phong,glossy");
    assert!(e.contains("glossy") && e.contains("blinn_phong"), "{e}");
    let e = error("light.position=0,5;1,2,3");
    assert!(
        e.contains("light.position=0,5") && e.contains("expected 3 values"),
        "{e}"
    );
    let e = error("light=1");
    assert!(e.contains("group") && e.contains("light.exponent"), "{e}");
    let e = error("exponent=-5");
    assert!(e.contains("-5") && e.contains("exponent"), "{e}");
    let e = error("light.diffuse=#ff0000,red");
    assert!(e.contains("red"), "{e}");
    let e = error("exponent");
    assert!(e.contains("FIELD=VALUE"), "{e}");
    assert!(matches!(
        Vary::parse("exponent=1,,2", &scene),
        Err(SweepError::Syntax(_))
    ));

    let mut spec = spec("exponent=1,2", None, [8, 8]);
    assert!(
        spec.check()
            .unwrap_err()
            .to_string()
            .contains("cell size 8x8")
    );
    spec.cell = [64, 64];
    spec.down = Some(spec.across.clone());
    assert!(
        spec.check()
            .unwrap_err()
            .to_string()
            .contains("varied twice")
    );
    // Too large a sheet is refused before anything renders (more cells than allowed is the
    // hardening tests').
    let values: Vec<String> = (1..=32).map(|n| n.to_string()).collect();
    let mut big = spec.clone();
    big.across = Vary::parse(&format!("exponent={}", values.join(",")), &scene).unwrap();
    big.down =
        Some(Vary::parse(&format!("camera.fov_y_deg={}", values.join(",")), &scene).unwrap());
    big.cell = [1024, 1024];
    let e = big.check().unwrap_err().to_string();
    assert!(
        e.contains("1024 cells of 1024x1024") && e.contains("megapixels"),
        "{e}"
    );
}

#[test]
fn the_command_line_rejects_bad_sweeps_with_one_line() {
    let dir = tempfile::tempdir().unwrap();
    for (args, words) in [
        (
            vec!["sweep", "--vary", "exponnet=1,2"],
            vec!["unknown field `exponnet`"],
        ),
        (
            vec!["sweep", "--vary", "exponent=1,x"],
            vec!["light.exponent=x", "not a number"],
        ),
        (
            vec!["sweep", "--vary", "exponent=1", "--out", "s.jpg"],
            vec!["PNG"],
        ),
        (
            vec![
                "sweep",
                "--vary",
                "exponent=1",
                "--vary",
                "shading=phong",
                "--vary",
                "normals=analytic",
            ],
            vec!["at most two --vary"],
        ),
        (
            vec!["sweep", "--vary", "exponent=1", "--cell", "8x8"],
            vec!["8x8"],
        ),
        (vec!["sweep"], vec!["--vary"]),
    ] {
        let out = lightbench(&args, dir.path());
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {stderr}");
        assert_eq!(stderr.lines().count(), 1, "{args:?}: {stderr}");
        for w in words {
            assert!(
                stderr.starts_with("error: ") && stderr.contains(w),
                "{args:?}: {stderr}"
            );
        }
    }
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        0,
        "nothing written"
    );
}

/// A sheet renders itself again from what it carries; flags given as well replace the stored.
#[test]
fn sweep_from_a_sheet_reproduces_it() {
    let dir = tempfile::tempdir().unwrap();
    let run = |args: &[&str]| {
        let out = lightbench(args, dir.path());
        common::assert_success(&out);
    };
    run(&[
        "sweep",
        "--vary",
        "light.diffuse=#ff0000,#00ff00",
        "--cell",
        "64x48",
        "--out",
        "a.png",
    ]);
    run(&["sweep", "--from", "a.png", "--out", "b.png"]);
    let [a, b] = ["a.png", "b.png"].map(|f| image::open(dir.path().join(f)).unwrap().to_rgba8());
    assert!(a == b, "the same pixels");
    run(&[
        "sweep", "--from", "a.png", "--cell", "32x24", "--out", "c.png",
    ]);
    let c = lightbench::picture::read_metadata(&dir.path().join("c.png")).unwrap();
    assert_eq!(c.sweep.unwrap().cell, [32, 24]);

    run(&["render", "--size", "40x30", "--out", "capture.png"]);
    let out = lightbench(&["sweep", "--from", "capture.png"], dir.path());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("not a sweep sheet"), "{stderr}");
}

/// Sweeps over materials and lights: a preset gives the object that preset's material, the
/// shininess of one object, a light's colour and whether it is on.
#[test]
fn sweeps_vary_materials_and_lights() {
    use lightbench::scene::{Light, LightKind, Material, Preset};
    let mut scene = Scene::default();
    scene.lights.push(Light::new(LightKind::Spot));
    let presets = Vary::parse("objects.1.material.preset=brass,gold,chrome", &scene).unwrap();
    assert_eq!(presets.field, "objects.1.material.preset");
    let spec = SweepSpec {
        across: presets,
        down: Some(Vary::parse("lights.1.on=true,false", &scene).unwrap()),
        cell: [32, 24],
        msaa: 1,
        wrap: None,
        title: Default::default(),
    };
    let cells = spec.cells(&scene).unwrap();
    assert_eq!(cells.len(), 6);
    assert_eq!(
        cells[1].scene.objects[1].material,
        Material::preset(Preset::Gold)
    );
    assert_eq!(cells[1].scene.objects[0], scene.objects[0]);
    assert!(cells[1].scene.lights[1].on);
    assert!(!cells[4].scene.lights[1].on);
    assert_eq!(cells[4].label, ["preset gold", "lights.1.on false"]);

    let n = Vary::parse("objects.2.material.shininess=5,500", &scene).unwrap();
    let cells = SweepSpec {
        across: n,
        down: Some(Vary::parse("lights.0.diffuse=#ff0000,#00ff00", &scene).unwrap()),
        cell: [32, 24],
        msaa: 1,
        wrap: None,
        title: Default::default(),
    }
    .cells(&scene)
    .unwrap();
    assert_eq!(cells[1].scene.objects[2].material.shininess, 500.0);
    assert_eq!(cells[1].scene.objects[1].material.shininess, 20.0);
    assert_eq!(
        cells[3].scene.lights[0].diffuse,
        lightbench::scene::Srgb([0, 255, 0])
    );

    // Bad values name the field and why, as the scene file's errors do.
    let e = Vary::parse("objects.1.material.preset=brass,tin", &scene)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("tin") && e.contains("expected one of emerald"),
        "{e}"
    );
    let e = Vary::parse("lights.1.outer_deg=5", &scene)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("lights[1].outer_deg") && e.contains("greater than inner_deg"),
        "{e}"
    );
    let e = Vary::parse("lights.3.on=true", &scene)
        .unwrap_err()
        .to_string();
    assert!(e.contains("lights.3.on"), "{e}");
}

/// A sheet of two narrow cells: its title wraps, and every line fits the sheet.
#[test]
fn a_narrow_sheets_title_wraps_within_it() {
    let scene = Scene::default();
    let spec = SweepSpec {
        across: Vary::parse("exponent=10,100", &scene).unwrap(),
        down: None,
        cell: [160, 120],
        msaa: 4,
        wrap: None,
        title: Default::default(),
    };
    let font = Font::default();
    let layout = Layout::new(&font, &spec, &scene, &spec.cells(&scene).unwrap());
    let room = (layout.width - 2 * layout.margin) as f32;
    for line in &layout.title_lines {
        assert!(
            font.width(line, layout.title_px) <= room,
            "{line:?} wider than {room}"
        );
    }
    let all = layout.title_lines.join(" ");
    assert!(
        all.contains("cells 160x120") && all.contains("MSAA 4"),
        "{all}"
    );
}

/// A sheet's title says its fixed values at the panels' precision, and that a first light
/// that is off is off (not its values); a sheet made before (its title form `wrapped`) keeps
/// the numbers as the scene file writes them, so it renders again as it was.
#[test]
fn a_sheets_title_rounds_as_the_panels_do_and_says_a_light_is_off() {
    use lightbench::sweep::TitleLayout;
    let mut scene = Scene::default();
    scene.lights[0].position = glam::Vec3::new(-0.618_584_97_f64 as f32, 2.148_472_5, 4.0);
    scene.lights[0].attenuation = [1.0, 0.012_345, 0.0];
    let title = |scene: &Scene, form: TitleLayout| {
        let spec = SweepSpec {
            across: Vary::parse("exponent=10,100", scene).unwrap(),
            down: None,
            cell: [320, 240],
            msaa: 4,
            wrap: None,
            title: form,
        };
        let font = Font::default();
        Layout::new(&font, &spec, scene, &spec.cells(scene).unwrap())
            .title_lines
            .join(" ")
    };
    let rounded = title(&scene, TitleLayout::default());
    assert!(
        rounded.contains("light.position -0.62, 2.15, 4"),
        "{rounded}"
    );
    assert!(
        rounded.contains("light.attenuation 1, 0.012, 0"),
        "{rounded}"
    );
    let before = title(&scene, TitleLayout::Wrapped);
    assert!(before.contains("light.position -0.6185849"), "{before}");
    scene.lights[0].on = false;
    let off = title(&scene, TitleLayout::default());
    assert!(
        off.contains("light 1 off") && !off.contains("light.position"),
        "{off}"
    );
}
