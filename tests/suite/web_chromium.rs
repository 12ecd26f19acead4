//! The browser page in headless Chromium, with WebGPU on SwiftShader, as a
//! user publishes it: the site `spheres export-web` writes, hosted by
//! `python3 -m http.server` with no `spheres` process running. Its frames
//! must match the native renderer's golden images under the same metric and
//! thresholds, its checker must give the Rust checker's answer on every
//! generated query, and its errors must say what is wrong.
//!
//! Chromium is driven over the DevTools protocol on a pipe
//! (`--remote-debugging-pipe`: JSON messages ending in NUL, the browser
//! reading file descriptor 3 and writing 4), so no WebSocket client is
//! needed. The page says when it is done by setting `document.title` to
//! `rendered` (or `error: …`); screenshots and DOM dumps taken without
//! waiting for that would capture an empty page.

use std::fs::File;
use std::io::{BufRead, BufReader, Write};
use std::os::fd::{FromRawFd, RawFd};
use std::os::unix::process::CommandExt;
use std::process::{Child, Command, Stdio};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use crate::common::{compare_with_golden, GOLDEN_SIZE, LAVAPIPE};
use base64::Engine as _;
use serde_json::{json, Value};

/// How long one page may take to draw its frame on SwiftShader.
const PAGE_TIMEOUT: Duration = Duration::from_secs(120);

/// One browser at a time: two SwiftShader instances on two cores would only
/// slow each other down.
static BROWSER_LOCK: Mutex<()> = Mutex::new(());

/// A headless Chromium with one page attached.
struct Chromium {
    child: Child,
    to_browser: File,
    from_browser: BufReader<File>,
    next_id: u64,
    session: String,
    _profile: tempfile::TempDir,
}

fn chromium_executable() -> String {
    if let Ok(path) = std::env::var("SPHERES_CHROMIUM") {
        return path;
    }
    for name in ["chromium", "chromium-browser", "google-chrome"] {
        let found = Command::new("sh").args(["-c", &format!("command -v {name}")]).output();
        if let Ok(output) = found {
            if output.status.success() {
                return String::from_utf8_lossy(&output.stdout).trim().to_string();
            }
        }
    }
    panic!(
        "the browser test needs Chromium: `scripts/install-deps.sh` installs Debian's `chromium` \
         (or point SPHERES_CHROMIUM at a Chromium or Chrome binary)"
    );
}

/// A pipe whose two ends are closed on exec.
fn cloexec_pipe() -> (RawFd, RawFd) {
    let mut fds = [0; 2];
    // SAFETY: pipe2 writes two descriptors into the array it is given.
    let result = unsafe { libc::pipe2(fds.as_mut_ptr(), libc::O_CLOEXEC) };
    assert_eq!(result, 0, "pipe2 failed: {}", std::io::Error::last_os_error());
    (fds[0], fds[1])
}

