//! `spheres serve`: the site of [`super::site`] over HTTP on 127.0.0.1,
//! file for file what `spheres export-web` writes, so that what works here
//! works on any static host. `/` is the page; `/web/index.html`, where the
//! page used to live, sends the browser there.

use super::site::{site_file, SiteSource};

/// Why the server cannot start.
#[derive(Debug, thiserror::Error)]
pub enum ServeError {
    #[error("cannot listen on 127.0.0.1:{port}: {message}; pick another --port (0 takes a free one)")]
    Listen { port: u16, message: String },
}

/// A bound server; [`PageServer::run`] answers requests until the process ends.
pub struct PageServer {
    server: tiny_http::Server,
    source: SiteSource,
    port: u16,
}

impl PageServer {
    /// Binds 127.0.0.1:`port` (0 picks a free port) and serves the site
    /// made from `source`.
    pub fn bind(source: SiteSource, port: u16) -> Result<Self, ServeError> {
        let server = tiny_http::Server::http(("127.0.0.1", port))
            .map_err(|error| ServeError::Listen { port, message: error.to_string() })?;
        let port = server.server_addr().to_ip().map(|address| address.port()).unwrap_or(port);
        Ok(Self { server, source, port })
    }

    pub fn port(&self) -> u16 {
        self.port
    }

    /// The page's address.
    pub fn url(&self) -> String {
        format!("http://127.0.0.1:{}/", self.port)
    }

    /// Answers requests, one at a time, until the process ends.
    pub fn run(self) {
        for request in self.server.incoming_requests() {
            let response = respond(&self.source, request.method(), request.url());
            // A client that went away is no concern of the server's.
            let _ = request.respond(response);
        }
    }
}

type Response = tiny_http::Response<std::io::Cursor<Vec<u8>>>;

fn respond(source: &SiteSource, method: &tiny_http::Method, url: &str) -> Response {
    if *method != tiny_http::Method::Get {
        return text(405, "only GET is served");
    }
    let (path, query) = url.split_once('?').map_or((url, None), |(path, query)| (path, Some(query)));
    let name = match path {
        "/" => "index.html",
        "/web/index.html" => {
            return redirect(&format!("/{}", query.map(|query| format!("?{query}")).unwrap_or_default()))
        }
        other => other.trim_start_matches('/'),
    };
    match site_file(source, name) {
        Ok(Some(file)) => with_type(tiny_http::Response::from_data(file.bytes), content_type(file.name)),
        Ok(None) => text(404, "not found"),
        Err(error) => text(500, &error.to_string()),
    }
}

fn content_type(name: &str) -> &'static str {
    match name.rsplit_once('.').map(|(_, extension)| extension) {
        Some("html") => "text/html; charset=utf-8",
        Some("js") => "text/javascript; charset=utf-8",
        Some("json") => "application/json",
        _ => "text/plain; charset=utf-8",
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
    // No caching: with --root the page and the shader are edited and reloaded.
    response
        .with_header(tiny_http::Header::from_bytes("Content-Type", content_type).expect("an ASCII header"))
        .with_header(tiny_http::Header::from_bytes("Cache-Control", "no-store").expect("an ASCII header"))
}

#[cfg(test)]
mod tests {
    use super::super::site::{site_files, SiteSource};
    use super::*;

    fn body(response: Response) -> Vec<u8> {
        let mut bytes = Vec::new();
        std::io::Read::read_to_end(&mut response.into_reader(), &mut bytes).unwrap();
        bytes
    }

    #[test]
    fn the_server_answers_with_the_exported_files_and_nothing_else() {
        let source = SiteSource::Embedded;
        let get = |path: &str| respond(&source, &tiny_http::Method::Get, path);
        for file in site_files(&source).unwrap() {
            let response = get(&format!("/{}", file.name));
            assert_eq!(response.status_code().0, 200, "{}", file.name);
            assert_eq!(body(response), file.bytes, "{} is the exported file", file.name);
        }
        assert_eq!(body(get("/?DEPTH=2")), body(get("/index.html")));
        for refused in
            ["/src/main.rs", "/../Cargo.toml", "/web/spheres.js", "/shaders/raytracer.wgsl", "/.hidden", "/settings"]
        {
            assert_eq!(get(refused).status_code().0, 404, "{refused}");
        }
        assert_eq!(get("/web/index.html?DEPTH=2").status_code().0, 302);
        assert_eq!(respond(&source, &tiny_http::Method::Post, "/index.html").status_code().0, 405);
    }
}
