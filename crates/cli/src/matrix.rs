//! 4 × 4 transform files (`--init T.json`, `transform --matrix T.json`) and the `--rotate`,
//! `--translate`, `--scale` values, shared by `register` and `transform`.
//!
//! A matrix file is JSON: four rows of four numbers (row-major, column vectors, `x′ = T·x`), or
//! an object with such a `"transform"` field, which is what `meridian register --json` prints,
//! so a registration can be applied or used as the next start as it is.

use std::path::Path;

use meridian_mesh_core::nalgebra::{
    Isometry3, Matrix3, Matrix4, Rotation3, Translation3, UnitQuaternion, Vector3,
};

use crate::error::{CliError, CliResult};

/// Reads a 4 × 4 matrix file (see the module docs); the last row must be `0 0 0 1`.
///
/// # Errors
/// [`CliError::Usage`] naming the file and what is wrong (not JSON, wrong shape, non-finite
/// entries, a projective last row).
pub fn read_matrix(path: &Path) -> CliResult<Matrix4<f64>> {
    let text = std::fs::read_to_string(path).map_err(CliError::io(path))?;
    let bad = |m: String| CliError::Usage(format!("{}: {m}", path.display()));
    let value: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| bad(format!("not JSON: {e}")))?;
    let rows = value.get("transform").unwrap_or(&value);
    let rows: Vec<Vec<f64>> = serde_json::from_value(rows.clone()).map_err(|_| {
        bad("expected four rows of four numbers, or {\"transform\": [[...], ...]}".into())
    })?;
    if rows.len() != 4 || rows.iter().any(|r| r.len() != 4) {
        return Err(bad(format!(
            "expected a 4 × 4 matrix, got {} rows of lengths {:?}",
            rows.len(),
            rows.iter().map(Vec::len).collect::<Vec<_>>()
        )));
    }
    let m = Matrix4::from_fn(|i, j| rows[i][j]);
    if m.iter().any(|x| !x.is_finite()) {
        return Err(bad("non-finite entry".into()));
    }
    let last = [m[(3, 0)], m[(3, 1)], m[(3, 2)], m[(3, 3)]];
    if (last[0].abs() + last[1].abs() + last[2].abs() + (last[3] - 1.0).abs()) > 1e-12 {
        return Err(bad(format!("the last row must be 0 0 0 1 (an affine map), got {last:?}")));
    }
    Ok(m)
}

/// The rigid motion of a matrix whose 3 × 3 block is a rotation (within 1e-6).
///
/// # Errors
/// [`CliError::Usage`] naming `what` when the block is not a rotation (scaled, sheared or a
/// mirror).
pub fn rigid(m: &Matrix4<f64>, what: &str) -> CliResult<Isometry3<f64>> {
    let r: Matrix3<f64> = m.fixed_view::<3, 3>(0, 0).into_owned();
    let off = (r.transpose() * r - Matrix3::identity()).abs().max();
    if off > 1e-6 || r.determinant() < 0.0 {
        return Err(CliError::Usage(format!(
            "{what}: not a rigid motion (its 3 × 3 block is not a rotation: |RᵀR − I| = {off:.1e}, det = {:.6})",
            r.determinant()
        )));
    }
    let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r));
    Ok(Isometry3::from_parts(Translation3::new(m[(0, 3)], m[(1, 3)], m[(2, 3)]), q))
}

/// Parses `N` comma-separated finite numbers for `flag`.
///
/// # Errors
/// [`CliError::Usage`] naming the flag.
pub fn numbers<const N: usize>(flag: &str, s: &str) -> CliResult<[f64; N]> {
    let v: Vec<f64> = s
        .split(',')
        .map(|t| t.trim().parse::<f64>().ok().filter(|x| x.is_finite()))
        .collect::<Option<_>>()
        .ok_or_else(|| CliError::Usage(format!("{flag} `{s}`: expected finite numbers")))?;
    v.try_into().map_err(|v: Vec<f64>| {
        CliError::Usage(format!("{flag} `{s}`: expected {N} numbers, got {}", v.len()))
    })
}

/// `T = translate · rotate · scale`: scale (one factor or three), then rotate by the angles in
/// degrees about x, then y, then z (fixed axes), then translate.
pub fn compose(scale: [f64; 3], rotate_deg: [f64; 3], translate: [f64; 3]) -> Matrix4<f64> {
    let [rx, ry, rz] = rotate_deg.map(f64::to_radians);
    let r = Rotation3::from_axis_angle(&Vector3::z_axis(), rz)
        * Rotation3::from_axis_angle(&Vector3::y_axis(), ry)
        * Rotation3::from_axis_angle(&Vector3::x_axis(), rx);
    let mut m = Matrix4::identity();
    let block = r.matrix() * Matrix3::from_diagonal(&Vector3::from(scale));
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&block);
    m[(0, 3)] = translate[0];
    m[(1, 3)] = translate[1];
    m[(2, 3)] = translate[2];
    m
}

/// Row-major rows of a matrix, for JSON.
pub fn rows(m: &Matrix4<f64>) -> [[f64; 4]; 4] {
    std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]))
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    #[test]
    fn compose_scales_then_rotates_then_translates() {
        let m = compose([2.0; 3], [0.0, 0.0, 90.0], [1.0, 0.0, 0.0]);
        // (1, 0, 0) → scaled (2, 0, 0) → rotated (0, 2, 0) → moved (1, 2, 0).
        let p = m * meridian_mesh_core::nalgebra::Vector4::new(1.0, 0.0, 0.0, 1.0);
        assert!(
            (p - meridian_mesh_core::nalgebra::Vector4::new(1.0, 2.0, 0.0, 1.0)).norm() < 1e-12
        );
        assert!(rigid(&m, "t").is_err(), "a scale is not rigid");
        let r = compose([1.0; 3], [30.0, -20.0, 10.0], [0.5, 0.0, -1.0]);
        let iso = rigid(&r, "t").unwrap();
        assert!((iso.to_homogeneous() - r).abs().max() < 1e-12);
    }

    #[test]
    fn matrix_files_and_numbers_are_checked() {
        let dir = crate::input::test_dir("matrix");
        let write = |name: &str, text: &str| {
            let p = dir.join(name);
            std::fs::write(&p, text).unwrap();
            p
        };
        let ok = write(
            "t.json",
            r#"{"transform": [[1,0,0,1],[0,1,0,2],[0,0,1,3],[0,0,0,1]], "rmse": 0}"#,
        );
        assert_eq!(read_matrix(&ok).unwrap()[(1, 3)], 2.0);
        let projective = write("p.json", "[[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,1,1]]");
        assert!(read_matrix(&projective).unwrap_err().to_string().contains("last row"));
        let short = write("s.json", "[[1,0,0],[0,1,0],[0,0,1]]");
        assert!(read_matrix(&short).unwrap_err().to_string().contains("4 × 4"));
        assert_eq!(numbers::<3>("--translate", "1, 2,3").unwrap(), [1.0, 2.0, 3.0]);
        assert!(numbers::<3>("--translate", "1,2").is_err());
        assert!(numbers::<1>("--scale", "nan").is_err());
        std::fs::remove_dir_all(&dir).ok();
    }
}
