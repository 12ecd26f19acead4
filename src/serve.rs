//! `spheres serve`: the browser page over HTTP on localhost.
//!
//! The page (`web/`) runs the very WGSL the native app is built from (the
//! parts in `shaders/raytracer/`, read from disk and concatenated on every
//! request of `/shaders/raytracer.wgsl`, so that an edit shows on reload).
//! What the page must agree on with the native app is not restated in
//! JavaScript: the page sends its URL's query to
//! `/settings`, and this server answers with the pipeline constants and the
//! live uniforms that `config` makes of it and the GPU interface
//! (`render::interface`: the uniform block's layout, the formats, the
//! passes and their bindings), or with the same error message `--set`
//! would give.
//!
//! The files come from a checkout when there is one (`--root`, or the
//! repository the binary was built from while it exists), so that an edit
//! shows on reload, and else from copies embedded in the binary, so that an
//! installed `spheres serve` works anywhere. From a checkout only `web/` and
//! `shaders/` are served (and the assembled shader), only files directly
//! inside them; and only to 127.0.0.1.

//!
//! May import `config` and `render` (for the shader's path).

use std::path::{Path, PathBuf};

use crate::config::{self, ConfigBuilder, ConfigError, FrameValueError, Options, TracePass};
use crate::render::interface::page_interface;
use crate::render::shader::{assemble, raytracer_wgsl, RAYTRACER_PARTS, RAYTRACER_PATH};
use crate::render::{LiveUniforms, TracerKind, OFFSCREEN_FORMAT};

/// The folders the page may load files from, relative to the root.
const SERVED_FOLDERS: [&str; 2] = ["web", "shaders"];

/// Where the page lives, relative to the root.
pub const PAGE_PATH: &str = "/web/index.html";

/// The query keys that are not config keys.
const TIME_KEY: &str = "time";
const MOUSE_KEY: &str = "mouse";
const PRESENT_KEY: &str = "present";

/// Why the server cannot start.
#[derive(Debug, thiserror::Error)]
pub enum ServeError {
    #[error("{0} holds no web/index.html and shaders/raytracer/: run `spheres serve` from the repository, or name it with --root")]
    NoPage(String),
    #[error("cannot listen on 127.0.0.1:{port}: {message}; pick another --port (0 takes a free one)")]
    Listen { port: u16, message: String },
}

/// What is wrong with the page's URL.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PageError {
    #[error("time: {0}")]
    Time(FrameValueError),
    #[error("mouse: {0}")]
    Mouse(FrameValueError),
    #[error("present: `{0}` is not a way to show frames: write canvas (the default) or copy")]
    Present(String),
    /// A config key's value, refused as `--set` refuses it.
    #[error(transparent)]
    Config(#[from] ConfigError),
    #[error("URL parameter PASS: the page always draws the fragment pass; leave PASS out (or write auto or fragment)")]
    ComputePass,
}

/// Where the page's files come from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum PageFiles {
    /// A checkout's `web/` and `shaders/`, read on every request.
    Checkout(PathBuf),
    /// The copies built into the binary ([`EMBEDDED_PAGE`] and the
    /// built-in shader).
    Embedded,
}

impl PageFiles {
    /// Where they come from, in words.
    pub fn describe(&self) -> String {
        match self {
            PageFiles::Checkout(root) => root.display().to_string(),
            PageFiles::Embedded => "the copies built into this binary".to_string(),
        }
    }
}

/// The page's files in `web/`, embedded at build time (a test keeps them
/// the files on disk).
pub const EMBEDDED_PAGE: [(&str, &str); 3] = [
    ("index.html", include_str!("../web/index.html")),
    ("spheres.js", include_str!("../web/spheres.js")),
    ("mouse.js", include_str!("../web/mouse.js")),
];

/// A bound server; [`PageServer::run`] answers requests until the process ends.
pub struct PageServer {
    server: tiny_http::Server,
    files: PageFiles,
    port: u16,
}

