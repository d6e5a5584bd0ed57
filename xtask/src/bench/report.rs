//! `docs/benchmarks.md`.

use std::fmt::Write as _;

use super::Measured;
use super::record::{Outcome, PeerRecord, Record};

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

fn secs(m: &Outcome) -> String {
    match m {
        Outcome::Ok(m) => m.median().map_or_else(|| "-".to_owned(), fmt_time),
        Outcome::Err(e) => format!(
            "n/a ({})",
            e.lines().next().unwrap_or_default().chars().take(60).collect::<String>()
        ),
    }
}

fn rss(m: &Outcome) -> String {
    match m.measured() {
        Some(Measured { peak_rss_kib: Some(k), .. }) => format!("{:.0} MiB", *k as f64 / 1024.0),
        _ => "-".to_owned(),
    }
}

/// Every peer package once, with its version (`name a / b` when records measured several):
/// records carry `name version, name version, ...` lists that mostly repeat one another.
fn peer_versions(records: &[Record]) -> String {
    let mut packages: std::collections::BTreeMap<&str, std::collections::BTreeSet<&str>> =
        std::collections::BTreeMap::new();
    for r in records {
        for item in r.peer_versions.split(',').map(str::trim).filter(|i| !i.is_empty()) {
            let (name, version) = item.rsplit_once(' ').unwrap_or((item, ""));
            packages.entry(name).or_default().insert(version);
        }
    }
    let list: Vec<String> = packages
        .iter()
        .map(|(name, versions)| {
            let v: Vec<&str> = versions.iter().copied().filter(|v| !v.is_empty()).collect();
            if v.is_empty() { (*name).to_string() } else { format!("{name} {}", v.join(" / ")) }
        })
        .collect();
    list.join(", ")
}

/// The whole report, one row per (case, peer) of the stored records.
pub fn markdown(records: &[Record]) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# Benchmarks\n");
    let _ = writeln!(
        s,
        "Written by `cargo xtask bench` from the records in `docs/bench/` (do not edit by hand); \
         `cargo xtask bench --case NAME` re-measures a case, `--render` only rewrites this file.\n"
    );
    let mut machines: Vec<&str> = records.iter().map(|r| r.machine.as_str()).collect();
    machines.sort_unstable();
    machines.dedup();
    let _ = writeln!(s, "- Machine: {}", machines.join("; "));
    let _ = writeln!(s, "- Peers: {}", peer_versions(records));
    let _ = writeln!(
        s,
        "- Method: each side of each case runs in its own process: one warm-up, then the median of the \
         stated number of runs; peak memory is that process's peak RSS (it includes the setup, e.g. \
         loading the input). Ratio = peer time / our time from the same run (> 1: we are faster). The \
         machine is shared and noisy: each row gives the time and the load average of its run. \
         Rows whose peer is `meridian (Python)` time the same work through the Python module \
         (release wheel, arrays in and out): their ratio is Python time / Rust time, so at most \
         1.10 keeps the binding within 10% of the Rust ratio to every other peer.\n"
    );
    let _ = writeln!(
        s,
        "| case | what | input | Meridian | peak RSS | peer | peer time | peer peak RSS | ratio peer/ours | runs | measured |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|---|---|");
    for r in records {
        let ours_t = r.ours.measured().and_then(Measured::median);
        // A case without peers (ours alone, e.g. a target to meet) still gets its row.
        let peers: Vec<Option<&PeerRecord>> =
            if r.peers.is_empty() { vec![None] } else { r.peers.iter().map(Some).collect() };
        for p in peers {
            let peer_t = p.and_then(|p| p.result.measured().and_then(Measured::median));
            let ratio = match (ours_t, peer_t) {
                (Some(o), Some(t)) if o > 0.0 => format!("{:.2}×", t / o),
                _ => "-".to_owned(),
            };
            let (label, time, mem) = match p {
                Some(p) => (p.label.as_str(), secs(&p.result), rss(&p.result)),
                None => ("(none)", "-".to_owned(), "-".to_owned()),
            };
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} | {label} | {time} | {mem} | {ratio} | {} | {} |",
                r.case,
                r.what,
                r.input,
                secs(&r.ours),
                rss(&r.ours),
                r.runs,
                r.measured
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

    #[test]
    fn report_rows_give_ratio_peer_over_ours_and_name_missing_sides() {
        let m = |t: &[f64], k| Outcome::Ok(Measured { times: t.to_vec(), peak_rss_kib: Some(k) });
        let rec = |case: &str, ours, peers: Vec<PeerRecord>| Record {
            case: case.into(),
            what: "test".into(),
            input: "x.ply (test mesh, 1000000 faces)".into(),
            measured: "2026-01-01 00:00 UTC (load 0.50)".into(),
            machine: "2 cores (test CPU), 1.0 GiB RAM".into(),
            runs: 3,
            peer_versions: "trimesh 1".into(),
            ours,
            peers,
        };
        let records = vec![
            rec(
                "load_obj",
                Outcome::Err("not in Meridian yet".into()),
                vec![PeerRecord { label: "trimesh".into(), result: m(&[2.0, 3.0, 1.0], 2048) }],
            ),
            rec(
                "topology_edges",
                m(&[0.5, 0.4, 0.6], 102_400),
                vec![PeerRecord { label: "trimesh".into(), result: m(&[2.0, 2.2, 1.8], 204_800) }],
            ),
            rec("ours_alone", m(&[1.0, 1.2, 1.1], 1024), vec![]),
        ];
        insta::assert_snapshot!(markdown(&records));
    }
}
