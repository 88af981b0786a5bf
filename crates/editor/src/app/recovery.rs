//! Autosave while editing, and the offer to recover after a crash.
//!
//! Every [`AUTOSAVE_INTERVAL`] with unsaved changes, the project is written (atomically, on a
//! background thread) to a recovery slot in the app's data folder, one slot per project file
//! (and one for untitled work), with a small JSON note of which file it belongs to. A clean
//! save, or discarding the changes, empties the slot. A slot still there when the editor opens
//! that project again means the last session ended without saving: the editor offers it back.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant, SystemTime};

use projects::Project;
use serde::{Deserialize, Serialize};

/// How often unsaved work is written to the recovery slot.
pub const AUTOSAVE_INTERVAL: Duration = Duration::from_secs(30);

/// What the note beside a recovery file says.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RecoveryNote {
    /// The project file the work belongs to (`None`: untitled).
    pub project: Option<PathBuf>,
    /// When it was written, seconds since the Unix epoch.
    pub saved_at_unix_s: u64,
}

/// Recovered work found when the editor opened.
#[derive(Clone, Debug)]
pub struct RecoveryOffer {
    /// The recovery file.
    pub file: PathBuf,
    /// Its note.
    pub note: RecoveryNote,
}

/// The autosave state of one editor.
pub struct Autosave {
    /// The recovery folder (`None`: autosave off, e.g. no data folder).
    dir: Option<PathBuf>,
    last: Instant,
    /// The edit count written by the last autosave.
    written_edits: Option<u64>,
    writing: Option<std::thread::JoinHandle<Result<(), String>>>,
    /// The last autosave failure, for the status bar.
    pub error: Option<String>,
}

/// A stable 64-bit FNV-1a hash (slot names must not change between builds).
fn fnv1a(text: &str) -> u64 {
    text.bytes().fold(0xcbf2_9ce4_8422_2325, |hash, byte| (hash ^ byte as u64).wrapping_mul(0x0100_0000_01b3))
}

/// The recovery file and note of `project` in `dir`.
pub fn slot(dir: &Path, project: Option<&Path>) -> (PathBuf, PathBuf) {
    let name = match project {
        Some(path) => {
            let absolute = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
            format!("{:016x}", fnv1a(&absolute.to_string_lossy()))
        }
        None => "untitled".to_owned(),
    };
    (dir.join(format!("{name}.revbump")), dir.join(format!("{name}.json")))
}

impl Autosave {
    /// Autosave into `dir` (created when first needed).
    pub fn new(dir: Option<PathBuf>) -> Self {
        Self { dir, last: Instant::now(), written_edits: None, writing: None, error: None }
    }

    /// The recovery slot's work for `project`, if a previous session left some.
    pub fn offer(&self, project: Option<&Path>) -> Option<RecoveryOffer> {
        let (file, note) = slot(self.dir.as_deref()?, project);
        let note: RecoveryNote = serde_json::from_slice(&std::fs::read(note).ok()?).ok()?;
        file.exists().then_some(RecoveryOffer { file, note })
    }

    /// Whether an autosave of revision `edits` (0: nothing unsaved) is due now (`force`: never
    /// mind the interval). Also collects the result of the previous write.
    pub fn due(&mut self, edits: u64, force: bool) -> bool {
        if let Some(writing) = self.writing.take_if(|w| w.is_finished()) {
            self.error = writing.join().unwrap_or_else(|_| Err("the autosave thread failed".into())).err();
        }
        let interval_passed = force || self.last.elapsed() >= AUTOSAVE_INTERVAL;
        self.dir.is_some()
            && edits != 0
            && self.written_edits != Some(edits)
            && interval_passed
            && self.writing.is_none()
    }

    /// Writes `project` (revision `edits`, belonging to `path`) to its slot on a thread.
    pub fn write(&mut self, project: Project, path: Option<&Path>, edits: u64) {
        let Some(dir) = self.dir.clone() else { return };
        self.last = Instant::now();
        self.written_edits = Some(edits);
        let (file, note_file) = slot(&dir, path);
        let note = RecoveryNote {
            project: path.map(Path::to_path_buf),
            saved_at_unix_s: SystemTime::now()
                .duration_since(SystemTime::UNIX_EPOCH)
                .map_or(0, |d| d.as_secs()),
        };
        self.writing = Some(std::thread::spawn(move || {
            std::fs::create_dir_all(&dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
            projects::save(&project, &file).map_err(|e| e.to_string())?;
            let json = serde_json::to_vec(&note).map_err(|e| e.to_string())?;
            projects::write_files_atomically(&[(&note_file, &json)]).map_err(|e| e.to_string())
        }));
    }

    /// Waits for a write in progress (tests; closing).
    pub fn finish(&mut self) {
        if let Some(writing) = self.writing.take() {
            self.error = writing.join().unwrap_or_else(|_| Err("the autosave thread failed".into())).err();
        }
    }

    /// Empties the slot of `project` (after a save, or when the changes are discarded).
    pub fn clear(&mut self, project: Option<&Path>) {
        self.finish();
        self.written_edits = None;
        if let Some(dir) = &self.dir {
            let (file, note) = slot(dir, project);
            let _ = std::fs::remove_file(file);
            let _ = std::fs::remove_file(note);
        }
    }
}
