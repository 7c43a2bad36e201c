//! A test's scratch folder under the system's temporary folder, removed when the test passes
//! (shared by the tests here and codegen/tests/command.rs).
//!
//! A test that fails keeps its folder, and says where, so that its outputs can be looked at.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

/// `biped-<name>-<process id>` under [`std::env::temp_dir`], created empty; removed on drop
/// unless the thread is panicking (a failed assertion).
pub struct Scratch {
    path: PathBuf,
}

impl Scratch {
    /// The folder for `name` (unique within one test binary), emptied if a failed run of the
    /// same process id left it.
    pub fn new(name: &str) -> Scratch {
        let path = std::env::temp_dir().join(format!("biped-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&path);
        std::fs::create_dir_all(&path)
            .unwrap_or_else(|e| panic!("scratch folder {}: {e}", path.display()));
        Scratch { path }
    }

    /// The folder.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl std::ops::Deref for Scratch {
    type Target = Path;

    fn deref(&self) -> &Path {
        &self.path
    }
}

impl AsRef<Path> for Scratch {
    fn as_ref(&self) -> &Path {
        &self.path
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        if std::thread::panicking() {
            eprintln!("kept the failed test's folder {}", self.path.display());
        } else {
            let _ = std::fs::remove_dir_all(&self.path);
        }
    }
}
