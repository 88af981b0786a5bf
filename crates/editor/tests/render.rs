//! `revbump render` end to end (CONTRACT §3): PNG + AOV output, flags overriding the project,
//! both backends, and clear one-line failures that write nothing.

use std::process::Command;

fn revbump() -> Command {
    Command::new(env!("CARGO_BIN_EXE_revbump"))
}

fn example_project() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/vase.revbump")
}

/// Parses a `.npy` written by revbump: (shape, data).
fn read_npy(bytes: &[u8]) -> (Vec<usize>, Vec<f32>) {
    assert_eq!(&bytes[..8], b"\x93NUMPY\x01\x00", "npy 1.0 magic");
    let header_len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    let header = std::str::from_utf8(&bytes[10..10 + header_len]).unwrap();
    assert!(header.contains("'descr': '<f4'") && header.contains("'fortran_order': False"), "{header}");
    let shape_text = &header[header.find("'shape': (").unwrap() + 10..];
    let shape: Vec<usize> = shape_text[..shape_text.find(')').unwrap()]
        .split(',')
        .filter_map(|s| s.trim().parse().ok())
        .collect();
    let data =
        bytes[10 + header_len..].chunks_exact(4).map(|c| f32::from_le_bytes(c.try_into().unwrap())).collect();
    (shape, data)
}

fn render(args: &[&str], out: &std::path::Path, aov: &std::path::Path) -> std::process::Output {
    revbump()
        .arg("render")
        .arg(example_project())
        .arg("--out")
        .arg(out)
        .arg("--aov")
        .arg(aov)
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn render_writes_png_and_aov_on_both_backends() {
    let dir = tempfile::tempdir().unwrap();
    let mut hits = Vec::new();
    for backend in ["cpu", "gpu"] {
        let (out, aov) =
            (dir.path().join(format!("{backend}.png")), dir.path().join(format!("{backend}.npy")));
        let output = render(&["--size", "96x64", "--backend", backend], &out, &aov);
        assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
        let png = image::open(&out).unwrap();
        assert_eq!((png.width(), png.height()), (96, 64));
        let (shape, data) = read_npy(&std::fs::read(&aov).unwrap());
        assert_eq!(shape, [64, 96, 8]);
        let pixels: Vec<&[f32]> = data.chunks_exact(8).collect();
        let hit: Vec<&&[f32]> = pixels.iter().filter(|p| p[0] == 1.0).collect();
        assert!(hit.len() > 500, "{backend}: {} hits", hit.len());
        for p in &hit {
            let n = (p[4] * p[4] + p[5] * p[5] + p[6] * p[6]).sqrt();
            assert!((n - 1.0).abs() < 1e-4 && p[7] >= 1.0);
        }
        for p in pixels.iter().filter(|p| p[0] == 0.0) {
            assert!(p[1..7].iter().all(|&v| v == 0.0), "misses hold zeros but steps");
        }
        hits.push(hit.len());
    }
    let cpu = hits[0] as f64;
    assert!((hits[1] as f64 - cpu).abs() <= 0.005 * cpu, "GPU and CPU hit counts {hits:?}");
}

#[test]
fn flags_override_the_project_for_one_run() {
    let dir = tempfile::tempdir().unwrap();
    let count = |args: &[&str]| {
        let (out, aov) = (dir.path().join("o.png"), dir.path().join("o.npy"));
        let output = render(&[&["--size", "80x60", "--backend", "cpu"], args].concat(), &out, &aov);
        assert!(output.status.success(), "{args:?}: {}", String::from_utf8_lossy(&output.stderr));
        let (_, data) = read_npy(&std::fs::read(&aov).unwrap());
        data.chunks_exact(8).filter(|p| p[0] == 1.0).count()
    };
    let camera = ["--camera", "0,0.75,6,0,0.75,0,30"];
    let basic = count(&camera);
    let extended = count(&[&camera[..], &["--e", "0.1"]].concat());
    let beveled = count(&[&camera[..], &["--b", "0.5", "--c", "inf"]].concat());
    let repeated = count(&[&camera[..], &["--repeat", "3,1"]].concat());
    let starved = count(&[&camera[..], &["--iterations", "2", "--refine", "0"]].concat());
    assert!(extended > basic && beveled > basic, "{basic} {extended} {beveled}");
    assert!(repeated > basic, "{basic} {repeated}");
    assert!(starved < basic, "{basic} {starved}");
    // The project itself is unchanged.
    assert_eq!(projects::load(&example_project()).unwrap().params, projects::Project::example().params);
}

#[test]
fn bad_render_input_is_one_sentence_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let (out, aov) = (dir.path().join("x.png"), dir.path().join("x.npy"));
    let garbage = dir.path().join("garbage.revbump");
    std::fs::write(&garbage, "not a zip").unwrap();
    for (args, expected) in [
        (vec!["--e", "-1"], "extension e must be between"),
        (vec!["--b", "nan"], "bevel slope b must be a finite number"),
        (vec!["--iterations", "0"], "iterations must be between"),
        (vec!["--repeat", "0,2"], "repeat nx must be between"),
        (vec!["--size", "0x10"], "each side must be"),
        (vec!["--camera", "1,2,3"], "needs 7 numbers"),
        (vec!["--camera", "0,1,0,0,1,0,40"], "eye and target are the same point"),
    ] {
        let output = render(&args, &out, &aov);
        assert!(!output.status.success(), "{args:?}");
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(stderr.contains(expected), "{args:?}: {stderr}");
        assert!(!out.exists() && !aov.exists(), "nothing written");
    }
    let output = revbump().arg("render").arg(&garbage).arg("--out").arg(&out).output().unwrap();
    assert!(!output.status.success());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("not a revbump project"), "{stderr}");
    assert_eq!(stderr.trim_end().lines().count(), 1, "one line: {stderr}");
    let missing_folder = dir.path().join("no/such/x.png");
    let output =
        revbump().arg("render").arg(example_project()).arg("--out").arg(&missing_folder).output().unwrap();
    assert!(String::from_utf8_lossy(&output.stderr).contains("does not exist"));
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1, "only the garbage file: no temporaries");
}

