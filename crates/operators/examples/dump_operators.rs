//! Writes every operator of a mesh as raw little-endian files, for comparison with libigl.
//!
//! Input: `IN.bin` = `u64 nv, u64 nf, nv·3 f64 positions, nf·3 u32 faces` (a throwaway format
//! the validation script writes); output directory `OUT/` gets one `.bin` per operator:
//! sparse matrices as `u64 nrows, u64 ncols, u64 nnz, nnz u64 rows, nnz u64 cols, nnz f64`, dense
//! arrays as `u64 len, len f64`.
//!
//! `cargo run --release -p meridian-operators --example dump_operators -- IN.bin OUT/`

use std::io::Write;

use meridian_mesh_core::{TriMesh, nalgebra::Point3};
use meridian_operators::{
    OperatorsError, SparseMatrix, curvature, gradient, laplacian, mass,
    solver::{MinQuadWithFixed, add_scaled},
};

fn read_mesh(path: &str) -> Result<TriMesh, Box<dyn std::error::Error>> {
    let b = std::fs::read(path)?;
    let u64_at = |o: usize| u64::from_le_bytes(b[o..o + 8].try_into().unwrap_or([0; 8])) as usize;
    let (nv, nf) = (u64_at(0), u64_at(8));
    let mut o = 16;
    let mut pos = Vec::with_capacity(nv);
    for _ in 0..nv {
        let c: Vec<f64> = (0..3)
            .map(|k| f64::from_le_bytes(b[o + 8 * k..o + 8 * k + 8].try_into().unwrap_or([0; 8])))
            .collect();
        pos.push(Point3::new(c[0], c[1], c[2]));
        o += 24;
    }
    let mut faces = Vec::with_capacity(nf);
    for _ in 0..nf {
        let c: Vec<u32> = (0..3)
            .map(|k| u32::from_le_bytes(b[o + 4 * k..o + 4 * k + 4].try_into().unwrap_or([0; 4])))
            .collect();
        faces.push([c[0], c[1], c[2]]);
        o += 12;
    }
    Ok(TriMesh::new(pos, faces)?)
}

fn write_sparse(path: &str, m: &SparseMatrix) -> std::io::Result<()> {
    let mut out = Vec::new();
    let t: Vec<_> = m.triplet_iter().collect();
    for x in [m.nrows(), m.ncols(), t.len()] {
        out.extend_from_slice(&(x as u64).to_le_bytes());
    }
    for e in &t {
        out.extend_from_slice(&(e.row as u64).to_le_bytes());
    }
    for e in &t {
        out.extend_from_slice(&(e.col as u64).to_le_bytes());
    }
    for e in &t {
        out.extend_from_slice(&e.val.to_le_bytes());
    }
    std::fs::File::create(path)?.write_all(&out)
}

fn write_dense(path: &str, v: &[f64]) -> std::io::Result<()> {
    let mut out = Vec::new();
    out.extend_from_slice(&(v.len() as u64).to_le_bytes());
    for x in v {
        out.extend_from_slice(&x.to_le_bytes());
    }
    std::fs::File::create(path)?.write_all(&out)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    if args.len() != 3 {
        return Err("usage: dump_operators IN.bin OUT_DIR".into());
    }
    let mesh = read_mesh(&args[1])?;
    let out = |name: &str| format!("{}/{name}", args[2]);
    std::fs::create_dir_all(&args[2])?;
    match laplacian::cotan_laplacian(&mesh) {
        Ok(l) => write_sparse(&out("cotmatrix.bin"), &l)?,
        Err(e) => std::fs::write(out("cotmatrix.err"), e.to_string())?,
    }
    write_dense(&out("mass_bary.bin"), &mass::vertex_areas(&mesh, mass::MassKind::Barycentric))?;
    write_dense(&out("mass_voronoi.bin"), &mass::vertex_areas(&mesh, mass::MassKind::Voronoi))?;
    if let Ok(g) = gradient::gradient_matrix(&mesh) {
        write_sparse(&out("grad.bin"), &g)?;
    }
    write_dense(&out("gaussian.bin"), &curvature::angle_defect(&mesh))?;
    match laplacian::intrinsic_delaunay_laplacian(&mesh) {
        Ok(idt) => write_sparse(&out("intrinsic.bin"), &idt.laplacian)?,
        Err(e) => std::fs::write(out("intrinsic.err"), e.to_string())?,
    }
    let pc = curvature::principal_curvatures(&mesh, &Default::default())?;
    write_dense(&out("pv1.bin"), &pc.k1)?;
    write_dense(&out("pv2.bin"), &pc.k2)?;
    let bad: Vec<f64> = pc.bad_vertices.iter().map(|&v| v as f64).collect();
    write_dense(&out("pc_bad.bin"), &bad)?;
    // min_quad_with_fixed: A = −L + M (SPD), b = x-coordinate, fixed every 50th vertex to y-coord.
    if let Ok(l) = laplacian::cotan_laplacian(&mesh) {
        let m = mass::mass_matrix(&mesh, mass::MassKind::Voronoi)?;
        let a = add_scaled(&m, &l, -1.0)?;
        let known: Vec<u32> = (0..mesh.n_vertices() as u32).step_by(50).collect();
        let b = faer::Mat::from_fn(mesh.n_vertices(), 1, |i, _| mesh.positions()[i].x);
        let y = faer::Mat::from_fn(known.len(), 1, |i, _| mesh.positions()[known[i] as usize].y);
        let res: Result<faer::Mat<f64>, OperatorsError> = MinQuadWithFixed::new(&a, &known, None)
            .and_then(|q| q.solve(b.as_ref(), y.as_ref(), None));
        match res {
            Ok(x) => write_dense(&out("mqwf.bin"), &x.col(0).iter().copied().collect::<Vec<_>>())?,
            Err(e) => std::fs::write(out("mqwf.err"), e.to_string())?,
        }
    }
    Ok(())
}
