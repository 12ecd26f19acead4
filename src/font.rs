//! The one font the program draws text with, DejaVu Sans from Debian's
//! fonts-dejavu-core (which `scripts/demo.sh` installs): read from the
//! system, so no font is linked in. The sweep's chart and the window's
//! panel use it.

/// Where DejaVu Sans is looked for.
pub const FONT_PATHS: [&str; 2] =
    ["/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf", "/usr/share/fonts/TTF/DejaVuSans.ttf"];

/// No font file where it was looked for.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("no font at {}: sudo apt-get install fonts-dejavu-core", FONT_PATHS.join(" or "))]
pub struct NoFont;

/// The bytes of DejaVu Sans.
pub fn dejavu_sans() -> Result<Vec<u8>, NoFont> {
    FONT_PATHS.iter().find_map(|path| std::fs::read(path).ok()).ok_or(NoFont)
}