impl Chromium {
    fn launch() -> Self {
        let executable = chromium_executable();
        let profile = crate::common::scratch_dir("chromium");
        let (browser_reads, we_write) = cloexec_pipe();
        let (we_read, browser_writes) = cloexec_pipe();
        let mut command = Command::new(&executable);
        command
            .args([
                "--headless",
                "--no-sandbox",
                "--enable-unsafe-webgpu",
                "--use-webgpu-adapter=swiftshader",
                "--enable-features=Vulkan",
                "--disable-background-networking",
                "--disable-component-update",
                "--disable-sync",
                "--disable-default-apps",
                "--no-first-run",
                "--no-default-browser-check",
                "--remote-debugging-pipe",
            ])
            .arg(format!("--user-data-dir={}", profile.path().display()))
            .arg("about:blank")
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::null());
        // SAFETY: only async-signal-safe calls between fork and exec. The
        // ends are first moved above 10 so that placing one on 3 cannot
        // overwrite the other; dup2 leaves the copies open across exec.
        unsafe {
            command.pre_exec(move || {
                let high_read = libc::fcntl(browser_reads, libc::F_DUPFD, 10);
                let high_write = libc::fcntl(browser_writes, libc::F_DUPFD, 10);
                if high_read < 0 || high_write < 0 || libc::dup2(high_read, 3) < 0 || libc::dup2(high_write, 4) < 0 {
                    return Err(std::io::Error::last_os_error());
                }
                Ok(())
            });
        }
        let child = command.spawn().unwrap_or_else(|error| panic!("cannot start {executable}: {error}"));
        // SAFETY: the descriptors came from pipe2 above and are owned here alone.
        let (to_browser, from_browser) = unsafe {
            libc::close(browser_reads);
            libc::close(browser_writes);
            (File::from_raw_fd(we_write), File::from_raw_fd(we_read))
        };
        let mut browser = Self {
            child,
            to_browser,
            from_browser: BufReader::new(from_browser),
            next_id: 0,
            session: String::new(),
            _profile: profile,
        };
        let target = browser.call(None, "Target.createTarget", json!({ "url": "about:blank" }));
        let target_id = target["targetId"].as_str().expect("a target id").to_string();
        let attached = browser.call(None, "Target.attachToTarget", json!({ "targetId": target_id, "flatten": true }));
        browser.session = attached["sessionId"].as_str().expect("a session id").to_string();
        let (width, height) = GOLDEN_SIZE;
        browser.page(
            "Emulation.setDeviceMetricsOverride",
            json!({ "width": width, "height": height, "deviceScaleFactor": 1, "mobile": false }),
        );
        browser
    }

    /// Sends one command and waits for its answer, skipping events.
    fn call(&mut self, session: Option<&str>, method: &str, params: Value) -> Value {
        self.next_id += 1;
        let id = self.next_id;
        let mut message = json!({ "id": id, "method": method, "params": params });
        if let Some(session) = session {
            message["sessionId"] = json!(session);
        }
        let mut bytes = message.to_string().into_bytes();
        bytes.push(0);
        self.to_browser.write_all(&bytes).unwrap_or_else(|error| panic!("{method}: Chromium went away: {error}"));
        loop {
            let mut raw = Vec::new();
            let read = self.from_browser.read_until(0, &mut raw).expect("reading from Chromium");
            assert!(read > 0, "{method}: Chromium closed the DevTools pipe");
            raw.pop();
            let answer: Value = serde_json::from_slice(&raw).expect("Chromium sends JSON");
            if answer["id"] == json!(id) {
                if let Some(error) = answer.get("error") {
                    panic!("{method} failed: {error}");
                }
                return answer["result"].clone();
            }
        }
    }

    /// A command to the attached page.
    fn page(&mut self, method: &str, params: Value) -> Value {
        let session = self.session.clone();
        self.call(Some(&session), method, params)
    }

    /// Opens `url` and waits until the page's title says it is done;
    /// returns that title.
    fn open(&mut self, url: &str) -> String {
        self.page("Page.navigate", json!({ "url": url }));
        self.wait_for(url, "document.title", |title| title == "rendered" || title.starts_with("error"))
    }

    /// Evaluates `expression` (a string) in the page at `url` until `done`
    /// accepts it; returns the accepted value.
    fn wait_for(&mut self, url: &str, expression: &str, done: impl Fn(&str) -> bool) -> String {
        let started = Instant::now();
        loop {
            let evaluated = self.page(
                "Runtime.evaluate",
                json!({ "expression": format!("[location.href, String({expression})]"), "returnByValue": true }),
            );
            let value = &evaluated["result"]["value"];
            let text = value[1].as_str().unwrap_or_default();
            if value[0] == json!(url) && done(text) {
                return text.to_string();
            }
            assert!(started.elapsed() < PAGE_TIMEOUT, "{url}: {expression} still {text:?} after {PAGE_TIMEOUT:?}");
            std::thread::sleep(Duration::from_millis(100));
        }
    }

    /// Evaluates `script`, a promise of a string, in the page; returns the string.
    fn evaluate_to_string(&mut self, script: &str) -> String {
        let evaluated =
            self.page("Runtime.evaluate", json!({ "expression": script, "awaitPromise": true, "returnByValue": true }));
        let text = evaluated["result"]["value"].as_str();
        text.unwrap_or_else(|| panic!("the script ran to a string: {evaluated}")).to_string()
    }

    /// The viewport as a PNG, decoded.
    fn screenshot(&mut self) -> image::RgbaImage {
        let shot = self.page("Page.captureScreenshot", json!({ "format": "png" }));
        let png = base64::engine::general_purpose::STANDARD
            .decode(shot["data"].as_str().expect("screenshot data"))
            .expect("base64");
        image::load_from_memory(&png).expect("a PNG").to_rgba8()
    }
}

