//! The pictures beside `docs/benchmarks.md`, written as plain SVG (a few rectangles, lines and
//! labels; a plotting crate would be a dependency for two charts):
//! - `docs/bench/ratios.svg`: one bar per case and peer, peer time / our time on a log axis
//!   (right of 1×: we are faster);
//! - `docs/bench/scaling.svg`: time against mesh size for the operations measured at several
//!   sizes, ours and the peers', log–log.
//!
//! Both are redrawn from the stored records by every `cargo xtask bench` (and `--render`).

use std::fmt::Write as _;

use super::Measured;
use super::record::Record;

/// The operations measured at several sizes: a title, then `(case, faces)` per size. The face
/// counts are those of the cases' inputs (see each case's `what` and `input`).
const SCALING: &[(&str, &[(&str, f64)])] = &[
    (
        "heat precompute",
        &[("heat_precompute_armadillo", 86_482.0), ("heat_precompute_1m", 1_074_744.0)],
    ),
    ("heat solve", &[("heat_solve_armadillo", 86_482.0), ("heat_solve_1m", 1_074_744.0)]),
    (
        "energy fairing, 10 iterations",
        &[("fair_energy_10k", 20_480.0), ("fair_energy_164k", 327_680.0)],
    ),
    ("harmonic map", &[("param_harmonic_cap", 90_816.0), ("param_harmonic_disk_1m", 999_698.0)]),
    ("LSCM", &[("param_lscm_cap", 90_816.0), ("param_lscm_disk_1m", 999_698.0)]),
];

const WIDTH: f64 = 900.0;
const ROW: f64 = 18.0;
const LEFT: f64 = 330.0;
const RIGHT: f64 = 90.0;
const TOP: f64 = 40.0;

/// The ratio bars: `(label, ratio)` per case and peer with both sides measured.
pub fn ratios_svg(records: &[Record]) -> String {
    let bars: Vec<(String, f64)> = records
        .iter()
        .flat_map(|r| {
            let ours = r.ours.measured().and_then(Measured::median);
            r.peers.iter().filter_map(move |p| {
                let peer = p.result.measured().and_then(Measured::median)?;
                let ours = ours.filter(|&o| o > 0.0)?;
                Some((format!("{} vs {}", r.case, p.label), peer / ours))
            })
        })
        .collect();
    // Whole powers of two around the data, at least 1/4× to 4×.
    let lo = bars.iter().map(|b| b.1.log2().floor()).fold(-2.0, f64::min);
    let hi = bars.iter().map(|b| b.1.log2().ceil()).fold(2.0, f64::max);
    let height = TOP + ROW * bars.len() as f64 + 40.0;
    let x = |r: f64| LEFT + (r.log2() - lo) / (hi - lo) * (WIDTH - LEFT - RIGHT);
    let mut s =
        header(WIDTH, height, "Peer time / Meridian time (right of 1×: Meridian is faster)");
    let bottom = TOP + ROW * bars.len() as f64;
    for k in lo as i32..=hi as i32 {
        let r = 2f64.powi(k);
        let px = x(r);
        let stroke = if k == 0 { "#333" } else { "#ddd" };
        let _ = writeln!(
            s,
            r##"<line x1="{px:.1}" y1="{TOP}" x2="{px:.1}" y2="{bottom}" stroke="{stroke}"/><text x="{px:.1}" y="{:.1}" text-anchor="middle" font-size="11">{}</text>"##,
            bottom + 14.0,
            ratio_label(r)
        );
    }
    for (i, (label, r)) in bars.iter().enumerate() {
        let y = TOP + ROW * i as f64;
        let (a, b) = (x(1.0).min(x(*r)), x(1.0).max(x(*r)));
        let fill = if *r >= 1.0 { "#3a923a" } else { "#c0392b" };
        let _ = writeln!(
            s,
            r##"<text x="{:.1}" y="{:.1}" text-anchor="end" font-size="11">{}</text><rect x="{a:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="{fill}"/><text x="{:.1}" y="{:.1}" font-size="11">{r:.2}×</text>"##,
            LEFT - 6.0,
            y + 12.0,
            escape(label),
            y + 3.0,
            (b - a).max(1.0),
            ROW - 6.0,
            b + 4.0,
            y + 12.0
        );
    }
    s.push_str("</svg>\n");
    s
}

