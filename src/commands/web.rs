//! `spheres serve` and `spheres export-web`: the browser page served on
//! localhost, or written as a static site, with what they print.

use std::io::Write as _;
use std::path::Path;

use super::print_text;
use crate::web::{self, SiteSource};

/// Serves the page from `source` on 127.0.0.1:`port` until stopped.
pub fn serve(source: SiteSource, port: u16) -> anyhow::Result<()> {
    let from = match source {
        SiteSource::Checkout(_) => format!("{} (re-read on every request)", source.describe()),
        SiteSource::Embedded => source.describe(),
    };
    let server = web::PageServer::bind(source, port)?;
    // The first line is the address, for people and for scripts. A reader
    // that stops reading must not stop the server, so write errors are ignored.
    let mut out = std::io::stdout();
    let _ = writeln!(out, "serving {}", server.url());
    let _ = writeln!(
        out,
        "from {from}; Ctrl+C stops it. Options go in the URL, for example ?DEPTH=5&ANTIALIASING_ENABLED=false"
    );
    server.run();
    Ok(())
}

/// Writes the site from `source` into `dir` and says what it wrote and how
/// to host it.
pub fn export(dir: &Path, source: &SiteSource) -> anyhow::Result<()> {
    let files = web::export(dir, source)?;
    let mut text = format!("wrote the page from {} into {}:\n", source.describe(), dir.display());
    for file in &files {
        text.push_str(&format!("  {:<16} {:>7} bytes\n", file.name, file.bytes.len()));
    }
    let total: usize = files.iter().map(|file| file.bytes.len()).sum();
    text.push_str(&format!(
        "  {:<16} {:>7} bytes\n\
         Any file server hosts it, for example: python3 -m http.server -d {} 8000\n\
         then open http://127.0.0.1:8000/ (WebGPU needs http://127.0.0.1, http://localhost or https).\n",
        "in all",
        total,
        shell_word(&dir.display().to_string())
    ));
    print_text(&text)
}

/// `text` as one word of a POSIX shell command: as it is where it is plain,
/// else in single quotes, so that a printed command can be pasted.
fn shell_word(text: &str) -> String {
    let plain = !text.is_empty() && text.chars().all(|c| c.is_ascii_alphanumeric() || "/._-+:,@%".contains(c));
    if plain {
        text.to_string()
    } else {
        format!("'{}'", text.replace('\'', "'\\''"))
    }
}
