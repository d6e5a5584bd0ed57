//! Dumps winding numbers for a cross-check against libigl (used by the validation script):
//! `compare MESH.obj QUERIES.f64 OUT_PREFIX [CLOUD.f64]` reads N×3 little-endian f64 queries,
//! writes `OUT_PREFIX.exact.f64`, `OUT_PREFIX.fast.f64` (and `.cloud.f64` for a cloud of rows
//! `x y z nx ny nz area`) and prints timings.
#![allow(clippy::print_stdout)]

use std::time::Instant;

use meridian_inside_outside::{
    FastParams, FastWindingNumber, InsideOutside, OrientedPoints, WindingNumber,
};
use nalgebra::{Point3, Vector3};

fn read_f64(path: &str) -> Vec<f64> {
    let bytes = std::fs::read(path).expect("read");
    bytes.chunks_exact(8).map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes"))).collect()
}

fn write_f64(path: &str, v: &[f64]) {
    let bytes: Vec<u8> = v.iter().flat_map(|x| x.to_le_bytes()).collect();
    std::fs::write(path, bytes).expect("write");
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mesh = meridian_mesh_core::io::read(&args[1]).expect("mesh");
    let q: Vec<Point3<f64>> =
        read_f64(&args[2]).chunks(3).map(|c| Point3::new(c[0], c[1], c[2])).collect();
    let threads = rayon::current_num_threads();
    // ONLY=exact|fast|cloud runs one method (for CPU-time measurements with `time`); BETA, ORDER
    // (0, 1, 2) and LEAF set the fast parameters.
    let only = std::env::var("ONLY").unwrap_or_default();
    let beta: f64 = std::env::var("BETA").ok().and_then(|b| b.parse().ok()).unwrap_or(2.0);
    let order = match std::env::var("ORDER").as_deref() {
        Ok("0") => meridian_inside_outside::ExpansionOrder::Zeroth,
        Ok("1") => meridian_inside_outside::ExpansionOrder::First,
        _ => meridian_inside_outside::ExpansionOrder::Second,
    };
    let leaf_size = std::env::var("LEAF").ok().and_then(|b| b.parse().ok()).unwrap_or(8);
    let params = FastParams { beta, order, leaf_size };
    if only.is_empty() || only == "exact" {
        let t = Instant::now();
        let wn = WindingNumber::new(&mesh).expect("wn");
        let build = t.elapsed().as_secs_f64();
        let w = wn.values(&q).expect("eval");
        let total = t.elapsed().as_secs_f64();
        println!(
            "exact: {} faces, {} queries, {threads} threads: build {build:.3}s total {total:.3}s = {:.0} q/s",
            mesh.n_faces(),
            q.len(),
            q.len() as f64 / total
        );
        write_f64(&format!("{}.exact.f64", args[3]), &w);
    }
    if only.is_empty() || only == "fast" {
        let t = Instant::now();
        let f = FastWindingNumber::new(&mesh, &params.clone()).expect("fast");
        let build = t.elapsed().as_secs_f64();
        let w = f.values(&q).expect("eval");
        let total = t.elapsed().as_secs_f64();
        println!("fast: build {build:.3}s total {total:.3}s = {:.0} q/s", q.len() as f64 / total);
        write_f64(&format!("{}.fast.f64", args[3]), &w);
    }
    if only == "rays" {
        let t = Instant::now();
        let rt = meridian_inside_outside::rays::RayTest::new(
            &mesh,
            &meridian_inside_outside::rays::RayParams::default(),
        )
        .expect("rays");
        let v = rt.votes(&q).expect("votes");
        let total = t.elapsed().as_secs_f64();
        println!("rays (9): total {total:.3}s = {:.0} q/s", q.len() as f64 / total);
        write_f64(&format!("{}.rays.f64", args[3]), &v);
        let t = Instant::now();
        let p = rt.parities(&q).expect("parity");
        let total = t.elapsed().as_secs_f64();
        println!("parity: {total:.3}s = {:.0} q/s", q.len() as f64 / total);
        write_f64(&format!("{}.parity.f64", args[3]), &p);
    }
    if let (Some(cloud), true) = (args.get(4), only.is_empty() || only == "cloud") {
        let c = read_f64(cloud);
        let p = c.chunks(7).map(|r| Point3::new(r[0], r[1], r[2])).collect();
        let n = c.chunks(7).map(|r| Vector3::new(r[3], r[4], r[5])).collect();
        let a = c.chunks(7).map(|r| r[6]).collect();
        let t = Instant::now();
        let pts = OrientedPoints::new(p, Some(n), Some(a)).expect("cloud");
        let f = FastWindingNumber::from_points(&pts, &params.clone()).expect("fast");
        let w = f.values(&q).expect("eval");
        println!("cloud: total {:.3}s", t.elapsed().as_secs_f64());
        write_f64(&format!("{}.cloud.f64", args[3]), &w);
        let est = OrientedPoints::new(pts.positions().to_vec(), Some(pts.normals().to_vec()), None)
            .expect("est");
        let f = FastWindingNumber::from_points(&est, &params.clone()).expect("fast");
        write_f64(&format!("{}.cloudest.f64", args[3]), &f.values(&q).expect("eval"));
        write_f64(&format!("{}.areas.f64", args[3]), est.areas());
    }
}
