//! The shipped A1 model, compiled into the binary and loaded through MuJoCo's virtual file
//! system, so the shipped scenarios run from any directory (and from an installed binary).

use mujoco_rs::prelude::*;
use mujoco_rs::wrappers::MjVfs;

/// The shipped MJCF files: name and text.
pub const FILES: [(&str, &str); 2] = [
    ("a1.xml", include_str!("../../../mjcf/a1.xml")),
    (
        "scene_flat.xml",
        include_str!("../../../mjcf/scene_flat.xml"),
    ),
];

/// The scene the shipped scenarios run in.
pub const DEFAULT_SCENE: &str = "scene_flat.xml";

/// How shipped models are named in paths, messages and summaries.
pub const PREFIX: &str = "<shipped>/";

/// The path of the shipped default scene.
pub fn default_scene() -> std::path::PathBuf {
    format!("{PREFIX}{DEFAULT_SCENE}").into()
}

/// Why a model could not be put together or compiled from text and files.
#[derive(Debug, thiserror::Error)]
pub(super) enum LoadError {
    /// A file could not be read or added to the virtual file system.
    #[error("{file}: {source}")]
    File {
        /// The file.
        file: String,
        /// What failed.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// The scene text cannot take what was to be added to it.
    #[error("{0}")]
    Scene(&'static str),
    /// MuJoCo's compiler refused the model.
    #[error("{0}")]
    Compile(#[source] Box<dyn std::error::Error + Send + Sync>),
}

impl LoadError {
    /// Tags an error with the file it concerns.
    pub(super) fn file<E: Into<Box<dyn std::error::Error + Send + Sync>>>(
        file: &str,
    ) -> impl FnOnce(E) -> Self + '_ {
        move |e| LoadError::File {
            file: file.to_string(),
            source: e.into(),
        }
    }
}

/// Loads shipped scene `name` (with the files it includes) from memory.
pub(super) fn load(name: &str) -> Result<MjModel, LoadError> {
    MjModel::from_xml_vfs(name, &vfs_without(None)?).map_err(|e| LoadError::Compile(e.into()))
}

/// A virtual file system holding every shipped file but `skip` (which a caller adds in its
/// own version).
pub(super) fn vfs_without(skip: Option<&str>) -> Result<MjVfs, LoadError> {
    let mut vfs = MjVfs::new();
    for (file, text) in FILES.iter().filter(|(f, _)| Some(*f) != skip) {
        vfs.add_from_buffer(file, text.as_bytes())
            .map_err(LoadError::file(file))?;
    }
    Ok(vfs)
}