impl Drop for Chromium {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// The site `spheres export-web` writes, hosted by `python3 -m http.server`
/// on a free port for the rest of the test binary's life: the page's
/// address. The server stops when this process ends (the shell around it
/// waits for its stdin, which this process holds, to close).
fn page_url() -> String {
    static URL: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    URL.get_or_init(|| {
        // The site lives as long as the test binary (the server serves it).
        let site = crate::common::scratch_dir("site").keep();
        let exported = Command::new(env!("CARGO_BIN_EXE_spheres"))
            .arg("export-web")
            .arg(&site)
            .output()
            .expect("spheres export-web runs");
        assert!(exported.status.success(), "export-web: {}", String::from_utf8_lossy(&exported.stderr));
        let mut server = Command::new("sh")
            .args(["-c", "python3 -u -m http.server 0 --bind 127.0.0.1 --directory \"$1\" & cat >/dev/null; kill $!"])
            .arg("sh")
            .arg(&site)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("python3 runs (scripts/install-deps.sh installs it)");
        let mut line = String::new();
        BufReader::new(server.stdout.take().expect("a pipe")).read_line(&mut line).expect("python3 says its port");
        // "Serving HTTP on 127.0.0.1 port 41873 (http://127.0.0.1:41873/) ..."
        let port = line
            .split_whitespace()
            .skip_while(|word| *word != "port")
            .nth(1)
            .unwrap_or_else(|| panic!("python3 -m http.server said {line:?}"))
            .to_string();
        // Held open (and so the server alive) until the process ends.
        std::mem::forget(server);
        format!("http://127.0.0.1:{port}/")
    })
    .clone()
}

/// A browser on a page of the site that stopped at once (a refused option),
/// for the tests that import the page's modules themselves.
fn browser_on_a_stopped_page() -> Chromium {
    let mut browser = Chromium::launch();
    let url = format!("{}?DEPTH=99", page_url());
    assert!(browser.open(&url).starts_with("error"));
    browser
}

#[test]
fn the_page_draws_the_native_golden_frames() {
    let _one_browser = BROWSER_LOCK.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    let mut browser = Chromium::launch();
    for (golden, query) in [
        ("t1_aa_depth3", "time=1"),
        ("t1_noaa_depth3", "time=1&ANTIALIASING_ENABLED=false"),
        ("t7.3_m250_aa_depth1", "time=7.3&mouse=250,0&DEPTH=1"),
        ("t42_m640_noaa_depth8", "time=42&mouse=640,0&ANTIALIASING_ENABLED=false&DEPTH=8"),
        ("t1_aa_depth3_textbook", "time=1&INTERSECTION=textbook"),
        ("t0_aa_depth3", "time=0"),
        // Adaptive antialiasing's two passes draw the grid's frame.
        ("t1_aa_depth3", "time=1&ANTIALIASING_MODE=adaptive"),
        ("t3.9_m0_aa_depth3", "time=3.9&ANTIALIASING_MODE=adaptive"),
        // …and at every grid, here the 4 × 4.
        ("t1_grid4_depth3", "time=1&SAMPLE_GRID=4"),
        ("t1_grid4_depth3", "time=1&SAMPLE_GRID=4&ANTIALIASING_MODE=adaptive"),
    ] {
        let url = format!("{}?{query}", page_url());
        let title = browser.open(&url);
        assert_eq!(title, "rendered", "{url}");
        let frame = browser.screenshot();
        assert_eq!(frame.dimensions(), GOLDEN_SIZE, "{url}: the screenshot is the viewport, exactly the frame");
        let label = format!("web_{golden}{}", if query.contains("adaptive") { "_adaptive" } else { "" });
        let difference = compare_with_golden(golden, &label, &frame, LAVAPIPE);
        eprintln!("browser {query} against {golden}: {difference}");
    }
}

#[test]
fn the_page_says_what_is_wrong() {
    let _one_browser = BROWSER_LOCK.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    let mut browser = Chromium::launch();
    // Refused with `spheres render --set`'s words, after the place each
    // names (`URL parameter DEPTH=99` there, `--set DEPTH=99` here).
    for argument in ["DEPTH=99", "DEPTH=abc", "DEPHT=3"] {
        let title = browser.open(&format!("{}?time=1&{argument}", page_url()));
        let rendered = Command::new(env!("CARGO_BIN_EXE_spheres"))
            .args(["render", "--size", "8x8", "--out", "/nonexistent/never.png", "--set", argument])
            .output()
            .expect("spheres render runs");
        let refusal = String::from_utf8_lossy(&rendered.stderr).trim().to_string();
        let native = refusal.strip_prefix(&format!("error: --set {argument}: ")).unwrap_or_else(|| panic!("{refusal}"));
        assert_eq!(title, format!("error: URL parameter {argument}: {native}"), "{argument}");
    }
    // A browser without WebGPU: the page must say so instead of staying blank.
    browser.page("Page.enable", json!({}));
    browser.page(
        "Page.addScriptToEvaluateOnNewDocument",
        json!({ "source": "Object.defineProperty(Navigator.prototype, 'gpu', { get: () => undefined });" }),
    );
    let title = browser.open(&format!("{}?time=2", page_url()));
    assert!(title.starts_with("error: This browser has no WebGPU"), "{title}");
}

/// Queries for the two checkers: every option's valid values and edges,
/// values out of range and of the wrong type, the TOML forms a value may
/// take, unknown keys with and without a "did you mean", the frame's own
/// keys, the field of view's two keys together, and pseudo-random mixes.
fn checker_queries() -> Vec<String> {
    use spheres::config::{ValueKind, OPTION_SPECS};
    let encode = |pairs: &[(&str, &str)]| {
        let mut query = form_urlencoded::Serializer::new(String::new());
        for (key, value) in pairs {
            query.append_pair(key, value);
        }
        query.finish()
    };
    let mut values_of: Vec<(&str, Vec<String>)> = Vec::new();
    for spec in OPTION_SPECS {
        let mut values: Vec<String> = vec![spec.default.to_string(), "abc".into(), "true".into(), r#""3""#.into()];
        match spec.kind {
            ValueKind::Boolean => values.extend(["false", "1", "0.5", "TRUE", "'true'"].map(String::from)),
            ValueKind::Integer { min, max } => {
                values.extend([min, max, (min + max) / 2, min - 1, max + 1].map(|value| value.to_string()));
                values.extend(
                    [
                        "2.5",
                        "1e1",
                        "0x3",
                        "0o7",
                        "0b11",
                        "1_0",
                        "+4",
                        "-0",
                        "03",
                        "99999999999999999999",
                        "3 # three",
                        "3#c",
                        "3 4",
                        "0x",
                    ]
                    .map(String::from),
                );
            }
            ValueKind::Number { min, max } => {
                for value in [min, max, min + (max - min) * 0.37, min - 1.0, max * 2.0 + 1.0, -0.0] {
                    values.push(spheres::config::format_number(value));
                }
                values.extend(
                    [
                        "1e400",
                        "inf",
                        "-inf",
                        "+inf",
                        "nan",
                        "-nan",
                        "1_0.5",
                        "5e-1",
                        "5E+1",
                        ".5",
                        "5.",
                        "1.e3",
                        "7",
                        "0.1e-3",
                        "1e-7",
                        "123456789012345678901234.5",
                    ]
                    .map(String::from),
                );
            }
            ValueKind::Choice(choices) => {
                values.extend(choices.iter().map(|choice| choice.to_string()));
                values.extend(choices.iter().map(|choice| format!("'{choice}'")));
                values.extend(choices.iter().map(|choice| format!("\"{choice}\" # chosen")));
                values.extend(
                    [
                        "GRID",
                        "5",
                        r#""a\"b""#,
                        "'''x'''",
                        r#""""y""""#,
                        r#""\u0041""#,
                        r#""\x41\e""#,
                        "\"tab\there\"",
                        r#""bad\q""#,
                        "'it''s'",
                        "\u{1}",
                        "ü",
                    ]
                    .map(String::from),
                );
            }
        }
        values_of.push((spec.key, values));
    }
    let mut queries: Vec<String> = Vec::new();
    for (key, values) in &values_of {
        for value in values {
            queries.push(encode(&[(key, value)]));
        }
    }
    for (key, value) in [
        ("DEPHT", "3"),
        ("depth", "3"),
        ("FOO", "1"),
        ("", "5"),
        ("ANTIALIASING", "true"),
        ("A=B", "1"),
        ("DÉPTH", "3"),
        ("ß", "1"),
        ("time", "1"),
        ("time", "-2.5"),
        ("time", "soon"),
        ("time", "inf"),
        ("time", "1e3"),
        ("time", " 7.3 "),
        ("time", ".5"),
        ("time", "5."),
        ("time", "1e400"),
        ("time", "nan"),
        ("time", "1_0"),
        ("time", "0x10"),
        ("mouse", "250,0"),
        ("mouse", "1,2,3,4"),
        ("mouse", "1"),
        ("mouse", "1,2,3"),
        ("mouse", "a,b"),
        ("mouse", "1e39,0"),
        ("mouse", " 3 , 4 "),
        ("mouse", "nan,0"),
        ("mouse", "0.1,-0.3"),
        ("present", "canvas"),
        ("present", "copy"),
        ("present", "screen"),
    ] {
        queries.push(encode(&[(key, value)]));
    }
    for raw in [
        "",
        "DEPTH",
        "DEPTH=",
        "DEPTH=%205%20",
        "DEPTH=+5",
        "DEPTH=5&DEPTH=6",
        "DEPTH=99&FOO=1",
        "FOO=1&DEPTH=99",
        "START_FOV=170",
        "VARIANCE_FOV=89",
        "START_FOV=100&VARIANCE_FOV=89",
        "VARIANCE_FOV=30&START_FOV=160",
        "START_FOV=10&VARIANCE_FOV=5",
        "START_FOV=1.5",
        "PASS=compute&DEPTH=2",
        "ANTIALIASING_MODE=adaptive",
        "ANTIALIASING_MODE=adaptive&SAMPLE_GRID=2",
        "ANTIALIASING_MODE=adaptive&ANTIALIASING_ENABLED=false",
        "DEPTH=%zz",
        "DEPTH=%ff",
        "time=1&mouse=250,0&DEPTH=5&ANTIALIASING_ENABLED=false",
        "&&DEPTH=4&&",
        "utm_source=mastodon&DEPTH=2&fbclid=x1",
        "UTM_SOURCE=x",
        "ANTIALIASING_MODE=adaptive2",
        "INTERSECTION=robust-x",
    ] {
        queries.push(raw.to_string());
    }
    // Mixes: two to four parameters from the pools above.
    let mut state = 0x5eed_u64;
    let mut next = move |below: usize| {
        // A 64-bit linear congruential step (Knuth's MMIX constants).
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((state >> 33) as usize) % below
    };
    for _ in 0..200 {
        let count = 2 + next(3);
        let pairs: Vec<(&str, &str)> = (0..count)
            .map(|_| {
                let (key, values) = &values_of[next(values_of.len())];
                // Mostly values a key takes, so that mixes get past the first.
                (*key, values[if next(3) == 0 { next(values.len()) } else { 0 }].as_str())
            })
            .collect();
        queries.push(encode(&pairs));
    }
    queries
}

/// Whether two page states agree: the same keys and texts, numbers equal as
/// f64 (JavaScript writes 3 where Rust writes 3.0).
fn same_state(page: &Value, rust: &Value) -> bool {
    match (page, rust) {
        (Value::Number(a), Value::Number(b)) => a.as_f64() == b.as_f64(),
        (Value::Array(a), Value::Array(b)) => a.len() == b.len() && a.iter().zip(b).all(|(a, b)| same_state(a, b)),
        (Value::Object(a), Value::Object(b)) => {
            a.len() == b.len() && a.iter().all(|(key, value)| b.get(key).is_some_and(|other| same_state(value, other)))
        }
        (a, b) => a == b,
    }
}

#[test]
fn the_pages_checker_gives_the_rust_checkers_answer_on_every_generated_query() {
    let _one_browser = BROWSER_LOCK.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    let mut browser = browser_on_a_stopped_page();
    let queries = checker_queries();
    let script = format!(
        "Promise.all([import('./options.js'), fetch('site.json').then((response) => response.json())])
            .then(([{{ pageState }}, site]) => JSON.stringify({}.map((query) => {{
                const state = pageState(site, query);
                delete state.values;
                return state;
            }})))",
        Value::from(queries.clone())
    );
    let page: Vec<Value> = serde_json::from_str(&browser.evaluate_to_string(&script)).expect("page states");
    assert_eq!(page.len(), queries.len());
    let mut refused = 0;
    let mut disagreements = Vec::new();
    for (query, page) in queries.iter().zip(&page) {
        let rust = spheres::web::page_state_of(query);
        refused += usize::from(rust.get("error").is_some());
        if !same_state(page, &rust) {
            disagreements.push(format!("{query:?}:\n  page: {page}\n  rust: {rust}"));
        }
    }
    eprintln!("{} queries, {refused} refused, {} disagreements", queries.len(), disagreements.len());
    assert!(disagreements.is_empty(), "{}", disagreements.join("\n"));
    assert!(refused > queries.len() / 4 && refused < queries.len() * 3 / 4, "both answers are tried: {refused}");
}

#[test]
fn the_animated_page_moves_shows_its_frame_time_and_takes_the_panels_changes() {
    let _one_browser = BROWSER_LOCK.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    let mut browser = Chromium::launch();
    // present=copy: headless Chromium's WebGPU canvas stays black (see the
    // module's notes), so the frames go through a 2D canvas, as stills do.
    let url = format!("{}?DEPTH=2&ANTIALIASING_ENABLED=false&present=copy", page_url());
    browser.page("Page.navigate", json!({ "url": url }));
    let status = browser.wait_for(&url, "document.getElementById('status').textContent", |text| {
        text.contains("per frame") || text.contains("rror")
    });
    assert!(status.contains("per frame") && status.contains("DEPTH=2"), "{status}");
    browser.wait_for(&url, "window.spheresFramesDrawn", |drawn| drawn.parse::<u32>().is_ok_and(|n| n >= 3));
    let first = browser.screenshot();
    let drawn = browser.wait_for(&url, "window.spheresFramesDrawn", |_| true);
    browser.wait_for(&url, "window.spheresFramesDrawn", |now| {
        now.parse::<u32>().ok() > drawn.parse::<u32>().ok().map(|n| n + 2)
    });
    let later = browser.screenshot();
    let title = browser.wait_for(&url, "document.title", |_| true);
    assert!(!title.starts_with("error"), "{title}");
    let lit = |frame: &image::RgbaImage| frame.pixels().filter(|p| p[0] > 40 || p[1] > 40 || p[2] > 40).count();
    assert!(lit(&first) > first.pixels().len() / 2, "the animated frame shows the room");
    // Below the frame-time overlay, which changes on its own.
    let bottom = |frame: &image::RgbaImage| image::imageops::crop_imm(frame, 0, 120, 320, 60).to_image();
    assert_ne!(bottom(&first), bottom(&later), "the animation moves between frames");

    // The site holds exactly what the page loads: the document and every
    // resource it fetched are the exported files, all of them.
    let loaded = browser.wait_for(
        &url,
        "JSON.stringify(['index.html', ...performance.getEntriesByType('resource').map((entry) => new URL(entry.name).pathname.slice(1))])",
        |_| true,
    );
    let mut loaded: Vec<String> = serde_json::from_str(&loaded).unwrap();
    loaded.sort();
    loaded.dedup();
    let mut exported: Vec<String> = spheres::web::site_file_names().iter().map(|name| name.to_string()).collect();
    exported.sort();
    assert_eq!(loaded, exported, "the page loads every exported file and nothing else");

    // The panel: P opens it; a slider's change goes into the URL and the
    // frame; a refused one shows its message and changes nothing.
    let set = |browser: &mut Chromium, key: &str, value: &str| {
        browser.page(
            "Runtime.evaluate",
            json!({ "expression": format!(
                "(() => {{ const row = [...document.querySelectorAll('#panel label')].find((label) => label.textContent.startsWith('{key}'));
                   const field = row.querySelector('input[type=number]');
                   field.value = '{value}';
                   field.dispatchEvent(new Event('change'));
                   return location.search; }})()"
            ) }),
        );
    };
    browser.page(
        "Input.dispatchKeyEvent",
        json!({ "type": "keyDown", "key": "p", "text": "p", "code": "KeyP", "windowsVirtualKeyCode": 80 }),
    );
    let shown = browser.wait_for(&url, "!document.getElementById('panel').hidden", |_| true);
    assert_eq!(shown, "true", "P opens the panel");
    set(&mut browser, "DEPTH", "5");
    let moved = format!("{}?DEPTH=5&ANTIALIASING_ENABLED=false&present=copy", page_url());
    let status = browser.wait_for(&moved, "document.getElementById('status').textContent", |text| {
        text.contains("DEPTH=5") && !text.contains("building")
    });
    assert!(status.contains("DEPTH=5"), "{status}");
    let slider = browser.wait_for(
        &moved,
        "[...document.querySelectorAll('#panel label')].find((label) => label.textContent.startsWith('DEPTH')).querySelector('input[type=range]').value",
        |_| true,
    );
    assert_eq!(slider, "5", "the slider follows the typed number");
    set(&mut browser, "START_FOV", "175");
    let refusal =
        browser.wait_for(&moved, "document.querySelector('#panel .error').textContent", |text| !text.is_empty());
    assert!(refusal.contains("START_FOV = 175.0") && refusal.contains("swing"), "{refusal}");
    let title = browser.wait_for(&moved, "document.title", |_| true);
    assert!(!title.starts_with("error"), "a refused change leaves the page drawing: {title}");
}

