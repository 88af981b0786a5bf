//! Why a project could not be loaded or saved, in sentences a user understands.

use std::path::PathBuf;

/// A project load or save failure.
#[derive(Debug, thiserror::Error)]
pub enum ProjectError {
    /// The file could not be read or written.
    #[error("could not {action} {}: {error}", path.display())]
    Io {
        /// "read", "write", …
        action: &'static str,
        /// The file concerned.
        path: PathBuf,
        /// The system's reason.
        error: std::io::Error,
    },
    /// The file is larger than any revbump project can be.
    #[error("the file is {size} bytes, larger than any revbump project ({limit} bytes at most)")]
    FileTooLarge {
        /// The file's size.
        size: u64,
        /// The limit.
        limit: u64,
    },
    /// The bytes are not a zip archive (or a badly damaged one).
    #[error("this is not a revbump project file (not a readable zip archive): {0}")]
    NotAZip(String),
    /// A required member is absent.
    #[error("the project file is incomplete: it has no {0}")]
    MissingMember(&'static str),
    /// The archive has more members than any revbump project.
    #[error("the project file holds {0} entries, more than a revbump project ever has")]
    TooManyMembers(usize),
    /// A member is larger than allowed (a damaged file or a zip bomb).
    #[error("{member} is {size} bytes uncompressed, over the limit of {limit}")]
    MemberTooLarge {
        /// The member's name.
        member: String,
        /// Its (declared or actual) uncompressed size.
        size: u64,
        /// The limit.
        limit: u64,
    },
    /// A member could not be decompressed.
    #[error("{member} in the project file is damaged: {reason}")]
    DamagedMember {
        /// The member's name.
        member: String,
        /// What went wrong.
        reason: String,
    },
    /// `project.json` is not valid JSON of the expected shape.
    #[error("project.json is not valid: {0}")]
    BadJson(String),
    /// The format name is not revbump's.
    #[error("this file is a {found:?} file, not a revbump project")]
    WrongFormat {
        /// The format name found.
        found: String,
    },
    /// The file was written by a newer revbump.
    #[error(
        "this project was saved by a newer revbump (format version {found}; this revbump reads up to {supported}); update revbump to open it"
    )]
    NewerVersion {
        /// The version found.
        found: u32,
        /// The newest version this build reads.
        supported: u32,
    },
    /// The version number is not one revbump ever wrote.
    #[error("format version {0} is not a revbump project version")]
    UnknownVersion(u32),
    /// A relief generator is out of range.
    #[error("the project's relief is invalid: {0}")]
    BadRelief(String),
    /// A vector path is malformed.
    #[error("the project's paths are invalid: {0}")]
    BadPaths(String),
    /// A parameter is out of range.
    #[error("the project's settings are invalid: {0}")]
    BadParameter(#[from] renderer::SceneError),
    /// A layer image is unreadable or does not match its declaration.
    #[error("the {layer} layer is unreadable: {reason}")]
    BadLayer {
        /// "profile" or "height map".
        layer: &'static str,
        /// What went wrong.
        reason: String,
    },
    /// Encoding a layer for saving failed.
    #[error("could not encode the {layer} layer: {reason}")]
    Encode {
        /// "profile" or "height map".
        layer: &'static str,
        /// What went wrong.
        reason: String,
    },
}
