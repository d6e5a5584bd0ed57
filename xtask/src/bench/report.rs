//! `docs/benchmarks.md`.

use std::fmt::Write as _;

use super::data::BenchData;
use super::{CaseResult, Measured};

/// Machine facts: cores, CPU model, memory.
pub fn machine() -> String {
    let cores = std::thread::available_parallelism().map_or(0, usize::from);
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|s| s.trim().to_owned())
        })
        .unwrap_or_else(|| "unknown CPU".to_owned());
    let mem = std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .next()
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|k| k.parse::<f64>().ok())
        })
        .map_or_else(|| "unknown".to_owned(), |k| format!("{:.1} GiB", k / 1024.0 / 1024.0));
    format!("{cores} cores ({cpu}), {mem} RAM")
}

fn secs(m: &Result<Measured, String>) -> String {
    match m {
        Ok(m) => m.median().map_or_else(|| "-".to_owned(), fmt_time),
        Err(e) => format!(
            "n/a ({})",
            e.lines().next().unwrap_or_default().chars().take(60).collect::<String>()
        ),
    }
}

fn rss(m: &Result<Measured, String>) -> String {
    match m {
        Ok(Measured { peak_rss_kib: Some(k), .. }) => format!("{:.0} MiB", *k as f64 / 1024.0),
        _ => "-".to_owned(),
    }
}

/// The whole report.
pub fn markdown(
    machine: &str,
    date: &str,
    data: &BenchData,
    runs: usize,
    results: &[CaseResult],
    peers: &str,
) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# Benchmarks\n");
    let _ =
        writeln!(s, "Written by `cargo xtask bench` (do not edit by hand); rerun it to refresh.\n");
    let _ = writeln!(s, "- Machine: {machine}");
    let _ = writeln!(s, "- Date: {date}");
    let _ = writeln!(s, "- Peers: {peers}");
    let _ = writeln!(
        s,
        "- Input: {} — {} vertices, {} faces; in-memory size (f64 positions, u32 faces) {:.0} MiB",
        data.origin,
        data.n_vertices,
        data.n_faces,
        (data.n_vertices * 24 + data.n_faces * 12) as f64 / 1048576.0
    );
    let _ = writeln!(
        s,
        "- Method: each side of each case runs in its own process: one warm-up, then the median of {runs} runs; \
         peak memory is that process's peak RSS (it includes the setup, e.g. loading the input for `topology`). \
         Ratio = peer time / our time from the same run (> 1: we are faster). The machine is shared and noisy.\n"
    );
    let _ = writeln!(
        s,
        "| case | what | input | Meridian | peak RSS | peer | peer time | peer peak RSS | ratio peer/ours |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|");
    for r in results {
        let file =
            r.input.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default();
        let ours_t = r.ours.as_ref().ok().and_then(Measured::median);
        for (label, m) in &r.peers {
            let ratio = match (ours_t, m.as_ref().ok().and_then(Measured::median)) {
                (Some(o), Some(p)) if o > 0.0 => format!("{:.2}×", p / o),
                _ => "-".to_owned(),
            };
            let _ = writeln!(
                s,
                "| {} | {} | {file} | {} | {} | {label} | {} | {} | {ratio} |",
                r.case.name,
                r.case.what,
                secs(&r.ours),
                rss(&r.ours),
                secs(m),
                rss(m)
            );
        }
    }
    s
}

/// Current UTC date and time.
pub fn today() -> String {
    std::process::Command::new("date")
        .args(["-u", "+%Y-%m-%d %H:%M UTC"])
        .output()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_owned())
        .unwrap_or_default()
}

/// Medians of our criterion benches.
pub fn criterion_table(medians: &[(String, f64)]) -> String {
    let mut s = String::from(
        "\n## Criterion benches (Meridian only, `cargo bench -p meridian-benches`)\n\n| bench | median |\n|---|---|\n",
    );
    for (id, t) in medians {
        let _ = writeln!(s, "| {id} | {} |", fmt_time(*t));
    }
    s
}

fn fmt_time(t: f64) -> String {
    if t >= 1.0 {
        format!("{t:.3} s")
    } else if t >= 1e-3 {
        format!("{:.2} ms", t * 1e3)
    } else {
        format!("{:.1} µs", t * 1e6)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bench::cases::CASES;

    #[test]
    fn report_rows_give_ratio_peer_over_ours_and_name_missing_sides() {
        let data = BenchData {
            obj: "x.obj".into(),
            ply: "x.ply".into(),
            origin: "test mesh".into(),
            n_vertices: 500_000,
            n_faces: 1_000_000,
        };
        let m = |t: &[f64], k| Ok(Measured { times: t.to_vec(), peak_rss_kib: Some(k) });
        let results = vec![
            CaseResult {
                case: &CASES[0],
                input: "x.obj".into(),
                ours: Err("not in Meridian yet".into()),
                peers: vec![("trimesh", m(&[2.0, 3.0, 1.0], 2048))],
            },
            CaseResult {
                case: &CASES[2], // topology_edges
                input: "x.ply".into(),
                ours: m(&[0.5, 0.4, 0.6], 102_400),
                peers: vec![("trimesh", m(&[2.0, 2.2, 1.8], 204_800))],
            },
        ];
        insta::assert_snapshot!(markdown(
            "2 cores (test CPU), 1.0 GiB RAM",
            "2026-01-01",
            &data,
            3,
            &results,
            "trimesh 1"
        ));
    }
}
