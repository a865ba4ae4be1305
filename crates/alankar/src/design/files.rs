//! Where a design's `[[sketch]] file = "…"` is read from, chosen by whoever hands over
//! the design text, never by the text itself.
//!
//! The command line reads a sketch beside its design file, as a user who names both
//! expects. A server (the studio) must read no file a request names: it passes the
//! sketches that came with the request, and at most one folder it was started with, to
//! which every name is confined (no absolute path, no `..`, no link out of it). In every
//! mode only a regular file of at most [`MAX_SKETCH_BYTES`] is read: a FIFO, a device
//! (`/dev/zero`, `/dev/stdin`) or a folder is refused before it is opened.
//!
//! Uses only `std`.

use std::collections::BTreeMap;
use std::io::Read;
use std::path::{Component, Path, PathBuf};

/// The largest sketch file read, bytes: a sketch of hundreds of entities is a few KB.
pub const MAX_SKETCH_BYTES: u64 = 1 << 20;
/// The largest design file read, bytes: the 10,000-motif kada's is under 1 KB.
pub const MAX_DESIGN_BYTES: u64 = 16 << 20;

/// The sources a design's sketch files may come from.
#[derive(Debug, Clone, Default)]
pub struct SketchFiles {
    /// Sketch texts handed over with the design, by the name its `file` key gives.
    given: BTreeMap<String, String>,
    /// A folder to read the rest from.
    folder: Option<Folder>,
}

#[derive(Debug, Clone)]
struct Folder {
    root: PathBuf,
    /// Every name resolved inside `root` (a server's designs folder); otherwise a name
    /// may be absolute or climb out (the command line's user names their own files).
    confined: bool,
}

/// A sketch file read: the name to quote in errors and its text.
#[derive(Debug, Clone)]
pub struct SketchText {
    /// The file, as errors should name it.
    pub shown: String,
    /// Its text.
    pub text: String,
}

impl SketchFiles {
    /// No files at all: a design naming one is refused.
    pub fn none() -> Self {
        SketchFiles::default()
    }

    /// Files beside the design at `design_file`, as the command line reads them: a name
    /// is taken relative to the design's folder (or absolute).
    pub fn beside(design_file: &Path) -> Self {
        SketchFiles {
            given: BTreeMap::new(),
            folder: Some(Folder {
                root: design_file.parent().unwrap_or(Path::new("")).to_path_buf(),
                confined: false,
            }),
        }
    }

    /// Files inside `root` only, as a server reads them: a name must be relative, without
    /// `..`, end in `.toml` and resolve (links followed) inside `root`.
    pub fn within(root: &Path) -> std::io::Result<Self> {
        let root = root.canonicalize()?;
        if !root.is_dir() {
            return Err(std::io::Error::other(format!(
                "{} is not a folder",
                root.display()
            )));
        }
        Ok(SketchFiles {
            given: BTreeMap::new(),
            folder: Some(Folder {
                root,
                confined: true,
            }),
        })
    }

    /// These sources and, before them, `texts` by the names a design's `file` keys give.
    pub fn with_given(mut self, texts: BTreeMap<String, String>) -> Self {
        self.given.extend(texts);
        self
    }

    /// The sketch a design names as `name`, or why it cannot be had, in words that quote
    /// no file's contents and, for a confined folder, say nothing of what lies outside.
    pub fn read(&self, name: &str) -> Result<SketchText, String> {
        if let Some(text) = self.given.get(name) {
            return Ok(SketchText {
                shown: name.to_string(),
                text: text.clone(),
            });
        }
        let Some(folder) = &self.folder else {
            return Err(
                "no sketch of that name was sent with the design: send the sketch file with it"
                    .into(),
            );
        };
        let path = if folder.confined {
            confined_path(&folder.root, name)?
        } else {
            folder.root.join(name)
        };
        let shown = if folder.confined {
            name.to_string()
        } else {
            path.display().to_string()
        };
        let text = read_regular(&path, MAX_SKETCH_BYTES)
            .map_err(|why| format!("cannot read {shown}: {why}"))?;
        Ok(SketchText { shown, text })
    }
}

