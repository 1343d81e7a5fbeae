//! Writers. Every file is written to a temporary name beside the target and renamed into
//! place, so a failed or interrupted run never leaves a half-written image.

pub mod before_after;
pub mod exr;
pub mod geotiff;
pub mod png;
pub mod png_film;
pub mod sidecar;

use std::path::{Path, PathBuf};

/// Why an output file could not be written; names the file.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{path}: {message}")]
    Encode { path: PathBuf, message: String },
}

/// Writes `contents` (produced by `write`) to `path` atomically.
pub fn write_atomically(
    path: &Path,
    write: impl FnOnce(&mut std::io::BufWriter<std::fs::File>) -> Result<(), String>,
) -> Result<(), OutputError> {
    let io = |source| OutputError::Io {
        path: path.to_owned(),
        source,
    };
    let temporary = temporary_beside(path)?;
    let result = (|| {
        let file = std::fs::File::create(&temporary).map_err(io)?;
        let mut writer = std::io::BufWriter::new(file);
        write(&mut writer).map_err(|message| OutputError::Encode {
            path: path.to_owned(),
            message,
        })?;
        let file = writer.into_inner().map_err(|e| io(e.into_error()))?;
        file.sync_all().map_err(io)?;
        std::fs::rename(&temporary, path).map_err(io)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&temporary);
    }
    result
}

/// The temporary name `path` is written under before the rename: hidden, in the same folder
/// (a rename is atomic only within one file system) and tagged with the process id, so that
/// two runs writing the same target do not share a temporary.
pub(crate) fn temporary_beside(path: &Path) -> Result<PathBuf, OutputError> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_owned(),
        _ => PathBuf::from("."),
    };
    let name = path.file_name().ok_or_else(|| OutputError::Encode {
        path: path.to_owned(),
        message: "the output path names no file".to_owned(),
    })?;
    Ok(dir.join(format!(
        ".{}.{}.tmp",
        name.to_string_lossy(),
        std::process::id()
    )))
}
