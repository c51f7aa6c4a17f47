//! The library's modules depend on one another in one direction only, the
//! order the data flows (docs/architecture.md):
//!
//! ```text
//! math, input, words  <-  brdf  <-  scene  <-  plan  <-  trace  <-  film  <-  output
//!   <-  compare  <-  error  <-  sequence  <-  tools (inspect, tradeoff, bench, verify, serve)
//! ```
//!
//! Every source file of the library is parsed (syn), and every path it names
//! outside `#[cfg(test)]` items (in `use` trees, in code, and inside macro
//! calls) is resolved to the top-level module it points into. A module may
//! name itself and the modules left of it; a tool may name no other tool.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use syn::visit::Visit;

/// The layers, from the leaves up. Modules in one layer may not import each
/// other (except a module itself).
const LAYERS: &[&[&str]] = &[
    &["math", "input", "words"],
    &["brdf"],
    &["scene"],
    &["plan"],
    &["trace"],
    &["film"],
    &["output"],
    &["compare"],
    &["error"],
    &["sequence"],
    &["inspect", "tradeoff", "bench", "verify", "serve"],
];

/// Items `lib.rs` re-exports at the crate root, and the module they live in.
const ROOT_ITEMS: &[(&str, &str)] = &[("Error", "error"), ("Result", "error")];

fn layer(module: &str) -> Option<usize> {
    LAYERS.iter().position(|layer| layer.contains(&module))
}

/// The library's source files: everything under src/ but the binary's.
fn library_files() -> Vec<PathBuf> {
    fn walk(dir: &Path, files: &mut Vec<PathBuf>) {
        for entry in std::fs::read_dir(dir).expect("src/ is readable") {
            let path = entry.expect("src/ lists").path();
            if path.is_dir() {
                walk(&path, files);
            } else if path.extension().is_some_and(|e| e == "rs") {
                files.push(path);
            }
        }
    }
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    walk(&src, &mut files);
    // The binary's own files (main.rs, cli/) and the crate root.
    let binary = ["main.rs", "lib.rs"].map(|name| src.join(name));
    files.retain(|path| !binary.contains(path) && !path.starts_with(src.join("cli")));
    files.sort();
    files
}

/// The module path of a file: `src/scene/validate/surfaces.rs` is
/// `scene::validate::surfaces`, `src/scene/mod.rs` is `scene`.
fn module_path(file: &Path) -> Vec<String> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let relative = file.strip_prefix(&src).expect("under src/");
    let mut parts: Vec<String> = relative
        .iter()
        .map(|part| part.to_string_lossy().trim_end_matches(".rs").to_string())
        .collect();
    if parts.last().is_some_and(|last| last == "mod") {
        parts.pop();
    }
    parts
}

/// Collects the top-level modules a file's paths point into.
struct Imports<'a> {
    here: &'a [String],
    found: BTreeSet<String>,
}

impl Imports<'_> {
    /// The top-level module a path starting with `segments` names, if it
    /// names one of this crate's modules.
    fn resolve(&mut self, segments: &[String]) {
        let target = match segments.first().map(String::as_str) {
            Some("crate") => segments.get(1).cloned(),
            Some("super") => {
                let ups = segments.iter().take_while(|s| *s == "super").count();
                if ups < self.here.len() {
                    self.here.first().cloned()
                } else {
                    segments.get(ups).cloned()
                }
            }
            _ => None,
        };
        if let Some(target) = target {
            let module = ROOT_ITEMS
                .iter()
                .find(|(item, _)| *item == target)
                .map_or(target, |(_, module)| module.to_string());
            self.found.insert(module);
        }
    }

    fn use_tree(&mut self, prefix: &mut Vec<String>, tree: &syn::UseTree) {
        match tree {
            syn::UseTree::Path(path) => {
                prefix.push(path.ident.to_string());
                self.use_tree(prefix, &path.tree);
                prefix.pop();
            }
            syn::UseTree::Group(group) => {
                for tree in &group.items {
                    self.use_tree(prefix, tree);
                }
            }
            syn::UseTree::Name(name) => {
                prefix.push(name.ident.to_string());
                self.resolve(prefix);
                prefix.pop();
            }
            syn::UseTree::Rename(rename) => {
                prefix.push(rename.ident.to_string());
                self.resolve(prefix);
                prefix.pop();
            }
            syn::UseTree::Glob(_) => self.resolve(prefix),
        }
    }
}

fn is_test_only(attrs: &[syn::Attribute]) -> bool {
    attrs.iter().any(|attr| {
        attr.path().is_ident("cfg")
            && attr
                .parse_args::<syn::Meta>()
                .is_ok_and(|meta| meta.path().is_ident("test"))
    })
}

