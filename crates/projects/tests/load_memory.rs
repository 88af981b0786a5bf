//! Loading damaged or hostile project files stays within a memory bound: a counting allocator
//! records the peak bytes held while each file loads.

#![allow(unsafe_code)] // the counting allocator below

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use projects::{Project, load_bytes, to_bytes};
use proptest::prelude::*;

struct Counting;

static HELD: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

// SAFETY: every call forwards to the system allocator unchanged; only counters are added.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let held = HELD.fetch_add(layout.size(), Ordering::Relaxed) + layout.size();
        PEAK.fetch_max(held, Ordering::Relaxed);
        // SAFETY: the caller's contract is passed on.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        HELD.fetch_sub(layout.size(), Ordering::Relaxed);
        // SAFETY: the caller's contract is passed on.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// Peak bytes allocated beyond what was held before, while `work` ran. Tests in this file run
/// one at a time (a lock), so the counters see only their own work.
fn peak_during(work: impl FnOnce()) -> usize {
    static LOCK: std::sync::Mutex<()> = std::sync::Mutex::new(());
    let _guard = LOCK.lock().unwrap_or_else(|e| e.into_inner());
    let before = HELD.load(Ordering::Relaxed);
    PEAK.store(before, Ordering::Relaxed);
    work();
    PEAK.load(Ordering::Relaxed).saturating_sub(before)
}

/// Bytes a load may use for a file of `len` bytes: the decoded layers can be at most deflate's
/// ratio times the file, plus working memory.
fn bound(len: usize) -> usize {
    (64 << 20) + len * 1032 * 2
}

fn stored_zip(members: &[(&str, &[u8])]) -> Vec<u8> {
    use std::io::Write;
    let mut writer = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let options = zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Stored);
    for (name, bytes) in members {
        writer.start_file(*name, options).unwrap();
        writer.write_all(bytes).unwrap();
    }
    writer.finish().unwrap().into_inner()
}

#[test]
fn a_tiny_file_declaring_a_huge_layer_is_refused_without_reserving_it() {
    let good = Project::new(profile_painter::demo::vase(16, 16).unwrap(), None);
    let json = serde_json::json!({
        "format": "revbump-project", "version": 1,
        "params": good.params, "camera": good.camera, "light": good.light, "quality": good.quality,
        "profile": { "file": "profile.png", "width": 16384, "height": 16384 },
        "height_map": null
    });
    // A well-formed start of a 16384 × 16384 grey16 PNG: header and a first image-data chunk
    // holding the first rows (a stored zlib block of zeros), then the file ends.
    let mut png = png_header(16384, 16384);
    png.extend(chunk(b"IDAT", &zlib_stored(&[0u8; 4096])));
    let file = stored_zip(&[("project.json", json.to_string().as_bytes()), ("profile.png", &png)]);
    let mut result = None;
    let peak = peak_during(|| result = Some(load_bytes(&file)));
    assert!(result.unwrap().is_err());
    assert!(peak < 16 << 20, "loading a {}-byte file reserved {peak} bytes", file.len());
}

/// The signature and IHDR chunk of a 16-bit grey PNG of the given size.
fn png_header(width: u32, height: u32) -> Vec<u8> {
    let mut out = vec![0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a];
    let mut ihdr = Vec::new();
    ihdr.extend_from_slice(&width.to_be_bytes());
    ihdr.extend_from_slice(&height.to_be_bytes());
    ihdr.extend_from_slice(&[16, 0, 0, 0, 0]);
    out.extend_from_slice(&(ihdr.len() as u32).to_be_bytes());
    let mut chunk = b"IHDR".to_vec();
    chunk.extend_from_slice(&ihdr);
    out.extend_from_slice(&chunk);
    out.extend_from_slice(&crc32(&chunk).to_be_bytes());
    out
}

/// A PNG chunk: length, type, data, CRC.
fn chunk(kind: &[u8; 4], data: &[u8]) -> Vec<u8> {
    let mut body = kind.to_vec();
    body.extend_from_slice(data);
    let mut out = (data.len() as u32).to_be_bytes().to_vec();
    out.extend_from_slice(&body);
    out.extend_from_slice(&crc32(&body).to_be_bytes());
    out
}

/// `data` as a zlib stream of one stored (uncompressed) deflate block.
fn zlib_stored(data: &[u8]) -> Vec<u8> {
    let mut out = vec![0x78, 0x01, 0x01];
    let len = data.len() as u16;
    out.extend_from_slice(&len.to_le_bytes());
    out.extend_from_slice(&(!len).to_le_bytes());
    out.extend_from_slice(data);
    let (mut a, mut b) = (1u32, 0u32);
    for &byte in data {
        a = (a + byte as u32) % 65521;
        b = (b + a) % 65521;
    }
    out.extend_from_slice(&((b << 16) | a).to_be_bytes());
    out
}

fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = 0xffff_ffffu32;
    for &b in bytes {
        crc ^= b as u32;
        for _ in 0..8 {
            crc = if crc & 1 != 0 { (crc >> 1) ^ 0xedb8_8320 } else { crc >> 1 };
        }
    }
    !crc
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Mutated valid files never panic and never hold more than the bound while loading.
    #[test]
    fn mutated_files_load_within_the_memory_bound(
        cut in 0.0f64..1.0,
        flips in proptest::collection::vec((0.0f64..1.0, any::<u8>()), 0..16),
    ) {
        let good = to_bytes(&Project::new(profile_painter::demo::vase(48, 64).unwrap(), None)).unwrap();
        let mut bytes = good[..((good.len() as f64 * cut) as usize).max(1)].to_vec();
        for (position, value) in flips {
            let index = ((bytes.len() - 1) as f64 * position) as usize;
            bytes[index] ^= value;
        }
        let peak = peak_during(|| { let _ = load_bytes(&bytes); });
        prop_assert!(peak < bound(bytes.len()), "{peak} bytes for a {}-byte file", bytes.len());
    }
}
