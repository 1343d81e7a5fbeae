//! The one input policy of every loader: how a path a user (or a file) names becomes bytes.
//!
//! - The path is canonicalised, so symlinks are resolved before anything is checked.
//! - A file that another file refers to (an OBJ's `mtllib` and `map_Kd`, a glTF's buffers
//!   and images) must resolve *inside* the referring file's folder: `../`, absolute paths
//!   and symlinks pointing out of the folder are refused, for OBJ as for glTF.
//! - Only regular files are read: a directory, a FIFO or a device (`/dev/zero` behind a
//!   symlink) is refused with what it is, not read to exhaustion.
//! - The size is checked before reading, against a per-kind limit and what the run's
//!   [`MemoryBudget`] has left, and the read itself stops one byte past the size checked, so
//!   a file that grows while it is read (or reports size 0, as /proc files do) cannot slip
//!   through; the opened handle is checked to be the regular file the path was.

use crate::budget::{BudgetError, ByteSize, MemoryBudget};
use std::io::Read;
use std::path::{Path, PathBuf};

/// Why an input file could not be read. Every message starts with the path as given.
#[derive(Debug, thiserror::Error)]
pub enum InputError {
    #[error("{path}: {what} does not exist")]
    NotFound { path: PathBuf, what: String },

    /// A directory, FIFO, socket or device where a file was expected.
    #[error("{path}: {what} is {kind}, not a regular file")]
    NotAFile {
        path: PathBuf,
        what: String,
        kind: &'static str,
    },

    /// A referenced file resolving outside the folder it must stay in.
    #[error(
        "{path}: {what} resolves to {resolved}, outside {root}; referenced files must lie \
         in the referring file's folder"
    )]
    Outside {
        path: PathBuf,
        what: String,
        resolved: PathBuf,
        root: PathBuf,
    },

    #[error("{path}: {what} is {}, more than the limit of {} for such a file", ByteSize(*.size), ByteSize(*.limit))]
    TooLarge {
        path: PathBuf,
        what: String,
        size: u64,
        limit: u64,
    },

    #[error("{path}: {source}")]
    Budget {
        path: PathBuf,
        #[source]
        source: BudgetError,
    },

    #[error("{path}: cannot read {what}: {source}")]
    Io {
        path: PathBuf,
        what: String,
        #[source]
        source: std::io::Error,
    },
}

impl InputError {
    /// The path the error is about, as it was given.
    pub fn path(&self) -> &Path {
        match self {
            InputError::NotFound { path, .. }
            | InputError::NotAFile { path, .. }
            | InputError::Outside { path, .. }
            | InputError::TooLarge { path, .. }
            | InputError::Budget { path, .. }
            | InputError::Io { path, .. } => path,
        }
    }
}

/// Largest file of each kind read whole into memory. Far above any real input of the kind;
/// the run's budget usually decides first.
pub mod limits {
    use crate::budget::{GIB, MIB};
    /// A scene file (TOML) or a camera file it includes.
    pub const SCENE: u64 = 16 * MIB;
    /// A mesh file or one of its buffers.
    pub const MESH: u64 = 4 * GIB;
    /// A material library or another small text file (control points, world files).
    pub const TEXT: u64 = 256 * MIB;
    /// An encoded image (photo, texture, albedo map, picture to compare).
    pub const IMAGE: u64 = 2 * GIB;
    /// Survey data: soundings, shorelines, grids.
    pub const SURVEY: u64 = 4 * GIB;
}

/// How one file is to be read.
#[derive(Clone, Copy, Debug)]
pub struct Input<'a> {
    /// What the file is, for messages: "the file", "the material library", "buffer 0".
    pub what: &'a str,
    /// The folder the file must resolve inside (for files referred to by other files).
    pub within: Option<&'a Path>,
    /// Largest accepted size in bytes.
    pub max_bytes: u64,
}

