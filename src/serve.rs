//! `hilight view DIR`: the render's viewer page over HTTP on the loopback
//! interface, for a machine without a browser of its own (open the URL
//! through `ssh -L PORT:127.0.0.1:PORT`). The page is the same
//! `DIR/index.html` that opens from `file://`.
//!
//! It binds to 127.0.0.1 only and serves regular files inside DIR alone:
//! a path with a `..` component, or one that resolves (through a symbolic
//! link) outside DIR, gets 404 like a missing file.

use crate::error::{Error, Result};
use percent_encoding::percent_decode_str;
use std::path::{Component, Path, PathBuf};
use tiny_http::{Header, Response, Server};

/// A running server.
pub struct Viewer {
    server: Server,
    root: PathBuf,
}

impl Viewer {
    /// Bind to 127.0.0.1 at `port` (0: a free port) to serve `dir`.
    pub fn bind(dir: &Path, port: u16) -> Result<Viewer> {
        let root = dir.canonicalize().map_err(|source| match source.kind() {
            // A directory that is not there is a bad argument (exit 2), as
            // for `verify`.
            std::io::ErrorKind::NotFound => {
                Error::Input(format!("{}: no such directory", dir.display()))
            }
            _ => Error::Io {
                path: dir.to_path_buf(),
                source,
            },
        })?;
        if !root.join("index.html").is_file() {
            return Err(Error::Input(format!(
                "{} has no index.html: render into it, or run `hilight movie {}`",
                dir.display(),
                dir.display()
            )));
        }
        let server = Server::http(("127.0.0.1", port))
            .map_err(|e| Error::Input(format!("cannot listen on 127.0.0.1:{port}: {e}")))?;
        Ok(Viewer { server, root })
    }

    /// The page's URL.
    pub fn url(&self) -> String {
        match self.server.server_addr().to_ip() {
            Some(address) => format!("http://{address}/"),
            None => "http://127.0.0.1/".to_owned(),
        }
    }

    /// Answer requests until the process ends.
    pub fn run(&self) {
        for request in self.server.incoming_requests() {
            let response = match resolve(&self.root, request.url()) {
                Some(path) => match std::fs::File::open(&path) {
                    Ok(file) => {
                        let response = Response::from_file(file);
                        match content_type(&path) {
                            Some(header) => response.with_header(header).boxed(),
                            None => response.boxed(),
                        }
                    }
                    Err(_) => not_found(),
                },
                None => not_found(),
            };
            // A client that went away is no concern of the server's.
            let _ = request.respond(response);
        }
    }
}

fn not_found() -> tiny_http::ResponseBox {
    Response::from_string("not found")
        .with_status_code(404)
        .boxed()
}

/// The file inside `root` that `url` names, if it is a regular file there.
pub fn resolve(root: &Path, url: &str) -> Option<PathBuf> {
    let path = url.split(['?', '#']).next().unwrap_or("");
    let path = percent_decode_str(path).decode_utf8().ok()?;
    let relative = Path::new(path.trim_start_matches('/'));
    let safe = relative
        .components()
        .all(|c| matches!(c, Component::Normal(_)));
    if !safe {
        return None;
    }
    let mut file = root.join(relative);
    if relative.as_os_str().is_empty() || file.is_dir() {
        file = file.join("index.html");
    }
    let file = file.canonicalize().ok()?;
    (file.starts_with(root) && file.is_file()).then_some(file)
}

fn content_type(path: &Path) -> Option<Header> {
    let kind = match path.extension().and_then(|e| e.to_str()) {
        Some("html") => "text/html; charset=utf-8",
        Some("js") => "text/javascript; charset=utf-8",
        Some("json") => "application/json",
        Some("csv") => "text/csv; charset=utf-8",
        Some("png") => "image/png",
        Some("gif") => "image/gif",
        Some("mp4") => "video/mp4",
        _ => "application/octet-stream",
    };
    Header::from_bytes("Content-Type", kind).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A directory that is not there exited 1, as if it could not be read.
    #[test]
    fn a_missing_directory_is_bad_input() {
        let dir = tempfile::tempdir().unwrap();
        let missing = dir.path().join("nothere");
        let error = Viewer::bind(&missing, 0)
            .err()
            .expect("no viewer of nothing");
        assert!(matches!(error, Error::Input(_)), "{error}");
        assert_eq!(error.exit_code(), 2);
        assert!(error.to_string().contains("nothere"), "{error}");
    }

    #[test]
    fn only_files_inside_the_root_resolve() {
        let dir = tempfile::tempdir().unwrap();
        let root = dir.path().join("render");
        std::fs::create_dir_all(root.join("viewer")).unwrap();
        std::fs::write(root.join("index.html"), "page").unwrap();
        std::fs::write(root.join("viewer/a b.js"), "x").unwrap();
        std::fs::write(dir.path().join("secret"), "no").unwrap();
        let root = root.canonicalize().unwrap();
        assert_eq!(resolve(&root, "/"), Some(root.join("index.html")));
        assert_eq!(
            resolve(&root, "/viewer/a%20b.js?x=1"),
            Some(root.join("viewer/a b.js"))
        );
        for outside in [
            "/../secret",
            "/viewer/../../secret",
            "/%2e%2e/secret",
            "//etc/passwd",
            "/missing",
        ] {
            assert_eq!(resolve(&root, outside), None, "{outside}");
        }
        #[cfg(unix)]
        {
            std::os::unix::fs::symlink(dir.path().join("secret"), root.join("link")).unwrap();
            assert_eq!(resolve(&root, "/link"), None);
        }
    }
}