/// Time against faces, log–log, one panel per operation of [`SCALING`]; each side (ours and
/// every peer) is a polyline through its measured sizes.
pub fn scaling_svg(records: &[Record]) -> String {
    let find = |case: &str| records.iter().find(|r| r.case == case);
    let (panel_w, panel_h, pad) = (280.0, 200.0, 50.0);
    let columns = 3usize;
    let rows = SCALING.len().div_ceil(columns);
    let height = TOP + rows as f64 * (panel_h + pad) + 20.0;
    let width = 70.0 + columns as f64 * (panel_w + pad);
    let title = "Time against mesh size (log–log): Meridian in blue, peers in grey";
    let mut s = header(width, height, title);
    for (g, (title, cases)) in SCALING.iter().enumerate() {
        let (ox, oy) = (
            60.0 + (g % columns) as f64 * (panel_w + pad),
            TOP + (g / columns) as f64 * (panel_h + pad),
        );
        // Series: ours, then each peer label, as (faces, seconds).
        let mut series: Vec<(String, Vec<(f64, f64)>)> = vec![("Meridian".into(), vec![])];
        for &(case, faces) in *cases {
            let Some(r) = find(case) else { continue };
            if let Some(t) = r.ours.measured().and_then(Measured::median) {
                series[0].1.push((faces, t));
            }
            for p in &r.peers {
                let Some(t) = p.result.measured().and_then(Measured::median) else { continue };
                match series.iter_mut().find(|(l, _)| *l == p.label) {
                    Some((_, pts)) => pts.push((faces, t)),
                    None => series.push((p.label.clone(), vec![(faces, t)])),
                }
            }
        }
        let all: Vec<(f64, f64)> = series.iter().flat_map(|(_, p)| p.iter().copied()).collect();
        let _ = writeln!(
            s,
            r##"<rect x="{ox}" y="{oy}" width="{panel_w}" height="{panel_h}" fill="none" stroke="#999"/><text x="{:.1}" y="{:.1}" text-anchor="middle" font-size="12">{}</text>"##,
            ox + panel_w / 2.0,
            oy - 6.0,
            escape(title)
        );
        if all.is_empty() {
            continue;
        }
        let span = |v: Vec<f64>| {
            let lo = v.iter().copied().fold(f64::INFINITY, f64::min).log10().floor();
            let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max).log10().ceil();
            (lo, if hi > lo { hi } else { lo + 1.0 })
        };
        let (fx0, fx1) = span(all.iter().map(|p| p.0).collect());
        let (ty0, ty1) = span(all.iter().map(|p| p.1).collect());
        let px = |f: f64| ox + (f.log10() - fx0) / (fx1 - fx0) * panel_w;
        let py = |t: f64| oy + panel_h - (t.log10() - ty0) / (ty1 - ty0) * panel_h;
        for k in fx0 as i32..=fx1 as i32 {
            let _ = writeln!(
                s,
                r##"<text x="{:.1}" y="{:.1}" text-anchor="middle" font-size="10">1e{k}</text>"##,
                px(10f64.powi(k)),
                oy + panel_h + 12.0
            );
        }
        for k in ty0 as i32..=ty1 as i32 {
            let _ = writeln!(
                s,
                r##"<text x="{:.1}" y="{:.1}" text-anchor="end" font-size="10">1e{k} s</text>"##,
                ox - 3.0,
                py(10f64.powi(k)) + 3.0
            );
        }
        for (i, (label, pts)) in series.iter().enumerate() {
            if pts.is_empty() {
                continue;
            }
            let colour = if i == 0 { "#1f5fbf" } else { "#888" };
            // Peers share the grey; the second and later are dashed, as in their legend line.
            let dash = if i >= 2 { r#" stroke-dasharray="5,3""# } else { "" };
            let path: Vec<String> =
                pts.iter().map(|&(f, t)| format!("{:.1},{:.1}", px(f), py(t))).collect();
            let _ = writeln!(
                s,
                r##"<polyline points="{}" fill="none" stroke="{colour}" stroke-width="2"{dash}/>"##,
                path.join(" ")
            );
            for &(f, t) in pts {
                let _ = writeln!(
                    s,
                    r##"<circle cx="{:.1}" cy="{:.1}" r="3" fill="{colour}"/>"##,
                    px(f),
                    py(t)
                );
            }
            // The legend: one line per series in the panel's top-left corner.
            let _ = writeln!(
                s,
                r##"<text x="{:.1}" y="{:.1}" font-size="10" fill="{colour}">{}</text>"##,
                ox + 6.0,
                oy + 14.0 + 12.0 * i as f64,
                if i >= 2 { format!("{} (dashed)", escape(label)) } else { escape(label) }
            );
        }
    }
    s.push_str("</svg>\n");
    s
}

fn header(width: f64, height: f64, title: &str) -> String {
    format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width:.0}\" height=\"{height:.0}\" \
         viewBox=\"0 0 {width:.0} {height:.0}\" font-family=\"sans-serif\">\n\
         <rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n\
         <text x=\"{:.0}\" y=\"20\" text-anchor=\"middle\" font-size=\"14\">{}</text>\n",
        width / 2.0,
        escape(title)
    )
}

fn ratio_label(r: f64) -> String {
    if r >= 1.0 { format!("{r:.0}×") } else { format!("1/{:.0}×", 1.0 / r) }
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::super::record::{Outcome, PeerRecord};
    use super::*;

    fn record(case: &str, ours: f64, peer: f64) -> Record {
        let m = |t: f64| Outcome::Ok(Measured { times: vec![t], peak_rss_kib: None });
        Record {
            case: case.into(),
            what: String::new(),
            input: String::new(),
            measured: String::new(),
            machine: String::new(),
            runs: 1,
            peer_versions: String::new(),
            ours: m(ours),
            peers: vec![PeerRecord { label: "libigl".into(), result: m(peer) }],
        }
    }

    #[test]
    fn one_bar_per_measured_pair_on_the_right_side_of_one() {
        let svg = ratios_svg(&[record("fast", 1.0, 4.0), record("slow", 2.0, 1.0)]);
        assert_eq!(svg.matches("<rect x=").count(), 2);
        assert!(svg.contains("fast vs libigl") && svg.contains("4.00×") && svg.contains("0.50×"));
        assert!(svg.contains("#3a923a") && svg.contains("#c0392b"));
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    }

    #[test]
    fn scaling_panels_draw_both_sizes() {
        let svg = scaling_svg(&[
            record("heat_solve_armadillo", 0.01, 0.05),
            record("heat_solve_1m", 0.2, 1.0),
        ]);
        // Ours and libigl, two points each, in the heat-solve panel.
        assert_eq!(svg.matches("<polyline").count(), 2);
        assert_eq!(svg.matches("<circle").count(), 4);
        assert_eq!(svg.matches("<rect x=").count(), SCALING.len());
    }
}
