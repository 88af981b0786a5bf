//! A saving process killed (SIGKILL) at random moments, 100 times: the project file on disk is
//! always the old project or the new one, complete (saves write a temporary file, flush it and
//! rename it over the old one).

use std::path::Path;
use std::process::Command;
use std::time::Instant;

use profile_painter::Profile;

fn write_png(path: &Path, profile: &Profile) {
    std::fs::write(path, profile.to_png_bytes().unwrap()).unwrap();
}

fn save_with_revbump(profile_png: &Path, out: &Path) -> std::process::Child {
    Command::new(env!("CARGO_BIN_EXE_revbump"))
        .args(["new", "--profile"])
        .arg(profile_png)
        .arg("--out")
        .arg(out)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap()
}

#[test]
fn a_killed_save_leaves_the_old_or_the_new_project_complete() {
    let dir = tempfile::tempdir().unwrap();
    let side = 384;
    let block = Profile::from_fn(side, side, |i, j| (i < side / 2 && j > side / 8) as u8 as f32).unwrap();
    let disc = Profile::from_fn(side, side, |i, j| {
        let (x, y) = (i as f32 + 0.5, j as f32 - side as f32 / 2.0);
        ((side as f32 * 0.4) - x.hypot(y) + 0.5).clamp(0.0, 1.0)
    })
    .unwrap();
    let (block_png, disc_png) = (dir.path().join("block.png"), dir.path().join("disc.png"));
    write_png(&block_png, &block);
    write_png(&disc_png, &disc);
    let target = dir.path().join("project.revbump");

    // A complete save, timed, to spread the kills over the whole of one.
    let started = Instant::now();
    assert!(save_with_revbump(&block_png, &target).wait().unwrap().success());
    let save_time = started.elapsed();

    let mut random = profile_painter::stress::Xorshift::new(0x2545_f491_4f6c_dd1d);
    let mut outcomes = [0usize; 2]; // old, new
    for round in 0..100 {
        let (old, new, new_png) =
            if round % 2 == 0 { (&block, &disc, &disc_png) } else { (&disc, &block, &block_png) };
        // Make sure the file holds `old` before this round.
        let current = projects::load(&target).unwrap().profile;
        if &current != old {
            assert!(
                save_with_revbump(if round % 2 == 0 { &block_png } else { &disc_png }, &target)
                    .wait()
                    .unwrap()
                    .success()
            );
        }
        let delay = save_time.mul_f64((random.next_u64() % 1000) as f64 / 1000.0 * 1.2);
        let mut child = save_with_revbump(new_png, &target);
        std::thread::sleep(delay);
        let _ = child.kill(); // SIGKILL on Unix; it may have finished already
        let _ = child.wait();
        let on_disk = projects::load(&target)
            .unwrap_or_else(|e| panic!("round {round}: killed after {delay:?}, the file does not load: {e}"))
            .profile;
        if &on_disk == old {
            outcomes[0] += 1;
        } else if &on_disk == new {
            outcomes[1] += 1;
        } else {
            panic!("round {round}: the file holds neither the old nor the new project");
        }
    }
    // Both outcomes occur, so the kills really landed before and after the rename.
    assert!(outcomes[0] > 0 && outcomes[1] > 0, "old {} / new {} of 100", outcomes[0], outcomes[1]);
    // Killed saves may leave their temporary file; never the target half-written.
    let leftovers = std::fs::read_dir(dir.path())
        .unwrap()
        .filter(|e| e.as_ref().unwrap().file_name().to_string_lossy().ends_with(".tmp"))
        .count();
    eprintln!(
        "old {} / new {} of 100 rounds; {leftovers} temporary files left by killed saves",
        outcomes[0], outcomes[1]
    );
}
