//! The three.js package in a real browser: the exported example project rendered through the
//! shipped module (`three/revbump.js`, unedited) in headless Chromium (WebGL 2 on SwiftShader)
//! with three.js from npm, measured against `revbump render` of the same camera:
//! - the project's shading: hit mask ≥ 99.9 % equal, colour within 2/255 at the median, with and
//!   without `reversedDepthBuffer`;
//! - a moved, rotated, non-uniformly scaled object under a parent equals the untransformed
//!   object seen by the camera moved the other way;
//! - a plane through the object is hidden exactly where it lies behind the surface;
//! - `setParameters` gives the beveled variant; `'standard'` shading covers the same pixels;
//! - the directional light's shadow on the ground is where the solid blocks the light;
//! - the docs' ten-line snippet runs unedited, and `example.html` renders (its screenshot is
//!   written to `target/browser/three_example.png`).
//!
//! It needs Chromium and `npm ci` in `crates/tests/browser` (both installed by `bash .ci/run`);
//! without them it fails with the command to run.

use std::path::Path;
use std::time::Duration;

use glam::{Vec2, Vec3};
use renderer::cpu::CpuShader;
use renderer::{Camera, CameraBasis, FrameSettings, FrameUniforms, Params, RenderImage, RenderMaps};
use tests::browser::{Browser, Server, Site, browser_folder, three_package};

const SIZE: [u32; 2] = [320, 240];
const PLANE_Y: f32 = 0.6;
const PLANE_SIZE: f32 = 3.0;
const SUN: [f32; 3] = [2.0, 4.0, 1.5];
const BULB: [f32; 3] = [1.2, 2.2, 0.9];
const TIMEOUT: Duration = Duration::from_secs(240);

fn export_example(dir: &Path) -> projects::Project {
    let project = projects::Project::example();
    projects::export::export_project(&project, "example", dir, &mut |_| {}).unwrap();
    project
}

/// An RGBA frame read back by WebGL (rows bottom-up) as rows top-down.
fn flip_rows(bottom_up: &[u8], size: [u32; 2]) -> Vec<[u8; 4]> {
    let row = size[0] as usize * 4;
    assert_eq!(bottom_up.len(), row * size[1] as usize, "a frame of {size:?} RGBA pixels");
    bottom_up
        .chunks_exact(row)
        .rev()
        .flat_map(|r| r.chunks_exact(4).map(|p| [p[0], p[1], p[2], p[3]]))
        .collect()
}

fn median(mut values: Vec<u32>) -> u32 {
    values.sort_unstable();
    values.get(values.len() / 2).copied().unwrap_or(0)
}

/// Mask agreement (alpha > 0 against a hit) and colour differences where both hit.
struct Comparison {
    mask_agreement: f64,
    both: usize,
    colour_median: u32,
    colour_p99: u32,
}

fn compare(browser: &[[u8; 4]], hits: &[bool], reference_colour: &[[u8; 4]]) -> Comparison {
    let mut agree = 0;
    let mut differences = Vec::new();
    for ((pixel, &hit), reference) in browser.iter().zip(hits).zip(reference_colour) {
        let browser_hit = pixel[3] > 0;
        agree += (browser_hit == hit) as usize;
        if browser_hit && hit {
            differences.push((0..3).map(|k| pixel[k].abs_diff(reference[k]) as u32).max().unwrap());
        }
    }
    let both = differences.len();
    let mut sorted = differences.clone();
    sorted.sort_unstable();
    Comparison {
        mask_agreement: agree as f64 / hits.len() as f64,
        both,
        colour_median: median(differences),
        colour_p99: sorted.get(sorted.len() * 99 / 100).copied().unwrap_or(0),
    }
}

/// The example's maps, baked with its own parameters as the export bakes them.
fn project_maps(project: &projects::Project) -> RenderMaps {
    RenderMaps::bake(
        &project.profile,
        project.height_map.as_ref(),
        &project.params,
        project.quality.precision,
    )
    .unwrap()
}

/// `revbump render`'s settings for the project with `params`, `camera` and `size`.
fn settings(project: &projects::Project, params: Params, camera: Camera, size: [u32; 2]) -> FrameSettings {
    FrameSettings {
        params,
        camera,
        light: project.light,
        material: project.material,
        quality: project.quality,
        size,
        write_misses: true,
    }
}

