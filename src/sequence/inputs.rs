//! The input files a timeline names (OBJ and BPT files, texture images),
//! each as resolved (in the timeline's directory, [`Scene::resolve`], made
//! absolute) with the SHA-256 of its content.
//!
//! The contents are part of the timeline hash ([`super::resume`]): a frame
//! made from another content of a file is another version of the
//! timeline's, so `--resume` renders it again and counts it, and a render
//! without `--resume` or `--force` refuses to mix the two. The manifest
//! records the files (`inputs`), so that `hilight verify` names the file
//! that changed, from any working directory.
//!
//! SHA-256 through the `sha2` crate, which the timeline hash already uses:
//! no new dependency, a hash no accident collides, and on x86-64 it runs on
//! the CPU's SHA extensions where it finds them at run time (this machine
//! has them), so hashing a file costs far less than parsing it.

use super::metadata::InputEntry;
use crate::error::Error;
use crate::scene::{PatchSource, Pattern, Scene, Shape};
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;
use std::io::Read;
use std::path::{Path, PathBuf};

/// The files `scene` and its variants name, as named, sorted, each once.
pub fn named_files(scene: &Scene) -> Vec<PathBuf> {
    let scenes = std::iter::once(scene).chain(scene.variants.iter().map(|v| &v.scene));
    let mut files: Vec<PathBuf> = scenes
        .flat_map(|scene| &scene.objects)
        .flat_map(|object| {
            let shape = match &object.shape {
                Shape::Mesh { file, .. }
                | Shape::Bezier {
                    source: PatchSource::File(file),
                    ..
                } => Some(file.clone()),
                _ => None,
            };
            let texture = match object.roughness_texture.as_ref().map(|t| &t.pattern) {
                Some(Pattern::Image { file }) => Some(file.clone()),
                _ => None,
            };
            shape.into_iter().chain(texture)
        })
        .collect();
    files.sort();
    files.dedup();
    files
}

/// `path` made absolute against the working directory (without touching
/// the file system: a link stays a link).
pub fn absolute(path: &Path) -> PathBuf {
    match path.as_os_str().is_empty() {
        true => std::env::current_dir().unwrap_or_default(),
        false => std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf()),
    }
}

/// The SHA-256 of the regular file at `path`, lower-case hex; the reason
/// when it cannot be read. A FIFO or a device is refused before it is
/// opened (opening a FIFO blocks until a writer comes).
pub fn content_hash(path: &Path) -> Result<String, String> {
    let kind = std::fs::metadata(path).map_err(|e| e.to_string())?;
    if !kind.is_file() {
        return Err("not a regular file".to_owned());
    }
    let mut file = std::fs::File::open(path).map_err(|e| e.to_string())?;
    let mut hasher = Sha256::new();
    let mut buffer = vec![0_u8; 1 << 16];
    loop {
        match file.read(&mut buffer) {
            Ok(0) => break,
            Ok(n) => hasher.update(&buffer[..n]),
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e.to_string()),
        }
    }
    Ok(hasher
        .finalize()
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect())
}

/// The input files of a timeline with their content hashes, by the file as
/// the timeline names it (a timeline and its variants share one directory,
/// so a name is one file).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Inputs {
    files: BTreeMap<PathBuf, InputEntry>,
}

impl Inputs {
    /// Every file `scene` and its variants name, hashed now. A file that
    /// cannot be read has no hash (the build step then says why).
    pub fn read(scene: &Scene) -> Inputs {
        Inputs::read_or(scene, &Inputs::default())
    }

    /// [`Inputs::read`], taking a file that cannot be read now from
    /// `recorded` (what a manifest says it was).
    pub fn read_or(scene: &Scene, recorded: &Inputs) -> Inputs {
        let files = (named_files(scene).into_iter())
            .map(|file| {
                let path = absolute(&scene.resolve(&file));
                let sha256 = content_hash(&path)
                    .ok()
                    .or_else(|| recorded.files.get(&file).and_then(|e| e.sha256.clone()));
                (file.clone(), InputEntry { file, path, sha256 })
            })
            .collect();
        Inputs { files }
    }

    /// The files a manifest records.
    pub fn recorded(entries: &[InputEntry]) -> Inputs {
        let files = (entries.iter())
            .map(|entry| (entry.file.clone(), entry.clone()))
            .collect();
        Inputs { files }
    }

    /// The entries of the files `scene` (and its variants) names, sorted,
    /// as its manifest lists them.
    pub fn of(&self, scene: &Scene) -> Vec<InputEntry> {
        (named_files(scene).iter())
            .filter_map(|file| self.files.get(file).cloned())
            .collect()
    }

