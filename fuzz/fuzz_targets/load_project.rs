//! Any bytes given to the project loader: it must return a project or a typed error, never
//! panic, and stay within libFuzzer's memory limit (`-rss_limit_mb`).
#![no_main]

libfuzzer_sys::fuzz_target!(|bytes: &[u8]| {
    let _ = projects::load_bytes(bytes);
});
