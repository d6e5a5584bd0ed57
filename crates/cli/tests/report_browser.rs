//! `meridian demo`'s `report.html` opened in headless Chromium: every picture loads and the page
//! logs no error. Chromium is Debian's `chromium` package; `.ci/run` installs it when it is
//! missing and sets `MERIDIAN_REQUIRE_BROWSER=1`, so CI always runs this test, while a plain
//! `cargo test` on a machine without it prints that it skipped.
#![allow(clippy::unwrap_used, clippy::print_stderr)]

use std::path::{Path, PathBuf};
use std::process::Command;

/// The first Chromium on the PATH (or `MERIDIAN_CHROMIUM`).
fn chromium() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("MERIDIAN_CHROMIUM") {
        return Some(PathBuf::from(p));
    }
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .flat_map(|d| ["chromium", "chromium-browser", "google-chrome"].map(|n| d.join(n)))
        .find(|p| p.is_file())
}

/// A copy of the report with a probe appended: once the page has loaded, it writes how many
/// images decoded (natural width above zero) out of how many into the page, where
/// `--dump-dom` shows it. The report itself stays script-free.
fn probe_page(dir: &Path) -> PathBuf {
    let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
    let probe = r#"<script>window.addEventListener('load', () => {
  const imgs = [...document.images];
  const ok = imgs.filter(i => i.complete && i.naturalWidth > 0).length;
  const p = document.createElement('p');
  p.id = 'meridian-probe';
  p.textContent = `images ${ok}/${imgs.length}`;
  document.body.appendChild(p);
});</script>"#;
    let page = html.replace("</body>", &format!("{probe}</body>"));
    assert_ne!(page, html, "report.html has a </body>");
    let path = dir.join("probe.html");
    std::fs::write(&path, page).unwrap();
    path
}

#[test]
fn the_demo_report_opens_in_a_browser_with_every_picture() {
    let Some(browser) = chromium() else {
        assert!(
            std::env::var_os("MERIDIAN_REQUIRE_BROWSER").is_none(),
            "MERIDIAN_REQUIRE_BROWSER is set but no chromium is on the PATH"
        );
        eprintln!("skipped: no chromium on the PATH (Debian: apt-get install chromium)");
        return;
    };
    let dir = std::env::temp_dir().join(format!("meridian-report-{}", std::process::id()));
    let demo = Command::new(env!("CARGO_BIN_EXE_meridian"))
        .args(["demo", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(demo.status.success(), "demo: {}", String::from_utf8_lossy(&demo.stderr));
    let page = probe_page(&dir);
    let profile = dir.join("chromium-profile");
    let out = Command::new(&browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--no-first-run",
            "--allow-file-access-from-files",
            "--enable-logging=stderr",
            "--v=0",
            "--virtual-time-budget=10000",
            "--dump-dom",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg(format!("file://{}", page.display()))
        .output()
        .unwrap();
    let dom = String::from_utf8_lossy(&out.stdout);
    let log = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "chromium failed: {log}");
    let n_images =
        std::fs::read_to_string(dir.join("report.html")).unwrap().matches("<img").count();
    assert!(n_images >= 8, "the report has {n_images} pictures");
    let want = format!("images {n_images}/{n_images}");
    assert!(dom.contains(&want), "expected `{want}` in the page; log:\n{log}");
    // Console messages reach the log as `CONSOLE(line)`; a missing file as a failed resource.
    for bad in ["CONSOLE", "Failed to load resource", "Uncaught"] {
        let hits: Vec<&str> = log.lines().filter(|l| l.contains(bad)).collect();
        assert!(hits.is_empty(), "{bad}: {hits:#?}");
    }
    std::fs::remove_dir_all(&dir).ok();
}
