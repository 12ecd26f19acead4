//! The browser page as a static site: its files ([`site`]), the GPU
//! interface its `site.json` carries ([`gpu_interface`]), what its URL
//! means ([`query`], which the page's own checker is tested against), and
//! `spheres serve` ([`serve`]), which answers with the same files that
//! `spheres export-web` writes.
//!
//! May import `config` and `render` (the shader, its interface and the
//! live block).

pub mod decisions;
pub mod gpu_interface;
pub mod query;
pub mod serve;
pub mod site;

pub use query::{page_state_of, parse_query, PageError, PageSettings};
pub use serve::{PageServer, ServeError};
pub use site::{export, site_file, site_file_names, site_files, SiteError, SiteFile, SiteSource};