fn reference(
    maps: &RenderMaps,
    project: &projects::Project,
    params: Params,
    camera: Camera,
    size: [u32; 2],
) -> RenderImage {
    let settings = settings(project, params, camera, size);
    // The package draws the exported box by its back faces; so does the reference.
    let shape_box = maps.shape_box(&params).with_box_proxy();
    let frame = FrameUniforms::new(maps, &shape_box, &settings);
    renderer::cpu::render_cpu(maps, &frame, &shape_box)
}

fn hits(image: &RenderImage) -> Vec<bool> {
    image.aov.iter().map(|aov| aov[0] != 0.0).collect()
}

/// The ray through the centre of pixel (col, row), as `revbump render` casts it.
fn pixel_ray(camera: &Camera, size: [u32; 2], col: usize, row: usize) -> Vec3 {
    let basis = CameraBasis::of(camera);
    let tan_half = (0.5 * camera.fovy_degrees.to_radians()).tan();
    let aspect = size[0] as f32 / size[1] as f32;
    let ndc_x = 2.0 * (col as f32 + 0.5) / size[0] as f32 - 1.0;
    let ndc_y = 1.0 - 2.0 * (row as f32 + 0.5) / size[1] as f32;
    (basis.forward + ndc_x * tan_half * aspect * basis.right + ndc_y * tan_half * basis.up).normalize()
}

fn luminance(p: [u8; 4]) -> f32 {
    0.2126 * p[0] as f32 + 0.7152 * p[1] as f32 + 0.0722 * p[2] as f32
}

