//! The revbump project as a file (CONTRACT §4): one zip holding `project.json` (format name,
//! version, parameters, camera, light, quality) and 16-bit grey PNG layers (`profile.png`,
//! optional `height.png`). Saving is atomic; loading validates everything and fails with a
//! typed error, never a panic. [`export`] turns a project into files for engines.

mod error;
pub mod examples;
pub mod export;
mod file;
mod project;
mod project_json;
mod reference;

pub use error::ProjectError;
pub use file::{
    CURRENT_VERSION, FORMAT_NAME, MAX_LAYER_BYTES, MAX_MEMBERS, load, load_bytes, save, to_bytes,
    write_files_atomically,
};
pub use project::{MAX_REAL_HEIGHT_M, Project, metres_per_unit};
pub use reference::{MAX_REFERENCE_SIDE, ReferenceImage};
