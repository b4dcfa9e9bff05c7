//! The report as a browser shows it: headless Chromium (Debian's `chromium` package) opens a
//! run's `report.html`, every image must load, the first section must be the answers and hold
//! no field name of `summary.json`, and "print to PDF" must give a document.
//!
//! Ignored by `cargo test`, since it needs the browser: `.ci/run` installs Chromium and runs
//! `cargo test --release --test report_browser -- --ignored`. The browser is `chromium` on the
//! PATH, or `TALUS_CHROMIUM`. With `TALUS_SCREENSHOT=FILE` the test keeps its screenshot there.

mod common;

use std::path::Path;
use std::process::Command;

/// A page that opens the report in a frame and writes what it found into `#out`, as JSON.
const CHECK_PAGE: &str = r#"<!DOCTYPE html>
<html><head><meta charset="utf-8"></head><body>
<iframe id="report" src="report.html" width="1200" height="900"></iframe>
<pre id="out">pending</pre>
<script>
const frame = document.getElementById('report');
frame.addEventListener('load', () => {
  const out = document.getElementById('out');
  const d = frame.contentDocument;
  if (!d) { out.textContent = '{"error": "no access to the report"}'; return; }
  const images = [...d.images];
  const broken = images.filter(i => !(i.complete && i.naturalWidth > 0)).map(i => i.alt);
  const headings = [...d.querySelectorAll('h2')];
  let answers = '';
  for (let n = headings[0]; n && n !== headings[1]; n = n.nextElementSibling) {
    answers += n.textContent + '\n';
  }
  out.textContent = JSON.stringify({
    images: images.length,
    broken: broken,
    first: headings.length ? headings[0].textContent : '',
    answers: answers,
  });
});
</script></body></html>
"#;

fn chromium() -> String {
    std::env::var("TALUS_CHROMIUM").unwrap_or_else(|_| "chromium".into())
}

/// Chromium, headless, on `url` with `args`; its stdout.
fn browse(args: &[&str], url: &str) -> String {
    let out = Command::new(chromium())
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--allow-file-access-from-files",
            "--virtual-time-budget=20000",
        ])
        .args(args)
        .arg(url)
        .output()
        .unwrap_or_else(|e| panic!("cannot start {} ({e}): install chromium", chromium()));
    assert!(
        out.status.success(),
        "chromium failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn url(path: &Path) -> String {
    format!("file://{}", path.display())
}

/// Every field name in a JSON value.
fn keys(v: &serde_json::Value, out: &mut Vec<String>) {
    match v {
        serde_json::Value::Object(m) => {
            for (k, v) in m {
                out.push(k.clone());
                keys(v, out);
            }
        }
        serde_json::Value::Array(a) => a.iter().for_each(|v| keys(v, out)),
        _ => {}
    }
}

#[test]
#[ignore]
fn the_report_opens_in_a_browser_with_every_image_and_the_answers_first() {
    // A stream turned by a wall, until the wall has carried it for about 0.1 s.
    let dir = tempfile::tempdir().unwrap();
    let scene = common::write(
        dir.path(),
        "wall.toml",
        talus::validate::STREAM_ON_TALL_WALL,
    );
    let run = dir.path().join("run");
    common::talus_ok(
        &[
            "run",
            scene.to_str().unwrap(),
            "--set",
            "end.time=0.25",
            "-o",
            run.to_str().unwrap(),
        ],
        dir.path(),
    );
    std::fs::write(run.join("check.html"), CHECK_PAGE).unwrap();
    let dom = browse(&["--dump-dom"], &url(&run.join("check.html")));
    let json = dom
        .split_once("<pre id=\"out\">")
        .and_then(|(_, rest)| rest.split_once("</pre>"))
        .map(|(json, _)| {
            json.replace("&lt;", "<")
                .replace("&gt;", ">")
                .replace("&amp;", "&")
        })
        .unwrap_or_else(|| panic!("no result in the page: {dom}"));
    let found: serde_json::Value =
        serde_json::from_str(&json).unwrap_or_else(|e| panic!("{e}: {json}"));
    assert!(found.get("error").is_none(), "{found}");
    let images = found["images"].as_u64().unwrap();
    assert!(images >= 3, "{images} images in the report");
    assert_eq!(
        found["broken"],
        serde_json::json!([]),
        "images that did not load"
    );
    assert_eq!(found["first"], "Answers");
    let answers = found["answers"].as_str().unwrap();
    assert!(answers.contains("design pressure"), "{answers}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(run.join("summary.json")).unwrap()).unwrap();
    let mut names = Vec::new();
    keys(&summary, &mut names);
    for name in names.iter().filter(|n| n.contains('_')) {
        assert!(
            !answers.contains(name.as_str()),
            "the answers show the field name `{name}`: {answers}"
        );
    }

    let report = url(&run.join("report.html"));
    let shot = run.join("report.png");
    browse(
        &[
            &format!("--screenshot={}", shot.display()),
            "--window-size=1100,1800",
            "--hide-scrollbars",
        ],
        &report,
    );
    let png = std::fs::read(&shot).expect("a screenshot");
    assert!(png.starts_with(b"\x89PNG"), "the screenshot is no PNG");
    if let Ok(keep) = std::env::var("TALUS_SCREENSHOT") {
        std::fs::copy(&shot, keep).unwrap();
    }
    let pdf = run.join("report.pdf");
    browse(
        &[
            &format!("--print-to-pdf={}", pdf.display()),
            "--no-pdf-header-footer",
        ],
        &report,
    );
    let pdf = std::fs::read(&pdf).expect("a PDF");
    assert!(pdf.starts_with(b"%PDF"), "print to PDF gave no PDF");
}