    /// The first file named that could not be read, if any.
    pub fn unreadable(&self) -> Option<&InputEntry> {
        self.files.values().find(|entry| entry.sha256.is_none())
    }

    /// What the timeline hash adds for `scene`'s files: a line per file,
    /// its name as the timeline gives it (not where it was found: moving a
    /// project does not change its frames) and its content's hash.
    pub fn hash_lines(&self, scene: &Scene) -> String {
        (named_files(scene).iter())
            .map(|file| {
                let sha256 = (self.files.get(file)).and_then(|e| e.sha256.as_deref());
                format!(
                    "\ninput {} {}",
                    file.display(),
                    sha256.unwrap_or("unreadable")
                )
            })
            .collect()
    }

    /// The files named both now and in `recorded` whose content is not the
    /// one recorded, as found now (a file that cannot be read now is one,
    /// with no hash).
    pub fn changed_since(&self, recorded: &Inputs) -> Vec<&InputEntry> {
        (self.files.values())
            .filter(|now| {
                (recorded.files.get(&now.file))
                    .is_some_and(|then| now.sha256.is_none() || now.sha256 != then.sha256)
            })
            .collect()
    }
}

/// The input files `now` that changed since the manifest at `manifest`
/// (the one a render is about to write over) recorded them, by path; none
/// when there is no such manifest or it records none.
pub fn changed_in(manifest: &Path, now: &Inputs) -> Vec<PathBuf> {
    let recorded = match manifest.is_file() {
        true => super::shard::read_manifest(manifest).ok(),
        false => None,
    };
    let Some(entries) = recorded.and_then(|m| m.inputs) else {
        return Vec::new();
    };
    (now.changed_since(&Inputs::recorded(&entries)).into_iter())
        .map(|entry| entry.path.clone())
        .collect()
}

/// A render's refusal of another timeline's output (bad input), saying
/// which input files `changed` since it was made, if any did.
pub fn naming_changed(error: Error, changed: &[PathBuf]) -> Error {
    match error {
        Error::Input(message) if !changed.is_empty() => {
            let paths: Vec<String> = changed.iter().map(|p| p.display().to_string()).collect();
            Error::Input(format!(
                "{message} (changed since it was rendered: {})",
                paths.join(", ")
            ))
        }
        other => other,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_file_named_is_listed_once_and_hashed() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("tri.obj"), "v 0 0 0\n").unwrap();
        let json = r#"{"name": "i", "frames": 1, "resolution": [8, 8],
            "objects": [
              {"type": "mesh", "file": "tri.obj", "material": "mgo"},
              {"type": "mesh", "file": "tri.obj", "material": "aluminum"},
              {"type": "sphere", "center": [0, 0, 0], "radius": 1, "material":
                {"preset": "mgo", "roughness_texture": {"pattern": "image", "file": "t.png"}}}],
            "lights": [{"keys": [{"frame": 1, "azimuth": 0}]}], "models": ["phong"]}"#;
        let path = dir.path().join("i.json");
        std::fs::write(&path, json).unwrap();
        let scene = crate::scene::load(&path).unwrap();
        assert_eq!(
            named_files(&scene),
            [PathBuf::from("t.png"), PathBuf::from("tri.obj")]
        );
        let inputs = Inputs::read(&scene);
        let entries = inputs.of(&scene);
        assert_eq!(entries[1].path, absolute(&dir.path().join("tri.obj")));
        // SHA-256 of "v 0 0 0\n".
        let expected: String = (Sha256::digest(b"v 0 0 0\n").iter())
            .map(|b| format!("{b:02x}"))
            .collect();
        assert_eq!(entries[1].sha256.as_deref(), Some(expected.as_str()));
        // t.png is not there: no hash, and it is the one unreadable.
        assert_eq!(inputs.unreadable().map(|e| &e.file), Some(&entries[0].file));
        assert!(Inputs::read(&scene).changed_since(&inputs)[0].file == Path::new("t.png"));
        // A change of content is found; the file's name is kept.
        std::fs::write(dir.path().join("t.png"), "not read").unwrap();
        let found = Inputs::read(&scene);
        assert!(found.changed_since(&found).is_empty());
        std::fs::write(dir.path().join("tri.obj"), "v 0 0 1\n").unwrap();
        let now = Inputs::read(&scene);
        let changed = now.changed_since(&found);
        assert_eq!(changed.len(), 1);
        assert_eq!(changed[0].path, absolute(&dir.path().join("tri.obj")));
        assert_ne!(now.hash_lines(&scene), found.hash_lines(&scene));
    }
}