impl<'ast> Visit<'ast> for Imports<'_> {
    fn visit_item(&mut self, item: &'ast syn::Item) {
        let attrs = match item {
            syn::Item::Mod(m) => &m.attrs,
            syn::Item::Fn(f) => &f.attrs,
            syn::Item::Use(u) => &u.attrs,
            syn::Item::Impl(i) => &i.attrs,
            syn::Item::Struct(s) => &s.attrs,
            syn::Item::Enum(e) => &e.attrs,
            syn::Item::Const(c) => &c.attrs,
            syn::Item::Static(s) => &s.attrs,
            syn::Item::Trait(t) => &t.attrs,
            _ => return syn::visit::visit_item(self, item),
        };
        if !is_test_only(attrs) {
            syn::visit::visit_item(self, item);
        }
    }

    fn visit_item_use(&mut self, item: &'ast syn::ItemUse) {
        self.use_tree(&mut Vec::new(), &item.tree);
    }

    fn visit_path(&mut self, path: &'ast syn::Path) {
        let segments: Vec<String> = path.segments.iter().map(|s| s.ident.to_string()).collect();
        self.resolve(&segments);
        syn::visit::visit_path(self, path);
    }

    /// Macro arguments are not parsed as code; their tokens are scanned
    /// for `crate :: name` and `super :: name`.
    fn visit_macro(&mut self, mac: &'ast syn::Macro) {
        let tokens: Vec<String> = mac.tokens.clone().into_iter().flat_map(flatten).collect();
        for (i, token) in tokens.iter().enumerate() {
            if token == "crate" || (token == "super" && (i == 0 || tokens[i - 1] != ":")) {
                let mut segments = vec![token.clone()];
                let mut j = i + 1;
                while tokens.get(j).is_some_and(|t| t == ":")
                    && tokens.get(j + 1).is_some_and(|t| t == ":")
                {
                    if let Some(next) = tokens.get(j + 2) {
                        segments.push(next.clone());
                    }
                    j += 3;
                }
                self.resolve(&segments);
            }
        }
        syn::visit::visit_macro(self, mac);
    }
}

fn flatten(tree: proc_macro2::TokenTree) -> Vec<String> {
    match tree {
        proc_macro2::TokenTree::Group(group) => {
            group.stream().into_iter().flat_map(flatten).collect()
        }
        other => vec![other.to_string()],
    }
}

/// Every (file, imported module) pair that breaks the order.
fn violations() -> Vec<String> {
    let mut wrong = Vec::new();
    for file in library_files() {
        let here = module_path(&file);
        let module = here[0].clone();
        let source = std::fs::read_to_string(&file).expect("source is readable");
        let syntax = syn::parse_file(&source).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        let mut imports = Imports {
            here: &here,
            found: BTreeSet::new(),
        };
        imports.visit_file(&syntax);
        let Some(own) = layer(&module) else {
            wrong.push(format!(
                "{}: module `{module}` has no layer",
                file.display()
            ));
            continue;
        };
        for target in imports.found {
            if target == module {
                continue;
            }
            match layer(&target) {
                Some(theirs) if theirs < own => {}
                Some(_) => wrong.push(format!(
                    "src/{}: `{module}` imports `{target}`",
                    here.join("/")
                )),
                None => wrong.push(format!(
                    "src/{}: imports `{target}`, which has no layer",
                    here.join("/")
                )),
            }
        }
    }
    wrong
}

#[test]
fn imports_follow_the_pipeline() {
    let wrong = violations();
    assert!(
        wrong.is_empty(),
        "imports against the order of docs/architecture.md:\n  {}",
        wrong.join("\n  ")
    );
}

/// The checker itself sees an upward import: a `use` inside a group, a
/// path in code and a path inside a macro call, and skips test modules.
#[test]
fn the_checker_finds_what_it_should() {
    let here = vec!["scene".to_string(), "validate".to_string()];
    let source = r#"
        use crate::{brdf::Real, trace::shapes::Shape};
        fn f() { let _ = crate::film::ToneMap::default(); }
        fn g() { println!("{}", crate::output::NAME); }
        fn h() { let _ = super::super::plan::x(); }
        #[cfg(test)]
        mod tests { use crate::sequence::Run; }
    "#;
    let mut imports = Imports {
        here: &here,
        found: BTreeSet::new(),
    };
    imports.visit_file(&syn::parse_file(source).unwrap());
    let found: Vec<&str> = imports.found.iter().map(String::as_str).collect();
    assert_eq!(found, ["brdf", "film", "output", "plan", "trace"]);
}
