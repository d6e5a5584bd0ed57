"""Run a per-mesh pipeline over a folder of meshes with Dask, on one machine or a cluster.

For every mesh file in FOLDER (OBJ, PLY, OFF, STL, glTF/GLB): read it, its topology, curvature
statistics, a heat-method geodesic from vertex 0, and a sample of signed-distance points for
neural-sdf training (written as NPZ next to the table when --sdf-dir is given). The results are
gathered into one table, one row per file; a file that fails gets a row with its error, and the
others go on.

    python batch_dask.py FOLDER --out results.csv                 # a LocalCluster, 2 workers
    python batch_dask.py FOLDER --workers 8 --out results.parquet # Parquet needs pyarrow
    python batch_dask.py FOLDER --scheduler tcp://10.0.0.5:8786 --out results.csv

A multi-machine cluster: start `dask scheduler` on one machine and `dask worker
tcp://SCHEDULER:8786` on each of the others (every worker needs `meridian` installed: `pip
install` the same wheel, and the mesh folder on a path they all see, e.g. a network share),
then pass `--scheduler tcp://SCHEDULER:8786`. The script only submits work and gathers rows;
the meshes are read by the workers, so they are never sent through the scheduler.
"""

import argparse
import csv
import pathlib
import sys
import time

EXTENSIONS = {".obj", ".ply", ".off", ".stl", ".gltf", ".glb"}


def process(path, sdf_dir=None, sdf_radius=0.02):
    """One mesh's row. Runs on a worker; every failure becomes an `error` entry."""
    import numpy as np

    import meridian

    row = {"file": pathlib.Path(path).name, "error": ""}
    t0 = time.perf_counter()
    try:
        v, f = meridian.read_triangle_mesh(path)
        topo = meridian.topology(v, f)
        for key in ("vertices", "faces", "components", "boundary_loops", "genus", "closed",
                    "edge_manifold", "area", "volume"):
            row[key] = topo[key]
        k = meridian.gaussian_curvature(v, f)
        row["total_gaussian_curvature"] = float(k.sum())  # 2πχ on a closed mesh
        _, _, k1, k2 = meridian.principal_curvature(v, f)
        h = 0.5 * (k1 + k2)
        row["mean_curvature_median"] = float(np.median(h))
        row["mean_curvature_p95"] = float(np.percentile(np.abs(h), 95))
        d = meridian.HeatMethodDistanceSolver(v, f).compute_distance(0)
        finite = d[np.isfinite(d)]
        row["geodesic_max"] = float(finite.max())
        row["geodesic_mean"] = float(finite.mean())
        p, s = meridian.sdf_samples(v, f, radius=sdf_radius)
        row["sdf_samples"] = len(s)
        row["sdf_inside_fraction"] = float((s < 0).mean())
        if sdf_dir is not None:
            out = pathlib.Path(sdf_dir) / (pathlib.Path(path).stem + ".npz")
            np.savez_compressed(out, points=p, sdf=s)
    except Exception as e:  # noqa: BLE001 - a failed file is a row, not the end of the batch
        row["error"] = f"{type(e).__name__}: {e}"
    row["seconds"] = round(time.perf_counter() - t0, 3)
    return row


def write_table(rows, out):
    """CSV, or Parquet when OUT ends in .parquet (needs pyarrow)."""
    columns = ["file"] + sorted({k for r in rows for k in r} - {"file", "error", "seconds"}) \
        + ["seconds", "error"]
    out = pathlib.Path(out)
    if out.suffix == ".parquet":
        import pyarrow as pa
        import pyarrow.parquet as pq

        pq.write_table(pa.Table.from_pylist(rows), out)
        return
    with out.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=columns, restval="")
        w.writeheader()
        w.writerows(rows)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("folder", type=pathlib.Path)
    ap.add_argument("--out", type=pathlib.Path, default=pathlib.Path("results.csv"))
    ap.add_argument("--scheduler", help="address of a running Dask scheduler (default: a LocalCluster)")
    ap.add_argument("--workers", type=int, default=2, help="LocalCluster workers (default 2)")
    ap.add_argument("--sdf-dir", type=pathlib.Path, help="write each mesh's SDF samples here (NPZ)")
    ap.add_argument("--sdf-radius", type=float, default=0.02)
    args = ap.parse_args(argv)

    from dask.distributed import Client, LocalCluster, as_completed

    files = sorted(p for p in args.folder.iterdir() if p.suffix.lower() in EXTENSIONS)
    if not files:
        print(f"no mesh files in {args.folder}", file=sys.stderr)
        return 2
    if args.sdf_dir is not None:
        args.sdf_dir.mkdir(parents=True, exist_ok=True)
    cluster = None
    if args.scheduler:
        client = Client(args.scheduler)
    else:
        # One thread per worker: each Meridian call already uses every core it is given.
        cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True,
                               dashboard_address=None)
        client = Client(cluster)
    try:
        sdf_dir = None if args.sdf_dir is None else str(args.sdf_dir.resolve())
        futures = [client.submit(process, str(p.resolve()), sdf_dir, args.sdf_radius, pure=False)
                   for p in files]
        rows = []
        for fut in as_completed(futures):
            row = fut.result()
            rows.append(row)
            status = row["error"] or "ok"
            print(f"{row['file']}: {status} ({row['seconds']} s)", file=sys.stderr)
        rows.sort(key=lambda r: r["file"])
        write_table(rows, args.out)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    failed = [r for r in rows if r["error"]]
    print(f"{len(rows) - len(failed)} of {len(rows)} meshes processed, {len(failed)} failed; "
          f"table in {args.out}", file=sys.stderr)
    return 0 if len(failed) < len(rows) else 1


if __name__ == "__main__":
    sys.exit(main())
