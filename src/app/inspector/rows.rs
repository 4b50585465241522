//! One inspection as the inspector's column shows it: (what, value) rows in the course's terms.

use glam::Vec3;

use crate::inspect::{Inspection, SurfaceSource};

/// A vector as the panel shows it.
fn vector(v: Vec3) -> String {
    format!("{:+.3} {:+.3} {:+.3}", v.x, v.y, v.z)
}

/// An RGB in the working space as the panel shows it.
pub(super) fn rgb(v: Vec3) -> String {
    format!("{:.3} {:.3} {:.3}", v.x, v.y, v.z)
}

fn bytes(v: [u8; 4]) -> String {
    format!("{} {} {} ({})", v[0], v[1], v[2], v[3])
}

/// The rows of one inspection, as (what, value) pairs: the panel's column and its tests.
pub fn rows(i: &Inspection) -> Vec<(String, String)> {
    let mut rows = vec![
        ("Object".to_string(), i.object_label.clone()),
        ("Material".into(), i.material.clone()),
        ("Pixel".into(), format!("{}, {}", i.pixel[0], i.pixel[1])),
        ("Position".into(), vector(i.position)),
        ("s, t".into(), format!("{:.4}, {:.4}", i.uv[0], i.uv[1])),
        ("N".into(), vector(i.normal)),
        ("N is".into(), i.normal_source.clone()),
    ];
    // With a relief map: the surface's own N, the map, and the frame it bends N through.
    if let Some(relief) = &i.relief {
        rows.push(("N bent by".into(), relief.clone()));
        rows.push(("Surface N".into(), vector(i.surface_normal)));
    }
    if let (Some(t), Some(b)) = (i.tangent, i.bitangent)
        && (i.relief.is_some() || i.shading == crate::scene::Shading::Tangents)
    {
        rows.push(("T".into(), vector(t)));
        rows.push(("B".into(), vector(b)));
    }
    rows.extend([
        ("V".into(), vector(i.view)),
        (
            "C".into(),
            format!(
                "{} ({})",
                rgb(i.surface),
                match i.surface_source {
                    SurfaceSource::Material => "material",
                    SurfaceSource::Gpu => "GPU sample",
                    SurfaceSource::Unknown => "texture, not sampled yet",
                }
            ),
        ),
    ]);
    for light in &i.lights {
        let name = format!("Light {}", light.light + 1);
        let m = light.mirror_name;
        rows.push((format!("{name}: L"), vector(light.l)));
        rows.push((format!("{name}: {m}"), vector(light.mirror)));
        rows.push((
            format!("{name}: distance"),
            light
                .distance
                .map_or("— (directional)".into(), |d| format!("{d:.3}")),
        ));
        rows.push((format!("{name}: att"), format!("{:.4}", light.attenuation)));
        rows.push((format!("{name}: spot"), format!("{:.4}", light.spot)));
        rows.push((format!("{name}: N·L"), format!("{:+.4}", light.n_dot_l)));
        if let Some(shadow) = light.shadow {
            rows.push((format!("{name}: shadow"), shadow_words(shadow)));
        }
        let cosine = if m == "H" { "N·H" } else { "R·V" };
        rows.push((format!("{name}: {cosine}"), format!("{:+.4}", light.cosine)));
        if let Some(g) = light.microfacet {
            rows.push((format!("{name}: GGX D"), format!("{:.4}", g.d)));
            rows.push((format!("{name}: GGX Vis"), format!("{:.4}", g.vis)));
            rows.push((format!("{name}: GGX F"), rgb(g.f)));
        }
        rows.push((format!("{name}: ambient"), rgb(light.ambient)));
        rows.push((format!("{name}: diffuse"), rgb(light.diffuse)));
        rows.push((format!("{name}: specular"), rgb(light.specular)));
    }
    rows.push(("Ambient".into(), rgb(i.ambient)));
    rows.push(("Diffuse".into(), rgb(i.diffuse)));
    rows.push(("Specular".into(), rgb(i.specular)));
    rows.push((format!("Sum ({})", i.shading.label()), rgb(i.sum)));
    if let (Some(exposed), Some(tone_mapped)) = (i.exposed, i.tone_mapped) {
        let ev = i.exposure_ev;
        rows.push((format!("After exposure (EV {ev:+.1})"), rgb(exposed)));
        rows.push((
            format!("After tone mapping ({})", i.tone_mapping.label()),
            rgb(tone_mapped),
        ));
        if i.false_colour {
            let stops = crate::tone::stops(exposed);
            rows.push((
                "False colour".into(),
                format!(
                    "{stops:+.2} EV of luminance{}",
                    if exposed.max_element() > 1.0 {
                        ", a channel past 1 (striped)"
                    } else {
                        ""
                    }
                ),
            ));
        }
    }
    rows.push((
        "Predicted".into(),
        format!("{} {}", bytes(i.predicted), i.formula),
    ));
    rows.push((
        "GPU drew".into(),
        i.gpu
            .map_or("— (read once the view is still)".into(), bytes),
    ));
    rows.push((
        "Difference".into(),
        match (i.difference, i.at_edge) {
            (Some(d), false) => format!("{d}/255"),
            (Some(d), true) => format!("{d}/255 (at an edge: coverage decides)"),
            (None, _) => "—".into(),
        },
    ));
    if i.opacity < 1.0 {
        rows.push((
            "Note".into(),
            "translucent: blended over what is behind, which the prediction leaves out".into(),
        ));
    }
    rows
}

/// "in shadow: visibility 0 (a ray to the light), 0.33 by the map": the exact answer, and the
/// shadow map's beside it once the GPU's is read.
fn shadow_words(shadow: crate::inspect::ShadowPart) -> String {
    let state = if shadow.exact < 0.5 {
        "in shadow"
    } else {
        "lit"
    };
    let map = match shadow.map {
        Some(v) => format!("{v:.2} by the map"),
        None => "the map's once the view is still".into(),
    };
    format!(
        "{state}: visibility {} (a ray to the light), {map}",
        shadow.exact
    )
}
