//! Measured quality of every fairing method: `cargo run --release -p meridian-fairing --example
//! measure [MESH.obj]`. Prints, per shape and method, the RMS and maximum distance of the vertices
//! to the clean surface before and after, the triangle quality and the volume change.
#![allow(clippy::print_stdout)]

use meridian_fairing::demo::fairing_demo;

fn main() -> Result<(), meridian_fairing::FairingError> {
    println!(
        "| shape | method | RMS before | RMS after | max after | mean abs(θ−60°) before → after | min angle after | volume change |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for r in fairing_demo(0.01, 1)? {
        println!(
            "| {} | {} | {:.5} | {:.5} | {:.5} | {:.2}° → {:.2}° | {:.2}° | {:+.2}% |",
            r.shape,
            r.method,
            r.before.rms,
            r.after.rms,
            r.after.max,
            r.quality_before.mean_angle_deviation,
            r.quality_after.mean_angle_deviation,
            r.quality_after.min_angle,
            100.0 * r.volume_change
        );
    }
    Ok(())
}
