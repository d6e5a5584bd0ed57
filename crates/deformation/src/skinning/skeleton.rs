//! A skeleton of joints and bones, read from and written to libigl's `.tgf` files.
//!
//! A `.tgf` file (trivial graph format, as libigl's `readTGF`/`writeTGF` use it) has three
//! sections separated by lines starting with `#`:
//!
//! ```text
//! 1 0 0 0        joint lines: a 1-based index (not read: joints are numbered by order),
//! 2 0 1 0          then x y z; anything after z is ignored
//! #
//! 1 2 1 0 0      edge lines: two 1-based joints, then optional flags
//! #                (bone, pseudo edge, cage edge)
//! ```
//!
//! An edge is a bone when its bone flag is 1, as libigl reads it, or when it carries no flags at
//! all (libigl's own `writeTGF` writes none, so its files would otherwise have no bones); edges
//! flagged 0 are skipped. The third section (faces) is ignored. [`Skeleton::to_tgf`] writes the
//! bone flag, so libigl reads the bones back.

use meridian_mesh_core::io::escape;
use meridian_mesh_core::nalgebra::Point3;

use crate::error::{DeformError, Result};

/// Joints and the bones between them (each bone a pair of distinct joints).
#[derive(Clone, Debug, PartialEq)]
pub struct Skeleton {
    joints: Vec<Point3<f64>>,
    bones: Vec<[u32; 2]>,
}

impl Skeleton {
    /// A skeleton from joint positions and bones (0-based joint pairs).
    ///
    /// ```
    /// use meridian_deformation::skinning::Skeleton;
    /// use meridian_mesh_core::nalgebra::Point3;
    /// let s = Skeleton::new(vec![Point3::origin(), Point3::new(0.0, 1.0, 0.0)], vec![[0, 1]])?;
    /// assert_eq!(s.n_bones(), 1);
    /// assert!(Skeleton::new(vec![Point3::origin()], vec![[0, 0]]).is_err());
    /// # Ok::<(), meridian_deformation::DeformError>(())
    /// ```
    ///
    /// # Errors
    /// [`DeformError::SkeletonFile`] (line 0) when there is no bone, a joint is not finite, a
    /// bone names a missing joint or joins a joint to itself or to a joint at the same place.
    pub fn new(joints: Vec<Point3<f64>>, bones: Vec<[u32; 2]>) -> Result<Self> {
        let bad = |reason: String| DeformError::SkeletonFile { line: 0, reason };
        if bones.is_empty() {
            return Err(bad("the skeleton has no bone".into()));
        }
        if let Some(j) = joints.iter().position(|p| !p.iter().all(|x| x.is_finite())) {
            return Err(bad(format!("joint {j} is not finite")));
        }
        for (b, &[s, t]) in bones.iter().enumerate() {
            check_bone(b, s, t, &joints).map_err(bad)?;
        }
        Ok(Self { joints, bones })
    }

    /// Joint positions.
    pub fn joints(&self) -> &[Point3<f64>] {
        &self.joints
    }

    /// Bones as 0-based joint pairs, in file order.
    pub fn bones(&self) -> &[[u32; 2]] {
        &self.bones
    }

    /// Number of bones.
    pub fn n_bones(&self) -> usize {
        self.bones.len()
    }

    /// The end points of bone `b`.
    ///
    /// # Panics
    /// If `b` is not below [`Skeleton::n_bones`].
    #[track_caller]
    pub fn bone_segment(&self, b: usize) -> [Point3<f64>; 2] {
        let [s, t] = self.bones[b];
        [self.joints[s as usize], self.joints[t as usize]]
    }

