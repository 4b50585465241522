//! `lightbench albedo`: a specular model's directional albedo at the angles asked for, as JSON:
//! the function the albedo plot draws.

use glam::Vec3;
use serde_json::json;

use super::CliError;
use crate::brdf::{self, Lobe};
use crate::scene::{DEFAULT_SHININESS, ROUGHNESS_RANGE, Shading, alpha_from_shininess};

#[derive(clap::Args, Debug)]
pub struct AlbedoArgs {
    /// The shading mode whose specular term to integrate: phong, blinn_phong, phong_normalized,
    /// blinn_phong_normalized or ggx (gouraud, flat and specular have phong's).
    #[arg(long, value_name = "MODE")]
    pub shading: String,
    /// The exponent n.
    #[arg(long, value_name = "N", default_value_t = DEFAULT_SHININESS, allow_hyphen_values = true)]
    pub shininess: f32,
    /// GGX's α, 0.01 to 1 [default: from the shininess, √(2/(n + 2))].
    #[arg(long, value_name = "A", allow_hyphen_values = true)]
    pub roughness: Option<f32>,
    /// Ks, each 0 to 1.
    #[arg(
        long,
        value_name = "R,G,B",
        default_value = "1,1,1",
        allow_hyphen_values = true
    )]
    pub specular: String,
    /// Incidence angles from the normal, in degrees, 0 to 90, separated by commas.
    #[arg(
        long,
        value_name = "DEGREES",
        default_value = "0,30,60,85",
        allow_hyphen_values = true
    )]
    pub angles: String,
    /// Also print, on stderr, how long the albedo plot's curve of this model takes (its 46
    /// angles, 0 to 90° every 2°): the median of 21 runs.
    #[arg(long)]
    pub stats: bool,
}

/// `text` split at commas into numbers, or an error naming `flag`.
fn numbers(flag: &str, text: &str) -> Result<Vec<f32>, CliError> {
    text.split(',')
        .map(|part| {
            part.trim()
                .parse::<f32>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    CliError::Usage(format!(
                        "{flag} {text}: \"{}\" is not a number",
                        part.trim()
                    ))
                })
        })
        .collect()
}

/// The JSON to print.
pub(super) fn albedo(args: &AlbedoArgs) -> Result<String, CliError> {
    let shading: Shading = serde_json::from_value(json!(args.shading)).map_err(|_| {
        let names: Vec<String> = Shading::ALL
            .iter()
            .map(|m| json!(m).as_str().unwrap_or_default().to_string())
            .collect();
        CliError::Usage(format!(
            "--shading {}: no such mode (there are {})",
            args.shading,
            names.join(", ")
        ))
    })?;
    let model = shading.specular().ok_or_else(|| {
        CliError::Usage(format!(
            "--shading {}: {} shows no highlight, so it has no specular albedo",
            args.shading,
            shading.label()
        ))
    })?;
    let n = args.shininess;
    if !(n.is_finite() && n > 0.0) {
        return Err(CliError::Usage(format!(
            "--shininess {n}: must be a number > 0"
        )));
    }
    if let Some(a) = args.roughness
        && !ROUGHNESS_RANGE.contains(&a)
    {
        return Err(CliError::Usage(format!(
            "--roughness {a}: must be between {} and {} (leave it out to take it from the shininess)",
            ROUGHNESS_RANGE.start(),
            ROUGHNESS_RANGE.end()
        )));
    }
    let ks = numbers("--specular", &args.specular)?;
    let [r, g, b] = ks[..] else {
        return Err(CliError::Usage(format!(
            "--specular {}: expected three values R,G,B",
            args.specular
        )));
    };
    if ks.iter().any(|k| !(0.0..=1.0).contains(k)) {
        return Err(CliError::Usage(format!(
            "--specular {}: each value must be between 0 and 1",
            args.specular
        )));
    }
    let angles = numbers("--angles", &args.angles)?;
    if let Some(bad) = angles.iter().find(|a| !(0.0..=90.0).contains(*a)) {
        return Err(CliError::Usage(format!(
            "--angles {}: {bad} is outside 0 to 90 (degrees from the normal)",
            args.angles
        )));
    }
    let alpha = args.roughness.unwrap_or_else(|| alpha_from_shininess(n));
    let lobe = Lobe {
        model,
        shininess: n,
        alpha,
    };
    let ks = Vec3::new(r, g, b);
    let rows: Vec<Row> = angles
        .iter()
        .map(|&angle| {
            let rho = brdf::albedo(&lobe, ks, angle);
            Row {
                angle_deg: angle,
                rho_s: rho.map(|r| r.to_array()),
                note: rho.is_none().then_some(
                    "unbounded: this model's term does not fall with N·L, so at 90° its albedo is infinite",
                ),
            }
        })
        .collect();
    if args.stats {
        let mut times: Vec<f64> = (0..21)
            .map(|_| {
                let start = web_time::Instant::now();
                std::hint::black_box(brdf::albedo_curve(&lobe, ks, &brdf::plot_angles()));
                start.elapsed().as_secs_f64() * 1000.0
            })
            .collect();
        times.sort_by(f64::total_cmp);
        eprintln!(
            "albedo curve ({} angles, {}): {:.2} ms (median of 21)",
            brdf::plot_angles().len(),
            model.label(),
            times[10]
        );
    }
    let report = Report {
        shading,
        shininess: n,
        roughness: alpha,
        roughness_from: if args.roughness.is_some() {
            "given"
        } else {
            "shininess"
        },
        specular: ks.to_array(),
        albedo: rows,
    };
    Ok(serde_json::to_string_pretty(&report).expect("JSON of numbers and strings") + "\n")
}

/// What `albedo` prints, in this order.
#[derive(serde::Serialize)]
struct Report {
    shading: Shading,
    shininess: f32,
    /// α, given or from n.
    roughness: f32,
    roughness_from: &'static str,
    specular: [f32; 3],
    albedo: Vec<Row>,
}

/// One angle's albedo, per channel; None (null) where it is unbounded, with a note.
#[derive(serde::Serialize)]
struct Row {
    angle_deg: f32,
    rho_s: Option<[f32; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    note: Option<&'static str>,
}
