//! The exported GLSL compiles with Khronos' reference compiler, `glslangValidator` (GLSL 330
//! core and ES 300, every stage), and the HLSL with its HLSL front end (`-D -V`, every entry
//! point). `bash .ci/run` installs it (Debian's `glslang-tools`); without it this test fails.

use std::process::Command;

#[test]
fn exported_glsl_and_hlsl_compile_with_glslang() {
    let dir = tempfile::tempdir().unwrap();
    let project = projects::Project::example();
    projects::export::export_project(&project, "example", dir.path(), &mut |_| {}).unwrap();
    let run = |args: &[&str]| {
        let output = Command::new("glslangValidator").args(args).current_dir(dir.path()).output().unwrap_or_else(
            |error| panic!("glslangValidator is not installed ({error}): apt-get install glslang-tools (bash .ci/run does)"),
        );
        let log =
            String::from_utf8_lossy(&output.stdout).into_owned() + &String::from_utf8_lossy(&output.stderr);
        assert!(output.status.success(), "glslangValidator {args:?} failed:\n{log}");
        println!("glslangValidator {}: ok", args.join(" "));
    };
    for prefix in ["revolution", "revolution_es300"] {
        run(&["-S", "vert", &format!("{prefix}.vert.glsl")]);
        run(&["-S", "vert", &format!("{prefix}.instanced.vert.glsl")]);
        for part in ["frag", "geometry.frag", "depth.frag"] {
            run(&["-S", "frag", &format!("{prefix}.{part}.glsl")]);
        }
    }
    run(&["-D", "-V", "-S", "vert", "-e", "vs_main", "-o", "vs.spv", "revolution.hlsl"]);
    run(&["-D", "-V", "-S", "vert", "-e", "vs_instanced", "-o", "vs_instanced.spv", "revolution.hlsl"]);
    for entry in ["fs_main", "fs_geometry", "fs_depth"] {
        run(&["-D", "-V", "-S", "frag", "-e", entry, "-o", &format!("{entry}.spv"), "revolution.hlsl"]);
    }
}
