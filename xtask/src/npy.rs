//! `.npy` access of the harness, on top of `meridian_mesh_core::io::npy`.

use std::path::Path;

use anyhow::{Context, Result};
use meridian_mesh_core::io::npy::{NpyArray, NpyData};

/// An array read from a `.npy` file, widened to `f64` (every dump value and index fits exactly).
#[derive(Clone, Debug, PartialEq)]
pub struct Array {
    /// Dimensions, outermost first.
    pub shape: Vec<usize>,
    /// Values in C order.
    pub data: Vec<f64>,
}

impl Array {
    /// Number of rows (first dimension).
    pub fn rows(&self) -> usize {
        self.shape.first().copied().unwrap_or(1)
    }

    /// Values per row (product of the trailing dimensions).
    pub fn width(&self) -> usize {
        self.shape.iter().skip(1).product()
    }
}

/// Reads a `.npy` file.
pub fn read(path: &Path) -> Result<Array> {
    let a = NpyArray::read(path)
        .with_context(|| format!("{}: not a readable .npy file", path.display()))?;
    Ok(Array { data: a.data.to_f64(), shape: a.shape })
}

/// Writes `data` (C order) as a little-endian `f8` array of `shape`.
pub fn write_f64(path: &Path, shape: &[usize], data: &[f64]) -> Result<()> {
    let a = NpyArray { shape: shape.to_vec(), data: NpyData::F64(data.to_vec()) };
    a.write(path).with_context(|| format!("{}: cannot write", path.display()))
}

/// Writes `data` (C order) as a little-endian `i8` array of `shape` (numpy's default index type).
pub fn write_i64(path: &Path, shape: &[usize], data: &[i64]) -> Result<()> {
    let a = NpyArray { shape: shape.to_vec(), data: NpyData::I64(data.to_vec()) };
    a.write(path).with_context(|| format!("{}: cannot write", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_keeps_shape_and_bits() -> Result<()> {
        let dir = std::env::temp_dir().join(format!("xtask-npy-{}", std::process::id()));
        std::fs::create_dir_all(&dir)?;
        let p = dir.join("a.npy");
        let data = [1.0, -2.5, f64::MIN_POSITIVE, 1e300, 0.1, f64::NAN];
        write_f64(&p, &[2, 3], &data)?;
        let a = read(&p)?;
        assert_eq!((a.rows(), a.width()), (2, 3));
        assert!(a.data.iter().zip(&data).all(|(x, y)| x.to_bits() == y.to_bits()));
        let q = dir.join("i.npy");
        write_i64(&q, &[4], &[0, 7, -1, 1 << 40])?;
        assert_eq!(read(&q)?.data, vec![0.0, 7.0, -1.0, (1u64 << 40) as f64]);
        assert!(read(&dir.join("missing.npy")).is_err());
        std::fs::remove_dir_all(&dir)?;
        Ok(())
    }
}