impl PageServer {
    /// Binds 127.0.0.1:`port` (0 picks a free port) and serves `files`; a
    /// checkout must hold `web/index.html` and `shaders/raytracer/`.
    pub fn bind(files: PageFiles, port: u16) -> Result<Self, ServeError> {
        if let PageFiles::Checkout(root) = &files {
            if !root.join("web/index.html").is_file() || !root.join(RAYTRACER_PATH).is_dir() {
                return Err(ServeError::NoPage(root.display().to_string()));
            }
        }
        let server = tiny_http::Server::http(("127.0.0.1", port))
            .map_err(|error| ServeError::Listen { port, message: error.to_string() })?;
        let port = server.server_addr().to_ip().map(|address| address.port()).unwrap_or(port);
        Ok(Self { server, files, port })
    }

    pub fn port(&self) -> u16 {
        self.port
    }

    /// The page's address.
    pub fn url(&self) -> String {
        format!("http://127.0.0.1:{}{PAGE_PATH}", self.port)
    }

    /// Answers requests, one at a time, until the process ends.
    pub fn run(self) {
        for request in self.server.incoming_requests() {
            let response = respond(&self.files, request.method(), request.url());
            // A client that went away is no concern of the server's.
            let _ = request.respond(response);
        }
    }
}

/// What `spheres serve` serves without `--root`: the repository this binary
/// was built from while it still exists, else the embedded copies.
pub fn default_files() -> PageFiles {
    let built_from = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    if built_from.join("web/index.html").is_file() && built_from.join(RAYTRACER_PATH).is_dir() {
        PageFiles::Checkout(built_from)
    } else {
        PageFiles::Embedded
    }
}

type Response = tiny_http::Response<std::io::Cursor<Vec<u8>>>;

fn respond(files: &PageFiles, method: &tiny_http::Method, url: &str) -> Response {
    if *method != tiny_http::Method::Get {
        return text(405, "only GET is served");
    }
    let (path, query) = url.split_once('?').unwrap_or((url, ""));
    match path {
        "/" => redirect(&format!("{PAGE_PATH}{}{query}", if query.is_empty() { "" } else { "?" })),
        "/settings" => settings_response(query),
        _ => file_response(files, path),
    }
}

/// The page's shader: the raytracer's parts read from `root` (so that an
/// edit shows on reload), concatenated in the table's order.
const ASSEMBLED_SHADER_PATH: &str = "/shaders/raytracer.wgsl";

fn assembled_shader_response(root: &Path) -> Response {
    let mut parts = Vec::new();
    for part in RAYTRACER_PARTS {
        match std::fs::read_to_string(root.join(part.path())) {
            Ok(code) => parts.push(code),
            Err(error) => return text(404, &format!("{}: {error}", part.path())),
        }
    }
    with_type(
        tiny_http::Response::from_data(assemble(parts.iter().map(String::as_str)).into_bytes()),
        content_type("x.wgsl"),
    )
}

/// `/web/NAME` or `/shaders/NAME`, NAME without any path separator.
fn file_response(files: &PageFiles, path: &str) -> Response {
    let root = match files {
        PageFiles::Checkout(root) => root,
        PageFiles::Embedded => return embedded_response(path),
    };
    if path == ASSEMBLED_SHADER_PATH {
        return assembled_shader_response(root);
    }
    let Some((folder, name)) = path.trim_start_matches('/').split_once('/') else {
        return text(404, "not found");
    };
    let plain_name = !name.is_empty()
        && !name.starts_with('.')
        && name.chars().all(|c| c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-'));
    if !SERVED_FOLDERS.contains(&folder) || !plain_name {
        return text(404, "not found");
    }
    match std::fs::read(root.join(folder).join(name)) {
        Ok(bytes) => with_type(tiny_http::Response::from_data(bytes), content_type(name)),
        Err(_) => text(404, &format!("{folder}/{name} not found")),
    }
}

/// The embedded page's file at `path`, or the built-in shader assembled.
fn embedded_response(path: &str) -> Response {
    if path == ASSEMBLED_SHADER_PATH {
        return with_type(tiny_http::Response::from_data(raytracer_wgsl().as_bytes().to_vec()), content_type(path));
    }
    let found = path.strip_prefix("/web/").and_then(|name| EMBEDDED_PAGE.iter().find(|(file, _)| *file == name));
    match found {
        Some((name, text)) => with_type(tiny_http::Response::from_data(text.as_bytes().to_vec()), content_type(name)),
        None => text(404, "not found"),
    }
}

fn content_type(name: &str) -> &'static str {
    match name.rsplit_once('.').map(|(_, extension)| extension) {
        Some("html") => "text/html; charset=utf-8",
        Some("js") => "text/javascript; charset=utf-8",
        Some("css") => "text/css; charset=utf-8",
        Some("png") => "image/png",
        _ => "text/plain; charset=utf-8",
    }
}