    /// Reads a `.tgf` text (see the module docs).
    ///
    /// ```
    /// use meridian_deformation::skinning::Skeleton;
    /// let s = Skeleton::from_tgf("1 0 0 0\n2 0 1 0\n3 1 1 0\n#\n1 2 1 0 0\n2 3\n3 1 0 0 0\n#\n")?;
    /// assert_eq!(s.bones(), [[0, 1], [1, 2]]); // the last edge is not a bone
    /// assert_eq!(Skeleton::from_tgf(&s.to_tgf())?, s);
    /// # Ok::<(), meridian_deformation::DeformError>(())
    /// ```
    ///
    /// # Errors
    /// [`DeformError::SkeletonFile`] naming the line: a joint line that is not `index x y z`, an
    /// edge line that is not two joint indices, a joint index out of range, a bone from a joint
    /// to itself; line 0 when the file has no bone.
    pub fn from_tgf(text: &str) -> Result<Self> {
        let mut joints = Vec::new();
        let mut bones = Vec::new();
        let mut section = 0;
        for (i, raw) in text.lines().enumerate() {
            let line = raw.trim();
            let bad =
                |reason: String| DeformError::SkeletonFile { line: i + 1, reason: escape(&reason) };
            if line.starts_with('#') {
                section += 1;
                continue;
            }
            if line.is_empty() || section > 1 {
                continue;
            }
            let fields: Vec<&str> = line.split_whitespace().collect();
            if section == 0 {
                if fields.len() < 4 {
                    return Err(bad(format!(
                        "expected a joint `index x y z`, got {} fields",
                        fields.len()
                    )));
                }
                fields[0]
                    .parse::<u64>()
                    .map_err(|_| bad(format!("`{}` is not a joint index", fields[0])))?;
                let mut p = [0.0f64; 3];
                for (k, f) in fields[1..4].iter().enumerate() {
                    p[k] = f
                        .parse::<f64>()
                        .ok()
                        .filter(|x| x.is_finite())
                        .ok_or_else(|| bad(format!("`{f}` is not a finite number")))?;
                }
                joints.push(Point3::new(p[0], p[1], p[2]));
                continue;
            }
            if fields.len() < 2 {
                return Err(bad(format!(
                    "expected an edge `joint joint [flags]`, got {} fields",
                    fields.len()
                )));
            }
            let mut ends = [0u32; 2];
            for (k, f) in fields[..2].iter().enumerate() {
                let j: u64 = f.parse().map_err(|_| bad(format!("`{f}` is not a joint index")))?;
                if j == 0 || j > joints.len() as u64 {
                    return Err(bad(format!(
                        "joint {j} does not exist (joints are numbered 1 to {})",
                        joints.len()
                    )));
                }
                ends[k] = (j - 1) as u32;
            }
            let is_bone = match fields.get(2) {
                None => true,
                Some(f) => {
                    let flag: i64 =
                        f.parse().map_err(|_| bad(format!("`{f}` is not a bone flag (0 or 1)")))?;
                    flag == 1
                }
            };
            if is_bone {
                check_bone(bones.len(), ends[0], ends[1], &joints).map_err(bad)?;
                bones.push(ends);
            }
        }
        if bones.is_empty() {
            return Err(DeformError::SkeletonFile {
                line: 0,
                reason: format!(
                    "no bone found ({} joints): edges after the first `#` line, as `a b` or \
                     `a b 1 0 0`",
                    joints.len()
                ),
            });
        }
        Ok(Self { joints, bones })
    }

    /// The skeleton as `.tgf` text: joints with round-trip precision, each bone with its bone
    /// flag (`a b 1 0 0`).
    pub fn to_tgf(&self) -> String {
        use std::fmt::Write as _;
        let mut s = String::new();
        for (i, p) in self.joints.iter().enumerate() {
            let _ = writeln!(s, "{} {:?} {:?} {:?}", i + 1, p.x, p.y, p.z);
        }
        s.push_str("#\n");
        for &[a, b] in &self.bones {
            let _ = writeln!(s, "{} {} 1 0 0", a + 1, b + 1);
        }
        s.push_str("#\n");
        s
    }
}

/// A bone joins two distinct joints at distinct places.
fn check_bone(b: usize, s: u32, t: u32, joints: &[Point3<f64>]) -> std::result::Result<(), String> {
    let n = joints.len();
    if s as usize >= n || t as usize >= n {
        return Err(format!("bone {b} names joint {} but there are {n} joints", s.max(t)));
    }
    if joints[s as usize] == joints[t as usize] {
        return Err(format!("bone {b} has length zero (joints {s} and {t})"));
    }
    Ok(())
}
