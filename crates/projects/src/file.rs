//! The `.revbump` container: reading with limits checked before allocating, writing atomically.

use std::io::{Cursor, Read, Write};
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};

use profile_painter::{HeightMap, Profile};
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, ZipArchive, ZipWriter};

use crate::project_json::{LayerEntry, ProjectJson, ReferenceJson, VersionProbe};
use crate::{Project, ProjectError, ReferenceImage};

/// The format name in `project.json`.
pub const FORMAT_NAME: &str = "revbump-project";

/// The format version this build writes, and the newest it reads.
pub const CURRENT_VERSION: u32 = 3;

/// Most members a project archive may hold (it has three at most today).
pub const MAX_MEMBERS: usize = 16;

/// Largest uncompressed `project.json`, bytes.
const MAX_MANIFEST_BYTES: u64 = 1 << 20;

/// Largest uncompressed PNG layer, bytes (a 16384² 16-bit layer compresses to well under this).
pub const MAX_LAYER_BYTES: u64 = 1 << 30;

/// Largest project file, bytes: two layers at their limit and `project.json`.
pub const MAX_FILE_BYTES: u64 = 2 * MAX_LAYER_BYTES + MAX_MANIFEST_BYTES;

/// Most bytes reserved ahead of reading a member, whatever its header claims.
const MAX_PREALLOCATION: u64 = 64 << 20;

const MANIFEST: &str = "project.json";
const PROFILE: &str = "profile.png";
const HEIGHT: &str = "height.png";
const REFERENCE: &str = "reference.png";

/// The steps from each older format version to the next: `MIGRATIONS[k]` turns the
/// `project.json` of version k + 1 into version k + 2. A format change adds its step here,
/// bumps [`CURRENT_VERSION`], and keeps a file of the old version under `tests/fixtures/` that
/// must go on loading.
const MIGRATIONS: [fn(serde_json::Value) -> Result<serde_json::Value, ProjectError>; 2] =
    [version_1_to_2, version_2_to_3];

/// Version 2 adds the object's real height; a version 1 project is unitless.
fn version_1_to_2(mut value: serde_json::Value) -> Result<serde_json::Value, ProjectError> {
    let object =
        value.as_object_mut().ok_or_else(|| ProjectError::BadJson("it is not a JSON object".into()))?;
    object.insert("real_height_m".into(), serde_json::Value::Null);
    Ok(value)
}

/// Version 3 adds the vector paths, the reference image, the relief generators and the
/// material; a version 2 project has none of the first three and the default material (the grey
/// version 2 drew).
fn version_2_to_3(mut value: serde_json::Value) -> Result<serde_json::Value, ProjectError> {
    let object =
        value.as_object_mut().ok_or_else(|| ProjectError::BadJson("it is not a JSON object".into()))?;
    object.insert("paths".into(), serde_json::Value::Array(Vec::new()));
    object.insert("reference".into(), serde_json::Value::Null);
    object.insert("relief".into(), serde_json::Value::Array(Vec::new()));
    let material = serde_json::to_value(renderer::Material::default())
        .map_err(|e| ProjectError::BadJson(e.to_string()))?;
    object.insert("material".into(), material);
    Ok(value)
}

/// `project.json` of format `version` brought to [`CURRENT_VERSION`].
fn migrate(version: u32, mut value: serde_json::Value) -> Result<serde_json::Value, ProjectError> {
    for step in MIGRATIONS.iter().skip(version.saturating_sub(1) as usize) {
        value = step(value)?;
    }
    if let Some(object) = value.as_object_mut() {
        object.insert("version".into(), CURRENT_VERSION.into());
    }
    Ok(value)
}