/// What the page's URL asks for, checked as the command line checks it.
#[derive(Debug, Clone, PartialEq)]
pub struct PageSettings {
    pub options: Options,
    /// `time=T`: draw this one frame and stop.
    pub time: Option<f64>,
    /// `mouse=X,Y` or `mouse=X,Y,Z,W`.
    pub mouse: Option<[f32; 4]>,
    /// `present=copy`: show animated frames by reading each back into a 2D
    /// canvas, for browsers whose WebGPU canvas stays black (headless ones).
    pub present_by_copy: bool,
}

/// Parses a URL query such as `time=1&mouse=250,0&DEPTH=5`. Every other key
/// is a config key, with `--set`'s spelling, ranges and messages.
pub fn parse_query(query: &str) -> Result<PageSettings, PageError> {
    let mut builder = ConfigBuilder::new();
    let mut settings = PageSettings { options: Options::default(), time: None, mouse: None, present_by_copy: false };
    for (key, value) in form_urlencoded::parse(query.as_bytes()) {
        match key.as_ref() {
            TIME_KEY => settings.time = Some(config::parse_time(&value).map_err(PageError::Time)?),
            MOUSE_KEY => settings.mouse = Some(config::parse_mouse(&value).map_err(PageError::Mouse)?),
            PRESENT_KEY => {
                settings.present_by_copy = match value.as_ref() {
                    "canvas" => false,
                    "copy" => true,
                    other => return Err(PageError::Present(other.to_string())),
                }
            }
            _ => builder.apply_url_parameter(&key, &value)?,
        }
    }
    settings.options = builder.finish()?;
    if settings.options.pass == TracePass::Compute {
        return Err(PageError::ComputePass);
    }
    Ok(settings)
}

/// The JSON the page reads: the pipeline constants, the live options, the
/// GPU interface of the tracer the options choose, the still frame's time
/// and mouse, and the options for display; or `{"error": …}` with 400.
fn settings_response(query: &str) -> Response {
    match parse_query(query) {
        Ok(settings) => {
            // The page draws the fragment passes into an 8-bit canvas.
            let adaptive = TracerKind::choose(&settings.options, OFFSCREEN_FORMAT).is_adaptive();
            let constants: serde_json::Map<String, serde_json::Value> = settings
                .options
                .pipeline_constants()
                .into_iter()
                .map(|(name, value)| (name.to_string(), serde_json::Value::from(value)))
                .collect();
            let live = LiveUniforms::of(&settings.options);
            let described: Vec<String> =
                settings.options.key_values().iter().map(|(key, value)| format!("{key}={value}")).collect();
            let body = serde_json::json!({
                "constants": constants,
                "time": settings.time,
                "mouse": settings.mouse,
                "mouseMode": settings.options.mouse_mode.name(),
                "live": bytemuck::cast_slice::<LiveUniforms, f32>(std::slice::from_ref(&live)),
                "interface": page_interface(adaptive),
                "present": if settings.present_by_copy { "copy" } else { "canvas" },
                "options": described.join(" "),
            });
            with_type(tiny_http::Response::from_data(body.to_string().into_bytes()), "application/json")
        }
        Err(error) => with_type(
            tiny_http::Response::from_data(serde_json::json!({ "error": error.to_string() }).to_string().into_bytes())
                .with_status_code(400),
            "application/json",
        ),
    }
}

fn text(status: u16, message: &str) -> Response {
    with_type(tiny_http::Response::from_data(message.as_bytes().to_vec()).with_status_code(status), "text/plain")
}

fn redirect(location: &str) -> Response {
    let mut response = text(302, "");
    response.add_header(tiny_http::Header::from_bytes("Location", location).expect("an ASCII header"));
    response
}

