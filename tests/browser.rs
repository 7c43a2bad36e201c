//! walk.html in headless Chromium: the page renders frames while playing and the time slider
//! moves the figure (the page's own `#selftest`, driven through its real event handlers).
//!
//! Skips with a message where no Chromium is installed, except under CI (`CI` set), where a
//! missing browser is a failure: `.ci/run` installs Debian's `chromium`.

#[path = "support/scratch.rs"]
mod scratch;

use std::process::Command;

use scratch::Scratch;

fn chromium() -> Option<String> {
    if let Ok(path) = std::env::var("CHROMIUM") {
        return Some(path);
    }
    ["chromium", "chromium-browser", "google-chrome"]
        .into_iter()
        .find(|name| {
            Command::new(name)
                .arg("--version")
                .output()
                .is_ok_and(|o| o.status.success())
        })
        .map(String::from)
}

#[test]
fn walk_html_plays_and_the_slider_moves_the_figure() {
    let Some(browser) = chromium() else {
        assert!(
            std::env::var_os("CI").is_none(),
            "CI must have Chromium (Debian package `chromium`, installed by .ci/run)"
        );
        eprintln!(
            "skipping walk_html_plays_and_the_slider_moves_the_figure: no Chromium installed"
        );
        return;
    };
    let dir = Scratch::new("browser");
    let out = Command::new(env!("CARGO_BIN_EXE_biped"))
        .args(["walk", "--out", dir.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let page = dir.join("walk.html");
    let html = std::fs::read_to_string(&page).unwrap();
    assert!(
        !html.contains("http://") && !html.contains("https://"),
        "the page must be self-contained"
    );
    let profile = dir.join("profile");
    let out = Command::new(&browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--disable-quic",
            &format!("--user-data-dir={}", profile.display()),
            "--virtual-time-budget=4000",
            "--dump-dom",
            &format!("file://{}#selftest", page.display()),
        ])
        .output()
        .unwrap();
    let dom = String::from_utf8_lossy(&out.stdout);
    let start = dom
        .find("<pre id=\"selftest\">")
        .expect("the selftest element")
        + 19;
    let end = start + dom[start..].find("</pre>").unwrap();
    let report = dom[start..end].replace("&quot;", "\"");
    assert!(
        report.contains("\"selftest\":\"ok\""),
        "page self-test: {report:?}\nstderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}
