//! The user documentation holds together: every relative link and image in
//! README.md and docs/*.md names a file of the repository (and, with a
//! `#fragment`, a heading of that Markdown file), and the README stays short
//! enough to be read as an introduction, the manual being in docs/.

use pulldown_cmark::{Event, Parser, Tag, TagEnd};
use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};

/// The README's size limit, in bytes.
const README_MAX_BYTES: u64 = 16 * 1024;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// README.md and every Markdown file directly in docs/.
fn documents() -> Vec<PathBuf> {
    let mut files = vec![root().join("README.md")];
    let docs = std::fs::read_dir(root().join("docs")).expect("docs/ is readable");
    let mut markdown: Vec<PathBuf> = docs
        .map(|entry| entry.expect("docs/ lists").path())
        .filter(|path| path.extension().is_some_and(|e| e == "md"))
        .collect();
    markdown.sort();
    files.extend(markdown);
    files
}

/// The targets of a document's links and images, outside code (the parser
/// knows what is code), as written.
fn link_targets(markdown: &str) -> Vec<String> {
    Parser::new(markdown)
        .filter_map(|event| match event {
            Event::Start(Tag::Link { dest_url, .. } | Tag::Image { dest_url, .. }) => {
                Some(dest_url.to_string())
            }
            _ => None,
        })
        .collect()
}

/// The anchors GitHub gives a document's headings: the text in lower case,
/// spaces as `-`, every character but letters, digits, `-` and `_` dropped,
/// and `-1`, `-2` ... after repeats.
fn anchors(markdown: &str) -> HashSet<String> {
    let mut seen: HashMap<String, usize> = HashMap::new();
    let mut anchors = HashSet::new();
    let mut heading: Option<String> = None;
    for event in Parser::new(markdown) {
        match event {
            Event::Start(Tag::Heading { .. }) => heading = Some(String::new()),
            Event::Text(text) | Event::Code(text) => {
                if let Some(heading) = heading.as_mut() {
                    heading.push_str(&text);
                }
            }
            Event::End(TagEnd::Heading(_)) => {
                let text = heading.take().unwrap_or_default();
                let slug: String = text
                    .to_lowercase()
                    .chars()
                    .filter_map(|c| match c {
                        ' ' => Some('-'),
                        c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
                        _ => None,
                    })
                    .collect();
                let count = seen.entry(slug.clone()).or_insert(0);
                anchors.insert(match *count {
                    0 => slug,
                    n => format!("{slug}-{n}"),
                });
                *count += 1;
            }
            _ => {}
        }
    }
    anchors
}

/// Why `target`, linked from `document`, does not resolve, or None if it does.
fn broken(document: &Path, target: &str) -> Option<String> {
    let is_url = target
        .split_once(':')
        .is_some_and(|(scheme, _)| scheme.chars().all(|c| c.is_ascii_alphanumeric()));
    if is_url {
        return None;
    }
    let (path, fragment) = match target.split_once('#') {
        Some((path, fragment)) => (path, Some(fragment)),
        None => (target, None),
    };
    let file = if path.is_empty() {
        document.to_path_buf()
    } else {
        document.parent().unwrap().join(path)
    };
    if !file.exists() {
        return Some(format!("{} does not exist", file.display()));
    }
    let canonical = file.canonicalize().unwrap();
    if !canonical.starts_with(root().canonicalize().unwrap()) {
        return Some(format!("{} is outside the repository", file.display()));
    }
    let fragment = fragment.filter(|_| file.extension().is_some_and(|e| e == "md"))?;
    let markdown = std::fs::read_to_string(&file).unwrap();
    (!anchors(&markdown).contains(fragment)).then(|| {
        format!(
            "{} has no heading with the anchor #{fragment}",
            file.display()
        )
    })
}

#[test]
fn every_relative_link_in_the_docs_resolves() {
    let mut problems = Vec::new();
    let mut checked = 0;
    for document in documents() {
        let markdown = std::fs::read_to_string(&document).unwrap();
        for target in link_targets(&markdown) {
            checked += 1;
            if let Some(why) = broken(&document, &target) {
                let name = document.strip_prefix(root()).unwrap().display();
                problems.push(format!("{name}: ({target}): {why}"));
            }
        }
    }
    assert!(
        checked > 20,
        "only {checked} links found: is the parser reading the files?"
    );
    assert!(
        problems.is_empty(),
        "broken links:\n{}",
        problems.join("\n")
    );
}

#[test]
fn the_readme_is_at_most_16_kib() {
    let size = std::fs::metadata(root().join("README.md")).unwrap().len();
    assert!(
        size <= README_MAX_BYTES,
        "README.md is {size} bytes, over {README_MAX_BYTES}: move the detail to docs/"
    );
}

#[test]
fn the_checker_finds_broken_links_and_anchors() {
    let document = root().join("README.md");
    assert_eq!(broken(&document, "docs/models.md"), None);
    assert_eq!(broken(&document, "docs/models.md#the-models"), None);
    assert_eq!(broken(&document, "https://example.com/x.md"), None);
    assert!(broken(&document, "docs/objects.md").is_some());
    assert!(broken(&document, "docs/models.md#no-such-heading").is_some());
    assert!(broken(&document, "..").is_some_and(|why| why.contains("outside")));
}

#[test]
fn anchors_follow_githubs_rules() {
    let markdown = "# Speed\n## Cost growth: `hilight bench --size/--samples`\n## Speed\n\
                    ```sh\n# not a heading\n```\n### Against the peers: `scripts/peers.sh`\n";
    let found = anchors(markdown);
    let expected = [
        "speed",
        "speed-1",
        "cost-growth-hilight-bench---size--samples",
        "against-the-peers-scriptspeerssh",
    ];
    assert_eq!(found, expected.iter().map(|s| s.to_string()).collect());
    // Code is not scanned for links.
    assert_eq!(
        link_targets("`[a](b.md)`\n\n```\n[c](d.md)\n```\n[e](f.md) ![g](h.png)"),
        ["f.md", "h.png"]
    );
}
