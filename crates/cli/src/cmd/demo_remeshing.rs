//! The demo's remeshing step: a built-in torus decimated to 10% of its faces, a torus of long
//! thin triangles remeshed to near-equilateral ones, and a sphere with two punched holes filled.
//! `demo.rs` prints the numbers and `demo_report.rs` draws each pair.

use meridian_mesh_core::nalgebra::Vector3;
use meridian_mesh_core::{TriMesh, shapes};
use meridian_remeshing::testing::punch;
use meridian_remeshing::{
    DecimateParams, FillParams, IsotropicParams, QualityReport, Target, decimate, fill_holes,
    isotropic_remesh,
};

use crate::error::{CliError, CliResult};

/// One operation of the step: its input, its output and what it reported.
pub struct Pair {
    /// What was done, for the table and the pictures.
    pub name: &'static str,
    /// The input.
    pub before: TriMesh,
    /// The output.
    pub after: TriMesh,
    /// Faces, angles and distances.
    pub quality: QualityReport,
    /// One more fact of the operation (holes closed, target).
    pub note: String,
}

/// Runs the three operations.
pub fn remeshing_demo() -> CliResult<Vec<Pair>> {
    let err = CliError::demo;
    let torus = shapes::torus(1.0, 0.4, 96, 48)?;
    let target = torus.n_faces() / 10;
    let d = decimate(&torus, &DecimateParams::to_faces(target)).map_err(err("remeshing"))?;
    let quality = d.quality.ok_or_else(|| CliError::Usage("decimation measured nothing".into()))?;
    let decimated = Pair {
        name: "decimated to 10%",
        before: torus,
        after: d.mesh,
        quality,
        note: format!(
            "{} collapses, largest quadric error {:.1e}",
            d.report.collapses, d.report.max_quadric_error
        ),
    };

    // 300 × 24 quads around a torus: triangles about 4 times longer than wide (and adjacent
    // faces 15° apart, below the 30° feature angle, so nothing is locked as a crease).
    let thin = shapes::torus(1.0, 0.4, 300, 24)?;
    let r = isotropic_remesh(&thin, &IsotropicParams::new(Target::Faces(thin.n_faces())))
        .map_err(err("remeshing"))?;
    let remeshed = Pair {
        name: "isotropic remeshing",
        before: thin,
        after: r.mesh,
        quality: r.quality.ok_or_else(|| CliError::Usage("remeshing measured nothing".into()))?,
        note: format!("edge length {:.3}", r.edge_length),
    };

    let sphere = shapes::icosphere(4)?;
    let holed = punch(&sphere, &[(Vector3::z(), 0.55), (-Vector3::x(), 0.4)])?;
    let f = fill_holes(&holed, &FillParams::default()).map_err(err("remeshing"))?;
    let off = f.mesh.positions().iter().map(|p| (p.coords.norm() - 1.0).abs()).fold(0.0, f64::max);
    let filled = Pair {
        name: "holes filled",
        note: format!(
            "{} of {} holes closed, patch at most {off:.3} off the unit sphere",
            f.filled(),
            f.holes.len()
        ),
        before: holed,
        after: f.mesh,
        quality: f.report,
    };
    Ok(vec![decimated, remeshed, filled])
}