/// `name` resolved inside `root`, or why not. Existence outside the folder is never told:
/// every name that leaves it gets the same answer, whether or not the file is there.
fn confined_path(root: &Path, name: &str) -> Result<PathBuf, String> {
    const OUTSIDE: &str = "a sketch is read only from the designs folder the studio was started with: name it relative to the design, without '..', or send the file with the design";
    let relative = Path::new(name);
    let plain = relative
        .components()
        .all(|c| matches!(c, Component::Normal(_) | Component::CurDir));
    if name.is_empty() || !plain || name.contains('\0') {
        return Err(OUTSIDE.into());
    }
    if relative.extension().and_then(|e| e.to_str()) != Some("toml") {
        return Err("a sketch file's name ends in .toml".into());
    }
    let joined = root.join(relative);
    let Ok(real) = joined.canonicalize() else {
        return Err(format!(
            "no sketch file {name} in the designs folder: send the file with the design"
        ));
    };
    if !real.starts_with(root) {
        return Err(OUTSIDE.into());
    }
    Ok(real)
}

/// The text of the regular file at `path`, at most `limit` bytes; a FIFO, a device or a
/// folder is refused before it is opened (opening a FIFO would wait for a writer).
pub fn read_regular(path: &Path, limit: u64) -> Result<String, String> {
    let meta = std::fs::metadata(path).map_err(|e| e.to_string())?;
    if !meta.is_file() {
        return Err("not a regular file (a folder, device or pipe); name a .toml file".into());
    }
    if meta.len() > limit {
        return Err(format!(
            "{} bytes, more than the {limit} bytes read",
            meta.len()
        ));
    }
    let file = std::fs::File::open(path).map_err(|e| e.to_string())?;
    // The file could have been swapped since it was looked at: check the open one too,
    // and never read past the limit.
    if !file.metadata().map(|m| m.is_file()).unwrap_or(false) {
        return Err("not a regular file".into());
    }
    let mut bytes = Vec::new();
    file.take(limit + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| e.to_string())?;
    if bytes.len() as u64 > limit {
        return Err(format!("more than the {limit} bytes read"));
    }
    String::from_utf8(bytes).map_err(|_| "not UTF-8 text".into())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn folder(tag: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("alankar-files-{tag}-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("sketches")).unwrap();
        std::fs::write(dir.join("sketches/a.toml"), "x = 1\n").unwrap();
        std::fs::write(dir.join("notes.txt"), "secret\n").unwrap();
        dir
    }

    #[test]
    fn a_confined_folder_reads_only_inside_it() {
        let dir = folder("confined");
        let files = SketchFiles::within(&dir).unwrap();
        assert_eq!(files.read("sketches/a.toml").unwrap().text, "x = 1\n");
        assert_eq!(files.read("./sketches/a.toml").unwrap().text, "x = 1\n");
        let outside = files.read("/etc/passwd").unwrap_err();
        for name in [
            "../../../../etc/passwd",
            "sketches/../../x.toml",
            "/etc/hostname.toml",
            "..",
        ] {
            assert_eq!(files.read(name).unwrap_err(), outside, "{name}");
        }
        assert!(files.read("notes.txt").unwrap_err().contains(".toml"));
        assert!(files
            .read("sketches/missing.toml")
            .unwrap_err()
            .contains("no sketch file"));
        // A link out of the folder is outside it.
        #[cfg(unix)]
        {
            let link = dir.join("sketches/out.toml");
            let _ = std::fs::remove_file(&link);
            std::os::unix::fs::symlink("/etc/passwd", &link).unwrap();
            assert_eq!(files.read("sketches/out.toml").unwrap_err(), outside);
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn given_texts_come_first_and_nothing_else_is_read() {
        let given = BTreeMap::from([("s.toml".to_string(), "y = 2\n".to_string())]);
        let files = SketchFiles::none().with_given(given);
        assert_eq!(files.read("s.toml").unwrap().text, "y = 2\n");
        let e = files.read("/etc/passwd").unwrap_err();
        assert!(e.contains("send the sketch file"), "{e}");
        assert!(!e.contains("root"), "{e}");
    }

    #[test]
    fn only_regular_files_of_bounded_size_are_read() {
        let e = read_regular(Path::new("/dev/zero"), MAX_SKETCH_BYTES).unwrap_err();
        assert!(e.contains("not a regular file"), "{e}");
        let e = read_regular(Path::new("/"), MAX_SKETCH_BYTES).unwrap_err();
        assert!(e.contains("not a regular file"), "{e}");
        let dir = folder("regular");
        let big = dir.join("big.toml");
        std::fs::write(&big, vec![b'#'; 100]).unwrap();
        assert!(read_regular(&big, 99)
            .unwrap_err()
            .contains("more than the 99 bytes"));
        assert_eq!(read_regular(&big, 100).unwrap().len(), 100);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
