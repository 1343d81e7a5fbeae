//! Scratch folders for unit tests: made empty under the system's temp folder, named by the
//! test and the process, and removed when dropped, also when an assertion fails.

use std::path::{Path, PathBuf};

/// A scratch folder, removed with everything in it when dropped.
pub struct ScratchDir(PathBuf);

impl ScratchDir {
    /// An empty folder `aquatint-{module}-{name}-{pid}` in the temp folder.
    pub fn new(module: &str, name: &str) -> ScratchDir {
        let dir =
            std::env::temp_dir().join(format!("aquatint-{module}-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        ScratchDir(dir)
    }
}

impl Drop for ScratchDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

impl std::ops::Deref for ScratchDir {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.0
    }
}
