//! A real browser for the tests: a static file server on 127.0.0.1 and headless Chromium
//! (Debian's `chromium-headless-shell`, WebGL 2 from SwiftShader) pointed at it. Pages post
//! their results back with `fetch('/result/NAME', { method: 'POST', body })`; a page that posts
//! `done` ends the run, one that posts `error` fails it.
//!
//! What the tests need is installed by `bash .ci/run`: Chromium from Debian and `three` from npm
//! (`crates/tests/browser/package.json`, pinned by its lock file). Without them the tests fail
//! with the command to run; they are never skipped.

use std::collections::HashMap;
use std::io::{BufRead, BufReader, Read, Write};
use std::net::{TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::{Arc, Condvar, Mutex};
use std::time::{Duration, Instant};

/// The folder with the browser tests' `package.json`, scripts and `node_modules`.
pub fn browser_folder() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("browser")
}

/// The installed `three` package, or a panic saying how to install it.
pub fn three_package() -> PathBuf {
    let three = browser_folder().join("node_modules/three");
    assert!(
        three.join("build/three.module.js").is_file(),
        "three.js is not installed for the browser tests: run `npm ci` in {} (bash .ci/run does)",
        browser_folder().display()
    );
    three
}

/// The Chromium binary: `REVBUMP_CHROMIUM`, else `chromium-headless-shell` or `chromium` on the
/// PATH, or a panic saying how to install it.
pub fn chromium() -> PathBuf {
    if let Some(path) = std::env::var_os("REVBUMP_CHROMIUM") {
        return PathBuf::from(path);
    }
    let path = std::env::var_os("PATH").unwrap_or_default();
    for name in ["chromium-headless-shell", "chromium"] {
        for dir in std::env::split_paths(&path) {
            if dir.join(name).is_file() {
                return dir.join(name);
            }
        }
    }
    panic!(
        "no headless Chromium for the browser tests: apt-get install chromium-headless-shell (bash .ci/run does)"
    );
}

/// What the server serves: URL prefix → folder, and generated files by exact path.
#[derive(Default)]
pub struct Site {
    /// `("/three/", folder)`: `/three/build/x.js` → `folder/build/x.js`.
    pub folders: Vec<(String, PathBuf)>,
    /// Exact paths with generated bodies.
    pub files: HashMap<String, Vec<u8>>,
    /// Text replacements applied to served files whose path ends with the key:
    /// `(path suffix, from, to)`.
    pub rewrites: Vec<(String, String, String)>,
}

#[derive(Default)]
struct Results {
    posted: HashMap<String, Vec<u8>>,
}

/// A running server and its results.
pub struct Server {
    /// `http://127.0.0.1:PORT`.
    pub origin: String,
    results: Arc<(Mutex<Results>, Condvar)>,
}

fn content_type(path: &str) -> &'static str {
    match path.rsplit('.').next() {
        Some("js") => "text/javascript",
        Some("html") => "text/html; charset=utf-8",
        Some("json") => "application/json",
        Some("png") => "image/png",
        _ => "application/octet-stream",
    }
}

fn respond(stream: &mut TcpStream, status: &str, kind: &str, body: &[u8]) {
    let head = format!(
        "HTTP/1.1 {status}\r\nContent-Type: {kind}\r\nContent-Length: {}\r\nCache-Control: no-store\r\nConnection: close\r\n\r\n",
        body.len()
    );
    let _ = stream.write_all(head.as_bytes());
    let _ = stream.write_all(body);
}