impl<'a> Input<'a> {
    /// A file named directly by the user (on the command line or in the scene).
    pub fn named(what: &'a str, max_bytes: u64) -> Self {
        Input {
            what,
            within: None,
            max_bytes,
        }
    }

    /// A file another file refers to, which must stay inside `folder`.
    pub fn referenced(what: &'a str, folder: &'a Path, max_bytes: u64) -> Self {
        Input {
            what,
            within: Some(folder),
            max_bytes,
        }
    }
}

/// Resolves `path` under the policy: canonical, inside `within` if given, a regular file.
/// Returns the canonical path and the file's size.
pub fn resolve(path: &Path, input: &Input<'_>) -> Result<(PathBuf, u64), InputError> {
    let canonical = path.canonicalize().map_err(|source| {
        if source.kind() == std::io::ErrorKind::NotFound {
            InputError::NotFound {
                path: path.to_path_buf(),
                what: input.what.to_owned(),
            }
        } else {
            InputError::Io {
                path: path.to_path_buf(),
                what: input.what.to_owned(),
                source,
            }
        }
    })?;
    if let Some(root) = input.within {
        let root = root.canonicalize().unwrap_or_else(|_| root.to_path_buf());
        if !canonical.starts_with(&root) {
            return Err(InputError::Outside {
                path: path.to_path_buf(),
                what: input.what.to_owned(),
                resolved: canonical,
                root,
            });
        }
    }
    let metadata = std::fs::metadata(&canonical).map_err(|source| InputError::Io {
        path: path.to_path_buf(),
        what: input.what.to_owned(),
        source,
    })?;
    if !metadata.is_file() {
        return Err(InputError::NotAFile {
            path: path.to_path_buf(),
            what: input.what.to_owned(),
            kind: file_kind(&metadata),
        });
    }
    let size = metadata.len();
    if size > input.max_bytes {
        return Err(InputError::TooLarge {
            path: path.to_path_buf(),
            what: input.what.to_owned(),
            size,
            limit: input.max_bytes,
        });
    }
    Ok((canonical, size))
}

/// Reads the whole file under the policy. Its bytes must fit in what `budget` has left; they
/// are not charged for the run, since a loader parses and drops them and charges what it
/// keeps (the decoded pixels, the vertices, the soundings) itself.
pub fn read_input(
    path: &Path,
    input: &Input<'_>,
    budget: &MemoryBudget,
) -> Result<Vec<u8>, InputError> {
    let (canonical, size) = resolve(path, input)?;
    budget
        .check(|| format!("{} ({})", input.what, path.display()), size)
        .map_err(|source| InputError::Budget {
            path: path.to_path_buf(),
            source,
        })?;
    let io = |source| InputError::Io {
        path: path.to_path_buf(),
        what: input.what.to_owned(),
        source,
    };
    let file = std::fs::File::open(&canonical).map_err(io)?;
    // The opened file itself must be the regular file checked: the path could have been
    // swapped for a FIFO or a device in between.
    let opened = file.metadata().map_err(io)?;
    if !opened.is_file() {
        return Err(InputError::NotAFile {
            path: path.to_path_buf(),
            what: input.what.to_owned(),
            kind: file_kind(&opened),
        });
    }
    // At most one byte more than the size checked: a file that grew since (or a special
    // file reporting size 0, as in /proc) is caught, not read on.
    let mut bytes = Vec::with_capacity(usize::try_from(size).unwrap_or(0));
    file.take(size.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > size {
        return Err(InputError::Io {
            path: path.to_path_buf(),
            what: input.what.to_owned(),
            source: std::io::Error::other(format!(
                "the file grew while it was read (from {size} bytes); read it again when it is \
                 complete"
            )),
        });
    }
    Ok(bytes)
}

/// Reads the file as UTF-8 text under the policy.
pub fn read_input_text(
    path: &Path,
    input: &Input<'_>,
    budget: &MemoryBudget,
) -> Result<String, InputError> {
    let bytes = read_input(path, input, budget)?;
    String::from_utf8(bytes).map_err(|e| InputError::Io {
        path: path.to_path_buf(),
        what: input.what.to_owned(),
        source: std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!(
                "not UTF-8 text (invalid byte at offset {})",
                e.utf8_error().valid_up_to()
            ),
        ),
    })
}

