//! Compiled models, kept for the process: compiling an MJCF (XML parsing, meshes, the
//! compiler) costs far more than copying the compiled model (`mj_copyModel`), and every
//! simulation compiles its scene twice (the plant and the controller's nominal copy), every
//! study case and every environment reset once more. A model is compiled once per key and
//! handed out as copies, so a run is the same whether its model came from the cache or not.
//!
//! The key is the scene file's path, its size and modification time and those of every file
//! in its folder (an edited include or mesh beside it compiles again), and the terrain
//! added to it; a shipped model's key is its name. At most [`CAPACITY`] models are kept
//! (the oldest goes first), so memory does not grow with the number of runs.

use std::collections::VecDeque;
use std::path::Path;
use std::sync::{Mutex, OnceLock};
use std::time::SystemTime;

use mujoco_rs::prelude::*;

/// Compiled models kept at most.
pub const CAPACITY: usize = 8;

type Entry = (String, MjModel);

fn models() -> &'static Mutex<VecDeque<Entry>> {
    static MODELS: OnceLock<Mutex<VecDeque<Entry>>> = OnceLock::new();
    MODELS.get_or_init(|| Mutex::new(VecDeque::with_capacity(CAPACITY)))
}

/// The size and modification time of `path` (nothing when it cannot be read).
fn stamp(path: &Path) -> Option<(u64, SystemTime)> {
    let meta = std::fs::metadata(path).ok()?;
    Some((meta.len(), meta.modified().ok()?))
}

/// The cache key of the scene at `path` (a file, or a shipped model's `name`) under `terrain`
/// (its settings as text).
pub fn key(path: &Path, shipped: Option<&str>, terrain: &str) -> String {
    if let Some(name) = shipped {
        return format!("shipped:{name}|{terrain}");
    }
    let mut files: Vec<String> = path
        .parent()
        .and_then(|dir| {
            std::fs::read_dir(if dir.as_os_str().is_empty() {
                Path::new(".")
            } else {
                dir
            })
            .ok()
        })
        .into_iter()
        .flatten()
        .filter_map(|e| e.ok())
        .map(|e| format!("{}:{:?}", e.file_name().to_string_lossy(), stamp(&e.path())))
        .collect();
    files.sort();
    format!(
        "{}|{:?}|{}|{terrain}",
        path.display(),
        stamp(path),
        files.join(",")
    )
}

/// A copy of the model kept under `key`, or `compile()`'s, which is kept.
pub fn get_or_compile<E>(
    key: &str,
    compile: impl FnOnce() -> Result<MjModel, E>,
) -> Result<MjModel, E> {
    if let Some((_, model)) = models()
        .lock()
        .expect("no thread panics holding the cache")
        .iter()
        .find(|(k, _)| k == key)
    {
        return Ok(model.clone());
    }
    let model = compile()?;
    let mut kept = models().lock().expect("no thread panics holding the cache");
    if !kept.iter().any(|(k, _)| k == key) {
        if kept.len() == CAPACITY {
            kept.pop_front();
        }
        kept.push_back((key.to_string(), model.clone()));
    }
    Ok(model)
}