fn serve_one(stream: TcpStream, site: &Site, results: &(Mutex<Results>, Condvar)) -> std::io::Result<()> {
    let mut reader = BufReader::new(stream.try_clone()?);
    let mut request_line = String::new();
    reader.read_line(&mut request_line)?;
    let mut parts = request_line.split_whitespace();
    let (method, target) = (parts.next().unwrap_or(""), parts.next().unwrap_or("/"));
    let path = target.split('?').next().unwrap_or("/").to_owned();
    let mut length = 0usize;
    loop {
        let mut line = String::new();
        if reader.read_line(&mut line)? == 0 || line == "\r\n" {
            break;
        }
        if let Some((name, value)) = line.split_once(':')
            && name.eq_ignore_ascii_case("content-length")
        {
            length = value.trim().parse().unwrap_or(0);
        }
    }
    let mut stream = stream;
    if method == "POST" {
        let mut body = vec![0u8; length];
        reader.read_exact(&mut body)?;
        let name = path.trim_start_matches("/result/").to_owned();
        let (lock, signal) = results;
        let mut results = lock.lock().unwrap();
        match results.posted.get_mut(&name) {
            // Errors accumulate; other names keep their latest body.
            Some(previous) if name == "error" => {
                previous.extend_from_slice(b"\n");
                previous.extend_from_slice(&body);
            }
            _ => {
                results.posted.insert(name, body);
            }
        }
        signal.notify_all();
        respond(&mut stream, "200 OK", "text/plain", b"ok");
        return Ok(());
    }
    let body = site.files.get(&path).cloned().or_else(|| {
        site.folders.iter().find_map(|(prefix, folder)| {
            let relative = path.strip_prefix(prefix.as_str())?;
            if relative.split('/').any(|part| part == "..") {
                return None;
            }
            std::fs::read(folder.join(relative)).ok()
        })
    });
    match body {
        Some(mut body) => {
            for (suffix, from, to) in &site.rewrites {
                if path.ends_with(suffix.as_str()) {
                    body = String::from_utf8_lossy(&body).replace(from.as_str(), to).into_bytes();
                }
            }
            respond(&mut stream, "200 OK", content_type(&path), &body);
        }
        None => respond(&mut stream, "404 Not Found", "text/plain", b"not found"),
    }
    Ok(())
}

impl Server {
    /// Starts serving `site` on a free loopback port.
    pub fn start(site: Site) -> Self {
        let listener = TcpListener::bind("127.0.0.1:0").expect("a loopback port");
        let origin = format!("http://{}", listener.local_addr().unwrap());
        let results: Arc<(Mutex<Results>, Condvar)> = Arc::default();
        let shared = results.clone();
        let site = Arc::new(site);
        std::thread::spawn(move || {
            for stream in listener.incoming().flatten() {
                let (site, shared) = (site.clone(), shared.clone());
                std::thread::spawn(move || {
                    let _ = serve_one(stream, &site, &shared);
                });
            }
        });
        Self { origin, results }
    }

    /// Waits until `done` or `error` is posted, or `timeout` passes; returns every posted
    /// body, or an error naming what the page reported (or that it timed out).
    pub fn wait(&self, timeout: Duration) -> Result<HashMap<String, Vec<u8>>, String> {
        let deadline = Instant::now() + timeout;
        let (lock, signal) = &*self.results;
        let mut results = lock.lock().unwrap();
        loop {
            if let Some(error) = results.posted.get("error") {
                return Err(format!("the page reported: {}", String::from_utf8_lossy(error)));
            }
            if results.posted.contains_key("done") {
                return Ok(std::mem::take(&mut results.posted));
            }
            let now = Instant::now();
            if now >= deadline {
                let posted: Vec<&String> = results.posted.keys().collect();
                return Err(format!("timed out after {timeout:?}; posted so far: {posted:?}"));
            }
            results = signal.wait_timeout(results, deadline - now).unwrap().0;
        }
    }
}

/// A headless Chromium showing one page; ended (its whole process group) when dropped.
pub struct Browser {
    child: Child,
    _profile: tempfile::TempDir,
}

impl Browser {
    /// Opens `url` in a window of `size` CSS pixels. With `REVBUMP_BROWSER_LOG=FILE` the
    /// browser's log, console and WebGL messages included, goes to FILE.
    pub fn open(url: &str, size: [u32; 2]) -> Self {
        use std::os::unix::process::CommandExt;
        let profile = tempfile::tempdir().unwrap();
        let log = std::env::var_os("REVBUMP_BROWSER_LOG");
        let stderr = match &log {
            Some(path) => Stdio::from(std::fs::File::create(path).expect("the browser log file")),
            None => Stdio::null(),
        };
        let mut command = Command::new(chromium());
        if log.is_some() {
            command.args(["--enable-logging=stderr", "--v=0"]);
        }
        let child = command
            .args([
                "--headless",
                "--no-sandbox",
                "--use-angle=swiftshader",
                "--enable-unsafe-swiftshader",
                "--ignore-gpu-blocklist",
                "--no-first-run",
                "--disable-background-timer-throttling",
                "--disable-renderer-backgrounding",
                &format!("--window-size={},{}", size[0], size[1]),
                &format!("--user-data-dir={}", profile.path().display()),
                url,
            ])
            .stdout(Stdio::null())
            .stderr(stderr)
            .process_group(0)
            .spawn()
            .unwrap_or_else(|error| panic!("could not start {}: {error}", chromium().display()));
        Self { child, _profile: profile }
    }
}

impl Drop for Browser {
    fn drop(&mut self) {
        let group = format!("-{}", self.child.id());
        let _ = Command::new("kill").args(["-KILL", "--", &group]).status();
        let _ = self.child.wait();
    }
}
