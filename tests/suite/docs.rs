//! The README and docs/ against the code: the table of config keys is the
//! one the option table makes, and every relative link points at a file
//! (and a heading, where it names one) that exists.

use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The Markdown files a reader reaches from the README.
fn pages() -> Vec<PathBuf> {
    let mut pages = vec![root().join("README.md")];
    let mut docs: Vec<PathBuf> = std::fs::read_dir(root().join("docs"))
        .expect("docs/ exists")
        .map(|entry| entry.expect("a directory entry").path())
        .filter(|path| path.extension().is_some_and(|extension| extension == "md"))
        .collect();
    docs.sort();
    pages.extend(docs);
    pages
}

#[test]
fn the_readme_lists_the_keys_of_the_option_table() {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let begin = readme.find("<!-- config-keys:begin").expect("the README marks its table of keys");
    let table_start = readme[begin..].find('\n').unwrap() + begin + 1;
    let end = readme.find("<!-- config-keys:end -->").expect("the table's end is marked");
    assert_eq!(
        &readme[table_start..end],
        spheres::config::markdown_table(),
        "the README's table of keys is stale: paste the output of `spheres example-config --markdown`"
    );
}

/// GitHub's anchor for a heading: lower case, spaces to hyphens, only
/// letters, digits, hyphens and underscores kept.
fn anchor(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
            _ => None,
        })
        .collect()
}

fn anchors(text: &str) -> Vec<String> {
    let mut in_code = false;
    let mut found = Vec::new();
    for line in text.lines() {
        if line.starts_with("```") {
            in_code = !in_code;
        } else if !in_code && line.starts_with('#') {
            found.push(anchor(line.trim_start_matches('#')));
        }
    }
    found
}

/// The targets of `[text](target)` links that are not web addresses.
fn relative_links(text: &str) -> Vec<String> {
    let mut links = Vec::new();
    let mut rest = text;
    while let Some(start) = rest.find("](") {
        rest = &rest[start + 2..];
        let Some(end) = rest.find(')') else { break };
        let target = &rest[..end];
        if !target.starts_with("http://") && !target.starts_with("https://") && !target.contains(' ') {
            links.push(target.to_string());
        }
        rest = &rest[end..];
    }
    links
}

#[test]
fn every_link_of_the_readme_and_the_docs_resolves() {
    let mut checked = 0;
    for page in pages() {
        let text = std::fs::read_to_string(&page).unwrap();
        let folder = page.parent().unwrap();
        for link in relative_links(&text) {
            let (file, heading) = link.split_once('#').unwrap_or((&link, ""));
            let target = if file.is_empty() { page.clone() } else { folder.join(file) };
            assert!(target.exists(), "{}: the link {link} points at nothing", page.display());
            if !heading.is_empty() {
                let target_text = std::fs::read_to_string(&target).unwrap();
                assert!(
                    anchors(&target_text).iter().any(|found| found == heading),
                    "{}: {link} names a heading that {} does not have",
                    page.display(),
                    target.display()
                );
            }
            checked += 1;
        }
    }
    assert!(checked >= 10, "only {checked} links found: is the link parser broken?");
}

#[test]
fn the_anchor_rule_is_githubs() {
    assert_eq!(anchor(" On a real GPU"), "on-a-real-gpu");
    assert_eq!(anchor(" Against the original GLSL"), "against-the-original-glsl");
    assert_eq!(anchor(" How fast, how exact"), "how-fast-how-exact");
}

#[test]
fn the_browser_pages_size_in_the_docs_is_the_exported_sites() {
    let text = std::fs::read_to_string(root().join("docs/browser.md")).unwrap();
    let (before, _) = text.split_once(" bytes in all").expect("docs/browser.md gives the site's size");
    let written: u64 = before.rsplit('\n').next().unwrap().replace(' ', "").parse().expect("a number of bytes");
    let site = spheres::web::site_files(&spheres::web::SiteSource::Embedded).unwrap();
    let actual: u64 = site.iter().map(|file| file.bytes.len() as u64).sum();
    // Within 5 %: the page may change by a few lines without a docs edit.
    let off = (written as f64 / actual as f64 - 1.0).abs();
    assert!(off < 0.05, "docs/browser.md says {written} bytes, spheres export-web writes {actual}: update it");
}