/// Serializes a project into the bytes of a `.revbump` file.
pub fn to_bytes(project: &Project) -> Result<Vec<u8>, ProjectError> {
    project.validate()?;
    let encode = |layer: &'static str, result: Result<Vec<u8>, profile_painter::ProfileError>| {
        result.map_err(|e| ProjectError::Encode { layer, reason: e.to_string() })
    };
    let profile_png = encode("profile", project.profile.to_png_bytes())?;
    let height_png =
        project.height_map.as_ref().map(|h| encode("height map", h.to_png_bytes())).transpose()?;
    let json = ProjectJson {
        format: FORMAT_NAME.to_owned(),
        version: CURRENT_VERSION,
        params: project.params,
        camera: project.camera,
        light: project.light,
        material: project.material,
        quality: project.quality,
        profile: LayerEntry {
            file: PROFILE.to_owned(),
            width: project.profile.width(),
            height: project.profile.height(),
        },
        height_map: project.height_map.as_ref().map(|h| LayerEntry {
            file: HEIGHT.to_owned(),
            width: h.width(),
            height: h.height(),
        }),
        real_height_m: project.real_height_m,
        paths: project.paths.iter().map(Into::into).collect(),
        relief: project.relief.iter().map(Into::into).collect(),
        reference: project.reference.as_ref().map(|r| ReferenceJson {
            image: LayerEntry {
                file: REFERENCE.to_owned(),
                width: r.image.width(),
                height: r.image.height(),
            },
            origin: r.origin,
            width: r.width,
            opacity: r.opacity,
        }),
    };
    let json = serde_json::to_vec_pretty(&json).map_err(|e| ProjectError::BadJson(e.to_string()))?;

    let zip_error =
        |e: zip::result::ZipError| ProjectError::Encode { layer: "archive", reason: e.to_string() };
    let mut writer = ZipWriter::new(Cursor::new(Vec::new()));
    // PNG is already compressed: store it; deflate the JSON.
    let deflated = SimpleFileOptions::default().compression_method(CompressionMethod::Deflated);
    let stored = SimpleFileOptions::default().compression_method(CompressionMethod::Stored).large_file(true);
    writer.start_file(MANIFEST, deflated).map_err(zip_error)?;
    writer.write_all(&json).map_err(|e| zip_error(e.into()))?;
    writer.start_file(PROFILE, stored).map_err(zip_error)?;
    writer.write_all(&profile_png).map_err(|e| zip_error(e.into()))?;
    if let Some(png) = height_png {
        writer.start_file(HEIGHT, stored).map_err(zip_error)?;
        writer.write_all(&png).map_err(|e| zip_error(e.into()))?;
    }
    if let Some(reference) = &project.reference {
        writer.start_file(REFERENCE, stored).map_err(zip_error)?;
        writer.write_all(&reference.to_png_bytes()?).map_err(|e| zip_error(e.into()))?;
    }
    Ok(writer.finish().map_err(zip_error)?.into_inner())
}

/// Saves atomically: the bytes go to a temporary file beside `path`, are flushed to disk, and
/// the temporary file is renamed over `path`. A crash at any moment leaves either the old file
/// or the new one, complete.
pub fn save(project: &Project, path: &Path) -> Result<(), ProjectError> {
    let bytes = to_bytes(project)?;
    write_files_atomically(&[(path, &bytes)]).map_err(|error| ProjectError::Io {
        action: "write",
        path: path.to_owned(),
        error,
    })
}

/// Writes several files so that none is ever seen half-written: every file's bytes go to a
/// temporary file beside it and are flushed to disk first; only when all are written are they
/// renamed into place. On an error no temporary file is left and no target is touched (unless
/// the error strikes between two renames).
pub fn write_files_atomically(files: &[(&Path, &[u8])]) -> std::io::Result<()> {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let mut temporaries = Vec::with_capacity(files.len());
    let result = (|| -> std::io::Result<()> {
        for (path, bytes) in files {
            let directory = match path.parent() {
                Some(parent) if !parent.as_os_str().is_empty() => parent,
                _ => Path::new("."),
            };
            let name = path.file_name().ok_or_else(|| {
                std::io::Error::new(
                    std::io::ErrorKind::InvalidInput,
                    format!("{} names no file", path.display()),
                )
            })?;
            let temporary = directory.join(format!(
                ".{}.{}-{}.tmp",
                name.to_string_lossy(),
                std::process::id(),
                COUNTER.fetch_add(1, Ordering::Relaxed)
            ));
            let mut file = std::fs::File::create(&temporary)?;
            temporaries.push((temporary, *path, directory));
            file.write_all(bytes)?;
            file.sync_all()?;
        }
        for (temporary, path, directory) in &temporaries {
            std::fs::rename(temporary, path)?;
            // Make the rename itself durable; not every platform can open a directory.
            if let Ok(dir) = std::fs::File::open(directory) {
                let _ = dir.sync_all();
            }
        }
        Ok(())
    })();
    if result.is_err() {
        for (temporary, _, _) in &temporaries {
            let _ = std::fs::remove_file(temporary);
        }
    }
    result
}

/// Loads a `.revbump` file.
pub fn load(path: &Path) -> Result<Project, ProjectError> {
    let io_error = |error| ProjectError::Io { action: "read", path: path.to_owned(), error };
    let size = std::fs::metadata(path).map_err(io_error)?.len();
    if size > MAX_FILE_BYTES {
        return Err(ProjectError::FileTooLarge { size, limit: MAX_FILE_BYTES });
    }
    let mut bytes = Vec::with_capacity(size as usize);
    std::fs::File::open(path)
        .and_then(|file| file.take(MAX_FILE_BYTES + 1).read_to_end(&mut bytes))
        .map_err(io_error)?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(ProjectError::FileTooLarge { size: bytes.len() as u64, limit: MAX_FILE_BYTES });
    }
    load_bytes(&bytes)
}