/// "a directory", "a FIFO", … for a path that is not a regular file.
fn file_kind(metadata: &std::fs::Metadata) -> &'static str {
    let t = metadata.file_type();
    if t.is_dir() {
        return "a directory";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_fifo() {
            return "a FIFO";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    "a special file"
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::scratch_dir::ScratchDir;

    fn temp_dir(name: &str) -> ScratchDir {
        ScratchDir::new("paths", name)
    }

    #[test]
    fn a_directory_is_named_as_one() {
        let dir = temp_dir("dir");
        let err = read_input(
            &dir,
            &Input::named("the scene", 100),
            &MemoryBudget::new(1000),
        )
        .unwrap_err();
        assert!(
            matches!(
                err,
                InputError::NotAFile {
                    kind: "a directory",
                    ..
                }
            ),
            "{err}"
        );
    }

    #[cfg(unix)]
    #[test]
    fn a_symlink_to_dev_zero_is_refused_unread() {
        let dir = temp_dir("zero");
        let link = dir.join("scene.toml");
        std::os::unix::fs::symlink("/dev/zero", &link).unwrap();
        let err = read_input(
            &link,
            &Input::named("the scene", 100),
            &MemoryBudget::new(1000),
        )
        .unwrap_err();
        assert!(err.to_string().contains("a character device"), "{err}");
    }

    #[cfg(unix)]
    #[test]
    fn a_symlink_out_of_the_folder_is_refused() {
        let dir = temp_dir("escape");
        let inner = dir.join("model");
        std::fs::create_dir_all(&inner).unwrap();
        std::fs::write(dir.join("secret.bin"), b"1234").unwrap();
        let link = inner.join("buffer.bin");
        std::os::unix::fs::symlink(dir.join("secret.bin"), &link).unwrap();
        let err = read_input(
            &link,
            &Input::referenced("buffer 0", &inner, 100),
            &MemoryBudget::new(1000),
        )
        .unwrap_err();
        assert!(matches!(err, InputError::Outside { .. }), "{err}");
        // The same file named directly is fine.
        let bytes = read_input(&link, &Input::named("x", 100), &MemoryBudget::new(1000)).unwrap();
        assert_eq!(bytes, b"1234");
    }

    #[test]
    fn size_is_checked_against_the_limit_and_the_budget() {
        let dir = temp_dir("size");
        let file = dir.join("a.bin");
        std::fs::write(&file, vec![0u8; 50]).unwrap();
        let err = read_input(&file, &Input::named("x", 10), &MemoryBudget::new(1000)).unwrap_err();
        assert!(
            matches!(err, InputError::TooLarge { size: 50, .. }),
            "{err}"
        );
        let err = read_input(&file, &Input::named("x", 100), &MemoryBudget::new(20)).unwrap_err();
        assert!(matches!(err, InputError::Budget { .. }), "{err}");
        let budget = MemoryBudget::new(100);
        assert_eq!(
            read_input(&file, &Input::named("x", 100), &budget)
                .unwrap()
                .len(),
            50
        );
        // Checked against what is left, not charged: the loader charges what it keeps.
        assert_eq!(budget.used(), 0);
    }

    #[test]
    fn a_missing_file_says_so() {
        let err = read_input(
            Path::new("/nonexistent/aquatint/a.obj"),
            &Input::named("the file", 10),
            &MemoryBudget::new(10),
        )
        .unwrap_err();
        assert!(err.to_string().contains("does not exist"), "{err}");
    }
}
