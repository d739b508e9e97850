//! The tools' errors: the library's, and those of files, meshes and scenes.
//! Each message names what is wrong and what to do.

use std::path::PathBuf;

#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error(transparent)]
    Ssgi(#[from] ssgi::Error),

    #[error("{path}: {message}")]
    Mesh { path: PathBuf, message: String },

    #[error("{path}: {source}")]
    Io { path: PathBuf, source: std::io::Error },

    #[error("{path}: {message}")]
    Output { path: PathBuf, message: String },

    #[error("unknown scene `{0}`: expected dragon, buddha, cornell, boxes, cornell-moving, or a path to an .obj or .obj.gz file")]
    UnknownScene(String),

    /// The viewer's window or its surface.
    #[error("the viewer's window: {0}")]
    Window(String),

    /// A line of a viewer script.
    #[error("{path}:{line}: {message}")]
    Script { path: PathBuf, line: usize, message: String },

    #[error("translating variant `{key}` to {format}: {message}")]
    Translate { key: String, format: String, message: String },
}

impl Error {
    /// A GPU-side failure of the tools (a readback, a frame without its buffers).
    pub fn gpu(message: impl Into<String>) -> Self {
        Error::Ssgi(ssgi::Error::Gpu(message.into()))
    }

    /// An invalid command-line or record value.
    pub fn invalid(field: &'static str, value: impl ToString, expected: impl Into<String>) -> Self {
        Error::Ssgi(ssgi::Error::InvalidConfig { field, value: value.to_string(), expected: expected.into() })
    }
}

pub type Result<T, E = Error> = std::result::Result<T, E>;