/// Reads one member fully, refusing more than `limit` bytes whatever its header claims.
fn read_member(
    archive: &mut ZipArchive<Cursor<&[u8]>>,
    name: &'static str,
    limit: u64,
) -> Result<Option<Vec<u8>>, ProjectError> {
    let mut member = match archive.by_name(name) {
        Ok(member) => member,
        Err(zip::result::ZipError::FileNotFound) => return Ok(None),
        Err(e) => return Err(ProjectError::DamagedMember { member: name.to_owned(), reason: e.to_string() }),
    };
    if member.size() > limit {
        return Err(ProjectError::MemberTooLarge { member: name.to_owned(), size: member.size(), limit });
    }
    let mut bytes = Vec::with_capacity(member.size().min(MAX_PREALLOCATION) as usize);
    (&mut member)
        .take(limit + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| ProjectError::DamagedMember { member: name.to_owned(), reason: e.to_string() })?;
    if bytes.len() as u64 > limit {
        return Err(ProjectError::MemberTooLarge {
            member: name.to_owned(),
            size: bytes.len() as u64,
            limit,
        });
    }
    Ok(Some(bytes))
}

/// Loads a project from the bytes of a `.revbump` file.
pub fn load_bytes(bytes: &[u8]) -> Result<Project, ProjectError> {
    let mut archive =
        ZipArchive::new(Cursor::new(bytes)).map_err(|e| ProjectError::NotAZip(e.to_string()))?;
    if archive.len() > MAX_MEMBERS {
        return Err(ProjectError::TooManyMembers(archive.len()));
    }
    let json = read_member(&mut archive, MANIFEST, MAX_MANIFEST_BYTES)?
        .ok_or(ProjectError::MissingMember(MANIFEST))?;
    let probe: VersionProbe =
        serde_json::from_slice(&json).map_err(|e| ProjectError::BadJson(e.to_string()))?;
    if probe.format != FORMAT_NAME {
        return Err(ProjectError::WrongFormat { found: probe.format });
    }
    if probe.version > CURRENT_VERSION {
        return Err(ProjectError::NewerVersion { found: probe.version, supported: CURRENT_VERSION });
    }
    if probe.version == 0 {
        return Err(ProjectError::UnknownVersion(probe.version));
    }
    let value: serde_json::Value =
        serde_json::from_slice(&json).map_err(|e| ProjectError::BadJson(e.to_string()))?;
    let document: ProjectJson = serde_json::from_value(migrate(probe.version, value)?)
        .map_err(|e| ProjectError::BadJson(e.to_string()))?;

    let profile = read_layer(&mut archive, "profile", PROFILE, &document.profile, Profile::from_image_bytes)?;
    let height_map = match &document.height_map {
        Some(entry) => {
            Some(read_layer(&mut archive, "height map", HEIGHT, entry, HeightMap::from_image_bytes)?)
        }
        None => None,
    };
    let project = Project {
        profile,
        height_map,
        params: document.params,
        camera: document.camera,
        light: document.light,
        material: document.material,
        quality: document.quality,
        real_height_m: document.real_height_m,
        paths: document.paths.iter().map(Into::into).collect(),
        relief: document.relief.iter().map(Into::into).collect(),
        reference: match &document.reference {
            Some(placed) => {
                let mut reference =
                    read_layer(&mut archive, "reference image", REFERENCE, &placed.image, |bytes| {
                        ReferenceImage::from_image_bytes(bytes).map_err(|e| match e {
                            ProjectError::BadLayer { reason, .. } => reason,
                            other => other.to_string(),
                        })
                    })?;
                reference.origin = placed.origin;
                reference.width = placed.width;
                reference.opacity = placed.opacity;
                Some(reference)
            }
            None => None,
        },
    };
    project.validate()?;
    Ok(project)
}

fn read_layer<T, E: std::fmt::Display>(
    archive: &mut ZipArchive<Cursor<&[u8]>>,
    layer: &'static str,
    member: &'static str,
    entry: &LayerEntry,
    decode: impl Fn(&[u8]) -> Result<T, E>,
) -> Result<T, ProjectError> {
    let bad = |reason: String| ProjectError::BadLayer { layer, reason };
    if entry.file != member {
        return Err(bad(format!("it must be stored as {member:?}, not {:?}", entry.file)));
    }
    // Sizes are checked again by `decode`: a reference image has its own limit.
    profile_painter::profile::check_size(entry.width, entry.height).map_err(|e| bad(e.to_string()))?;
    let bytes = read_member(archive, member, MAX_LAYER_BYTES)?.ok_or(ProjectError::MissingMember(member))?;
    // Compare the header with the declaration before decoding any pixel.
    let (width, height) = profile_painter::image_io::dimensions(&bytes).map_err(|e| bad(e.to_string()))?;
    if (width, height) != (entry.width, entry.height) {
        return Err(bad(format!(
            "it is {width} × {height} pixels, but project.json says {} × {}",
            entry.width, entry.height
        )));
    }
    decode(&bytes).map_err(|e| bad(e.to_string()))
}