#[test]
fn gpu_backend_without_adapter_says_so_and_renders_on_the_cpu() {
    let dir = tempfile::tempdir().unwrap();
    let (out, aov) = (dir.path().join("x.png"), dir.path().join("x.npy"));
    // A backend this build has no driver for: no adapter at all.
    let output = revbump()
        .env("WGPU_BACKEND", "metal")
        .arg("render")
        .arg(example_project())
        .args(["--out"])
        .arg(&out)
        .arg("--aov")
        .arg(&aov)
        .args(["--size", "64x48", "--backend", "gpu"])
        .output()
        .unwrap();
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("GPU backend is unavailable") && stderr.contains("CPU"), "{stderr}");
    assert!(String::from_utf8_lossy(&output.stdout).contains("on the CPU"));
    assert!(out.exists() && aov.exists());
}

/// Whether any hit pixel of an AOV (`[h, w, 8]`, channel 0 the hit flag) touches the border.
fn hits_touch_the_border(shape: &[usize], data: &[f32]) -> (bool, usize) {
    let (height, width) = (shape[0], shape[1]);
    let hit = |row: usize, col: usize| data[(row * width + col) * 8] > 0.5;
    let hits =
        (0..height).flat_map(|row| (0..width).map(move |col| (row, col))).filter(|&(r, c)| hit(r, c)).count();
    let border = (0..width).any(|col| hit(0, col) || hit(height - 1, col))
        || (0..height).any(|row| hit(row, 0) || hit(row, width - 1));
    (border, hits)
}

#[test]
fn fit_frames_the_whole_solid_where_the_project_camera_does_not() {
    let dir = tempfile::tempdir().unwrap();
    let (out, aov) = (dir.path().join("o.png"), dir.path().join("o.npy"));
    let args = ["--size", "120x90", "--backend", "cpu", "--e", "0.8"];
    let output = render(&args, &out, &aov);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let (shape, data) = read_npy(&std::fs::read(&aov).unwrap());
    let (border, _) = hits_touch_the_border(&shape, &data);
    assert!(border, "the project's camera was expected to cut the e = 0.8 solid");
    let output = render(&[&args[..], &["--fit"]].concat(), &out, &aov);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(stdout.contains("camera fitted: --camera "), "{stdout}");
    let (shape, data) = read_npy(&std::fs::read(&aov).unwrap());
    let (border, hits) = hits_touch_the_border(&shape, &data);
    assert!(!border, "the fitted solid touches the picture's border");
    assert!(hits * 5 > 120 * 90, "the fitted solid covers only {hits} of {} pixels", 120 * 90);
}
