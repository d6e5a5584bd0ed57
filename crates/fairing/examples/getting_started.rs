//! Getting started with `meridian-fairing`: take a noisy mesh, fair it with Taubin smoothing and
//! with implicit fairing, and compare volume and triangle quality.
//!
//! `cargo run -p meridian-fairing --example getting_started -- [MESH]` (default: a built-in
//! icosphere with 1% Gaussian noise). Writes the implicit result to `faired.obj` in the system's
//! temporary folder.
#![allow(clippy::print_stdout)]

use meridian_fairing::method::{Method, fair};
use meridian_fairing::quality::triangle_quality;
use meridian_fairing::{implicit::ImplicitParams, noise::gaussian_noise, smoothing::TaubinParams};
use meridian_mesh_core::{geometry::signed_volume, io, shapes};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let noisy = match std::env::args().nth(1) {
        Some(path) => io::read(&path)?,
        None => gaussian_noise(&shapes::icosphere(4)?, 0.01, 7)?,
    };
    let v0 = signed_volume(&noisy);
    let q0 = triangle_quality(&noisy);
    println!("input: volume {v0:.5}, smallest angle {:.2}°", q0.min_angle);
    let methods = [
        ("taubin", Method::Taubin(TaubinParams::default())),
        ("implicit", Method::Implicit(ImplicitParams::default())),
    ];
    for (name, method) in methods {
        let out = fair(&noisy, &method)?;
        let q = triangle_quality(&out.mesh);
        println!(
            "{name}: volume change {:+.2}%, smallest angle {:.2}°, mean angle deviation {:.2}° (was {:.2}°)",
            100.0 * (signed_volume(&out.mesh) / v0 - 1.0),
            q.min_angle,
            q.mean_angle_deviation,
            q0.mean_angle_deviation,
        );
        if name == "implicit" {
            let path = std::env::temp_dir().join("faired.obj");
            io::write(&path, &out.mesh)?;
            println!("wrote {}", path.display());
        }
    }
    Ok(())
}