#[test]
fn the_three_js_package_renders_like_revbump_render() {
    let three = three_package();
    let export = tempfile::tempdir().unwrap();
    let project = export_example(export.path());
    let maps = project_maps(&project);
    let camera = project.camera;
    let beveled = Params { bevel: 0.3, ..project.params };
    let spec = serde_json::json!({
        "size": SIZE,
        "camera": camera,
        "plane": { "y": PLANE_Y, "size": PLANE_SIZE },
        "changed_parameters": { "b": beveled.bevel },
        "original_parameters": { "b": project.params.bevel },
        "transform": {
            "parent_position": [0.3, -0.2, 0.1], "parent_rotation": [0.0, 0.4, 0.0],
            "position": [0.2, 0.1, -0.3], "rotation": [0.3, -0.5, 0.2], "scale": [1.3, 0.8, 1.1]
        },
        "ground_y": maps.extent.y_bot,
        "sun": SUN,
        "bulb": BULB,
    });
    let mut site = Site::default();
    site.folders.push(("/three/".into(), three));
    site.folders.push(("/export/".into(), export.path().to_path_buf()));
    site.folders.push(("/page/".into(), browser_folder()));
    site.files.insert("/spec.json".into(), spec.to_string().into_bytes());
    site.files.insert(
        "/index.html".into(),
        br#"<!doctype html><html><head><meta charset="utf-8"><script type="importmap">{"imports":{"three":"/three/build/three.module.js"}}</script></head><body style="margin:0"><script type="module" src="/page/scenes.js"></script></body></html>"#.to_vec(),
    );
    let server = Server::start(site);
    let started = std::time::Instant::now();
    let browser = Browser::open(&format!("{}/index.html", server.origin), [SIZE[0] + 40, SIZE[1] + 40]);
    let results = server.wait(TIMEOUT).unwrap_or_else(|error| panic!("browser run failed: {error}"));
    drop(browser);
    println!("browser run: {:.1} s", started.elapsed().as_secs_f64());
    let report = String::from_utf8_lossy(&results["report"]).into_owned();
    println!("capabilities: {report}");
    assert!(report.contains(r#""reversed_depth_true":true"#), "EXT_clip_control missing: {report}");
    let frame = |name: &str| flip_rows(results.get(name).unwrap_or_else(|| panic!("no frame {name}")), SIZE);

    let plain = reference(&maps, &project, project.params, camera, SIZE);
    let plain_hits = hits(&plain);
    let bevel_reference = reference(&maps, &project, beveled, camera, SIZE);
    let mut failures = Vec::new();
    let mut check = |name: String, ok: bool, figures: String| {
        println!("{name:<32} {figures}");
        if !ok {
            failures.push(format!("{name}: {figures}"));
        }
    };

    for suffix in ["default", "reversed"] {
        for (name, reference) in [("revbump", &plain), ("parameters", &bevel_reference)] {
            let c = compare(&frame(&format!("{name}_{suffix}")), &hits(reference), &reference.colour);
            check(
                format!("{name} ({suffix} depth)"),
                c.mask_agreement >= 0.999 && c.colour_median <= 2 && c.both > 5000,
                format!(
                    "mask {:.3} %, {} px hit by both, |Δcolour| median {} p99 {} (of 255)",
                    100.0 * c.mask_agreement,
                    c.both,
                    c.colour_median,
                    c.colour_p99
                ),
            );
        }

        // The transformed object against the camera moved the other way.
        let moved = frame(&format!("moved_{suffix}"));
        let counter = frame(&format!("counter_moved_{suffix}"));
        let counter_hits: Vec<bool> = counter.iter().map(|p| p[3] > 0).collect();
        let c = compare(&moved, &counter_hits, &counter);
        let against_plain = compare(&moved, &plain_hits, &plain.colour).mask_agreement;
        check(
            format!("transform ({suffix} depth)"),
            c.mask_agreement >= 0.999 && c.colour_median <= 2 && c.both > 5000 && against_plain < 0.95,
            format!(
                "mask {:.3} %, |Δcolour| median {} p99 {}; against the unmoved object {:.1} % (it did move)",
                100.0 * c.mask_agreement,
                c.colour_median,
                c.colour_p99,
                100.0 * against_plain
            ),
        );

        // The plane through the object: red where it is in front, the surface where behind.
        let plane = frame(&format!("plane_{suffix}"));
        let browser_plain = frame(&format!("revbump_{suffix}"));
        let eye = Vec3::from(camera.eye);
        let (mut judged, mut agree, mut plane_pixels) = (0usize, 0usize, 0usize);
        for row in 0..SIZE[1] as usize {
            for col in 0..SIZE[0] as usize {
                let index = row * SIZE[0] as usize + col;
                let dir = pixel_ray(&camera, SIZE, col, row);
                let t_plane = (PLANE_Y - eye.y) / dir.y;
                let at = eye + t_plane * dir;
                let on_plane =
                    t_plane > 0.0 && at.x.abs() <= 0.5 * PLANE_SIZE && at.z.abs() <= 0.5 * PLANE_SIZE;
                if !on_plane {
                    continue;
                }
                plane_pixels += 1;
                let aov = plain.aov[index];
                let t_object = if aov[0] != 0.0 {
                    (Vec3::new(aov[1], aov[2], aov[3]) - eye).length()
                } else {
                    f32::INFINITY
                };
                if (t_object - t_plane).abs() < 0.01 || (browser_plain[index][3] > 0) != plain_hits[index] {
                    continue;
                }
                let expected_red = t_plane < t_object;
                let p = plane[index];
                let red = p[0] >= 200 && p[1] <= 60 && p[2] <= 60;
                judged += 1;
                agree += (red == expected_red) as usize;
            }
        }
        let fraction = agree as f64 / judged.max(1) as f64;
        check(
            format!("plane through it ({suffix} depth)"),
            fraction >= 0.995 && judged > 10_000,
            format!(
                "{:.3} % of {judged} judged pixels ({plane_pixels} on the plane) in the right order",
                100.0 * fraction
            ),
        );

        // 'standard' shading covers the same pixels.
        let c = compare(&frame(&format!("standard_{suffix}")), &plain_hits, &plain.colour);
        check(
            format!("standard shading mask ({suffix} depth)"),
            c.mask_agreement >= 0.999,
            format!("mask {:.3} %", 100.0 * c.mask_agreement),
        );

        // The shadow on the ground: darker exactly where the solid blocks the light.
        let frame_uniforms = FrameUniforms::new(
            &maps,
            &maps.shape_box(&project.params),
            &settings(&project, project.params, camera, SIZE),
        );
        let shader = CpuShader::new(&frame_uniforms, &maps);
        // Directional light: toward SUN from anywhere; point light: toward BULB's position.
        for (light, prefix) in [("sun", ""), ("point light", "point_")] {
            let lit = frame(&format!("{prefix}unshadowed_{suffix}"));
            let shadowed = frame(&format!("{prefix}shadowed_{suffix}"));
            let (mut expected, mut observed, mut both) = (0usize, 0usize, 0usize);
            for row in 0..SIZE[1] as usize {
                for col in 0..SIZE[0] as usize {
                    let index = row * SIZE[0] as usize + col;
                    let dir = pixel_ray(&camera, SIZE, col, row);
                    let t = (maps.extent.y_bot - eye.y) / dir.y;
                    if plain_hits[index] || t <= 0.0 {
                        continue;
                    }
                    let ground = eye + t * dir;
                    let start = ground + 1e-3 * Vec3::Y;
                    let (towards, reach) = match prefix {
                        "" => (Vec3::from(SUN).normalize(), f32::INFINITY),
                        _ => ((Vec3::from(BULB) - start).normalize(), (Vec3::from(BULB) - start).length()),
                    };
                    let span = shader.solid_interval(start, towards);
                    let origin = start + span.x * towards;
                    let m = shader.march(origin, towards, Vec2::ZERO);
                    let blocked = span.y >= span.x && m.hit && span.x + m.t < reach;
                    let darker = luminance(lit[index]) - luminance(shadowed[index]) > 12.0;
                    expected += blocked as usize;
                    observed += darker as usize;
                    both += (blocked && darker) as usize;
                }
            }
            let union = expected + observed - both;
            let overlap = both as f64 / union.max(1) as f64;
            check(
                format!("ground shadow, {light} ({suffix} depth)"),
                overlap >= 0.8 && expected > 500,
                format!("{observed} px darker, {expected} px expected, overlap {:.1} %", 100.0 * overlap),
            );
        }
    }
    assert!(failures.is_empty(), "the three.js package differs:\n{}", failures.join("\n"));
}

/// The fenced code block between the snippet markers of docs/export.md.
fn docs_snippet() -> String {
    let docs =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/export.md")).unwrap();
    let start = docs.find("<!-- three.js snippet").expect("the snippet's marker in docs/export.md");
    let block = &docs[start..];
    let code = &block[block.find("```js\n").unwrap() + 6..];
    let code = &code[..code.find("```").unwrap()];
    assert!(code.lines().count() <= 10, "the snippet has {} lines", code.lines().count());
    code.to_owned()
}

/// Run before the page's scripts: WebGL canvases keep their drawing buffer, so that the capture
/// below reads the last frame the page drew (the page's own code is left as it is).
const PRESERVE_JS: &str = r#"<script>
const getContext = HTMLCanvasElement.prototype.getContext;
HTMLCanvasElement.prototype.getContext = function (type, attributes) {
  if (type === 'webgl2' || type === 'webgl') attributes = { ...attributes, preserveDrawingBuffer: true };
  return getContext.call(this, type, attributes);
};
</script>"#;

/// Posts the page's canvas once a few frames have been drawn: pixels top-down and a PNG.
const CAPTURE_JS: &str = r#"
const post = (name, body) => fetch(`/result/${name}`, { method: 'POST', body });
window.addEventListener('error', (event) => post('error', String(event.message)));
window.addEventListener('unhandledrejection', (event) => post('error', String(event.reason?.stack ?? event.reason)));
console.error = (...args) => post('error', args.map(String).join(' '));
// Waits for the page's first drawn frame (an opaque pixel with some colour), then a few more
// (shadow maps, shader compiles), and captures the canvas.
let drawnFrames = 0;
function capture() {
  const canvas = document.querySelector('canvas');
  if (!canvas) return requestAnimationFrame(capture);
  const copy = document.createElement('canvas');
  copy.width = canvas.width; copy.height = canvas.height;
  const context = copy.getContext('2d', { willReadFrequently: true });
  context.drawImage(canvas, 0, 0);
  const pixels = context.getImageData(0, 0, copy.width, copy.height).data;
  let drawn = false;
  for (let i = 0; i < pixels.length && !drawn; i += 4) {
    drawn = pixels[i + 3] === 255 && Math.max(pixels[i], pixels[i + 1], pixels[i + 2]) > 4;
  }
  if (drawn && ++drawnFrames > 3) {
    copy.toBlob(async (png) => {
      await post('size', JSON.stringify([copy.width, copy.height]));
      await post('pixels', pixels);
      await post('png', png);
      await post('done', 'ok');
    });
    return;
  }
  requestAnimationFrame(capture);
}
requestAnimationFrame(capture);
"#;

fn run_page(site: Site, page: &str, window: [u32; 2]) -> std::collections::HashMap<String, Vec<u8>> {
    let server = Server::start(site);
    let browser = Browser::open(&format!("{}{page}", server.origin), window);
    let results =
        server.wait(TIMEOUT).unwrap_or_else(|error| panic!("{page} failed in the browser: {error}"));
    drop(browser);
    results
}

#[test]
fn the_docs_snippet_runs_unedited_and_shows_the_object() {
    let three = three_package();
    let root = tempfile::tempdir().unwrap();
    let project = export_example(&root.path().join("vase_export"));
    let mut site = Site::default();
    site.folders.push(("/three/".into(), three));
    site.folders.push(("/".into(), root.path().to_path_buf()));
    site.files.insert("/capture.js".into(), CAPTURE_JS.as_bytes().to_vec());
    let page = format!(
        "<!doctype html><html><head><meta charset=\"utf-8\">{PRESERVE_JS}<script type=\"importmap\">{{\"imports\":{{\"three\":\"/three/build/three.module.js\"}}}}</script></head>\
         <body style=\"margin:0;overflow:hidden\"><script type=\"module\">\n{}</script><script type=\"module\" src=\"/capture.js\"></script></body></html>",
        docs_snippet()
    );
    site.files.insert("/snippet.html".into(), page.into_bytes());
    let results = run_page(site, "/snippet.html", [400, 300]);
    let size: [u32; 2] = serde_json::from_slice(&results["size"]).unwrap();
    let pixels: Vec<[u8; 4]> = results["pixels"].chunks_exact(4).map(|p| [p[0], p[1], p[2], p[3]]).collect();
    // The snippet's camera, as the docs write it.
    let camera = Camera { eye: [1.64, 1.84, 3.06], target: [0.0, 0.75, 0.0], fovy_degrees: 40.0 };
    let maps = project_maps(&project);
    let reference = hits(&reference(&maps, &project, project.params, camera, size));
    let shown: Vec<bool> = pixels.iter().map(|p| p[0].max(p[1]).max(p[2]) > 4).collect();
    let agree = shown.iter().zip(&reference).filter(|(a, b)| a == b).count() as f64 / shown.len() as f64;
    let object = shown.iter().filter(|&&s| s).count();
    println!(
        "snippet: {size:?} canvas, {object} object pixels, mask agreement {:.2} % with revbump render",
        100.0 * agree
    );
    assert!(object > 5000 && agree >= 0.99, "the snippet's picture: {object} px, agreement {agree}");
}

#[test]
fn the_example_page_renders_the_object_and_its_shadow() {
    let three = three_package();
    let export = tempfile::tempdir().unwrap();
    export_example(export.path());
    let mut site = Site::default();
    site.folders.push(("/three/".into(), three));
    site.folders.push(("/export/".into(), export.path().to_path_buf()));
    site.files.insert("/capture.js".into(), CAPTURE_JS.as_bytes().to_vec());
    // The page as exported; only its import map is pointed at the installed three.
    site.rewrites.push(("example.html".into(), "https://unpkg.com/three@0.187.0/".into(), "/three/".into()));
    site.rewrites.push(("example.html".into(), "</head>".into(), format!("{PRESERVE_JS}</head>")));
    site.rewrites.push((
        "example.html".into(),
        "</body>".into(),
        "<script type=\"module\" src=\"/capture.js\"></script></body>".into(),
    ));
    let results = run_page(site, "/export/three/example.html", [960, 540]);
    let out = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/browser");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("three_example.png"), &results["png"]).unwrap();
    let pixels: Vec<[u8; 4]> = results["pixels"].chunks_exact(4).map(|p| [p[0], p[1], p[2], p[3]]).collect();
    let background = [0x20u8, 0x22, 0x26];
    let drawn = pixels.iter().filter(|p| (0..3).any(|k| p[k].abs_diff(background[k]) > 6)).count();
    println!(
        "example.html: {} of {} pixels drawn over the background; screenshot in target/browser/three_example.png",
        drawn,
        pixels.len()
    );
    assert!(drawn > pixels.len() / 5, "the example page shows little: {drawn} px");
}