/// One input the page's mouse (`web/mouse.js`) and the window's
/// (`src/window/mouse.rs`) both take.
#[derive(Debug, Clone, Copy)]
enum MouseInput {
    Move([f32; 2]),
    Press,
    Release,
    FrameDrawn,
}

/// A fixed pseudo-random run of inputs: drags, hovering, clicks without
/// moves, presses before any move, frames in between. Positions are whole
/// or half pixels, exact in f32 and in JavaScript's doubles alike.
fn mouse_inputs(count: usize, seed: u64) -> Vec<MouseInput> {
    let mut state = seed;
    let mut next = move || {
        // A 64-bit linear congruential step (Knuth's MMIX constants).
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (state >> 33) as u32
    };
    let mut inputs = vec![MouseInput::Press];
    for _ in 0..count {
        inputs.push(match next() % 6 {
            0 | 1 => MouseInput::Move([(next() % 2000) as f32 / 2.0, (next() % 1200) as f32 / 2.0]),
            2 => MouseInput::Press,
            3 => MouseInput::Release,
            _ => MouseInput::FrameDrawn,
        });
    }
    inputs
}

#[test]
fn the_pages_mouse_gives_the_windows_imouse_on_the_same_inputs() {
    let _one_browser = BROWSER_LOCK.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    let mut browser = browser_on_a_stopped_page();
    for (mode, seed) in [(spheres::config::MouseMode::Continue, 7), (spheres::config::MouseMode::Original, 11)] {
        let inputs = mouse_inputs(300, seed);
        // The window's mouse: a press takes the position of the last move,
        // as winit reports the cursor before the button.
        let mut window = spheres::window::ShadertoyMouse::new(mode);
        let expected: Vec<[f32; 4]> = inputs
            .iter()
            .map(|input| {
                match *input {
                    MouseInput::Move(position) => window.cursor_moved(position),
                    MouseInput::Press => window.button_pressed(),
                    MouseInput::Release => window.button_released(),
                    MouseInput::FrameDrawn => window.frame_drawn(),
                }
                window.uniform()
            })
            .collect();
        // The page's: a pointer press carries its position, the last move's
        // here; before any move there is no pointer over the canvas to press.
        let events: Vec<Value> = inputs
            .iter()
            .map(|input| match input {
                MouseInput::Move(position) => json!(["move", position]),
                MouseInput::Press => json!(["press"]),
                MouseInput::Release => json!(["release"]),
                MouseInput::FrameDrawn => json!(["frame"]),
            })
            .collect();
        let script = format!(
            "import('./mouse.js').then(({{ ShadertoyMouse }}) => {{
                const mouse = new ShadertoyMouse('{}', [0, 0, 0, 0]);
                let cursor = null;
                return JSON.stringify({}.map(([kind, position]) => {{
                    if (kind === 'move') {{ cursor = position; mouse.move(position); }}
                    if (kind === 'press' && cursor) {{ mouse.press(cursor); }}
                    if (kind === 'release') {{ mouse.release(); }}
                    if (kind === 'frame') {{ mouse.frameDrawn(); }}
                    return mouse.uniform();
                }}));
            }})",
            mode.name(),
            Value::from(events)
        );
        let text = browser.evaluate_to_string(&script);
        let page: Vec<[f64; 4]> = serde_json::from_str(&text).expect("iMouse values");
        assert_eq!(page.len(), expected.len());
        for (index, (page, window)) in page.iter().zip(&expected).enumerate() {
            let window = window.map(f64::from);
            assert_eq!(*page, window, "{mode:?}, after input {index} ({:?})", inputs[index]);
        }
    }
}