fn with_type(response: Response, content_type: &str) -> Response {
    // No caching: the page and the shader are edited and reloaded.
    response
        .with_header(tiny_http::Header::from_bytes("Content-Type", content_type).expect("an ASCII header"))
        .with_header(tiny_http::Header::from_bytes("Cache-Control", "no-store").expect("an ASCII header"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_query_becomes_options_time_and_mouse() {
        let settings = parse_query("time=7.3&mouse=250,0&ANTIALIASING_ENABLED=false&DEPTH=5").unwrap();
        assert_eq!(settings.time, Some(7.3));
        assert_eq!(settings.mouse, Some([250.0, 0.0, 0.0, 0.0]));
        assert!(!settings.options.antialiasing_enabled);
        assert_eq!(settings.options.depth, 5);
        assert_eq!(
            parse_query("INTERSECTION=textbook").unwrap().options.intersection,
            crate::config::Intersection::Textbook
        );
        assert_eq!(
            parse_query("").unwrap(),
            PageSettings { options: Options::default(), time: None, mouse: None, present_by_copy: false }
        );
        assert!(parse_query("present=copy").unwrap().present_by_copy);
    }

    #[test]
    fn a_bad_query_is_refused_with_the_command_lines_message() {
        let message = |query: &str| parse_query(query).unwrap_err().to_string();
        let depth = message("DEPTH=99");
        assert!(depth.starts_with("URL parameter DEPTH=99") && depth.contains("16"), "{depth}");
        let typo = message("DEPHT=3");
        assert!(typo.contains("DEPTH"), "suggests the right key: {typo}");
        assert!(message("time=soon").starts_with("time:"));
        assert!(message("mouse=1").starts_with("mouse:"));
        assert!(message("present=screen").starts_with("present:"));
        assert!(message("PASS=compute").starts_with("URL parameter PASS"));
        assert!(parse_query("PASS=fragment").is_ok());
    }

    #[test]
    fn the_embedded_page_is_the_files_on_disk() {
        let web = Path::new(env!("CARGO_MANIFEST_DIR")).join("web");
        let mut on_disk: Vec<String> =
            std::fs::read_dir(&web).unwrap().map(|entry| entry.unwrap().file_name().to_string_lossy().into()).collect();
        on_disk.sort();
        let mut embedded: Vec<String> = EMBEDDED_PAGE.iter().map(|(name, _)| name.to_string()).collect();
        embedded.sort();
        assert_eq!(on_disk, embedded, "every file of web/ is embedded");
        for (name, text) in EMBEDDED_PAGE {
            assert_eq!(std::fs::read_to_string(web.join(name)).unwrap(), text, "{name}");
        }
        // Away from a checkout the embedded copies answer the same paths.
        let get = |path: &str| respond(&PageFiles::Embedded, &tiny_http::Method::Get, path).status_code().0;
        for served in ["/web/index.html", "/web/spheres.js", "/web/mouse.js", "/shaders/raytracer.wgsl"] {
            assert_eq!(get(served), 200, "{served}");
        }
        assert_eq!(get("/web/../Cargo.toml"), 404);
        assert_eq!(get("/settings?DEPTH=2"), 200);
    }

    #[test]
    fn only_plain_files_in_the_two_folders_are_served() {
        let root = PageFiles::Checkout(PathBuf::from(env!("CARGO_MANIFEST_DIR")));
        let get = |path: &str| respond(&root, &tiny_http::Method::Get, path).status_code().0;
        assert_eq!(get("/web/index.html"), 200);
        assert_eq!(get("/shaders/raytracer.wgsl"), 200);
        assert_eq!(get("/"), 302);
        for refused in ["/src/main.rs", "/web/../Cargo.toml", "/shaders/..%2FCargo.toml", "/web/.hidden", "/web/"] {
            assert_eq!(get(refused), 404, "{refused}");
        }
        assert_eq!(respond(&root, &tiny_http::Method::Post, "/web/index.html").status_code().0, 405);
        assert_eq!(get("/settings?DEPTH=0"), 400);
        assert_eq!(get("/settings?DEPTH=2"), 200);
    }
}
