//! The CSV file and the markdown report, written from one table of columns.

use super::*;

/// One column of the CSV file and of the markdown tables: its names, and how each writes a
/// configuration's value (the CSV keeps one more digit).
struct Column {
    csv_name: &'static str,
    markdown_name: &'static str,
    /// Right-aligned in markdown.
    numeric: bool,
    csv: fn(&Config, &Measured) -> String,
    markdown: fn(&Config, &Measured) -> String,
}

/// The columns, in order: a new column is one entry here.
const COLUMNS: [Column; 13] = [
    Column {
        csv_name: "variant",
        markdown_name: "variant",
        numeric: false,
        csv: |c, _| c.variant.0.to_string(),
        markdown: |c, _| c.variant.0.to_string(),
    },
    Column {
        csv_name: "map_side",
        markdown_name: "map",
        numeric: true,
        csv: |c, _| c.map_side.to_string(),
        markdown: |c, _| format!("{}²", c.map_side),
    },
    Column {
        csv_name: "precision",
        markdown_name: "precision",
        numeric: false,
        csv: |c, _| precision_name(c.quality.precision).to_string(),
        markdown: |c, _| precision_name(c.quality.precision).to_string(),
    },
    Column {
        csv_name: "stepping",
        markdown_name: "stepping",
        numeric: false,
        csv: |c, _| stepping_name(c.quality.stepping).to_string(),
        markdown: |c, _| stepping_name(c.quality.stepping).to_string(),
    },
    Column {
        csv_name: "iterations",
        markdown_name: "iterations",
        numeric: true,
        csv: |c, _| c.quality.iterations.to_string(),
        markdown: |c, _| c.quality.iterations.to_string(),
    },
    Column {
        csv_name: "refinement",
        markdown_name: "refinement",
        numeric: true,
        csv: |c, _| c.quality.refinement.to_string(),
        markdown: |c, _| c.quality.refinement.to_string(),
    },
    Column {
        csv_name: "mismatch_percent",
        markdown_name: "mismatch",
        numeric: true,
        csv: |_, m| format!("{:.4}", m.mismatch_percent),
        markdown: |_, m| format!("{:.3} %", m.mismatch_percent),
    },
    Column {
        csv_name: "position_median_texels",
        markdown_name: "pos median (texel)",
        numeric: true,
        csv: |_, m| format!("{:.5}", m.position_median_texels),
        markdown: |_, m| format!("{:.4}", m.position_median_texels),
    },
    Column {
        csv_name: "position_p99_texels",
        markdown_name: "pos p99 (texel)",
        numeric: true,
        csv: |_, m| format!("{:.4}", m.position_p99_texels),
        markdown: |_, m| format!("{:.3}", m.position_p99_texels),
    },
    Column {
        csv_name: "normal_median_degrees",
        markdown_name: "normal median (°)",
        numeric: true,
        csv: |_, m| format!("{:.4}", m.normal_median_degrees),
        markdown: |_, m| format!("{:.3}", m.normal_median_degrees),
    },
    Column {
        csv_name: "normal_p99_degrees",
        markdown_name: "normal p99 (°)",
        numeric: true,
        csv: |_, m| format!("{:.3}", m.normal_p99_degrees),
        markdown: |_, m| format!("{:.2}", m.normal_p99_degrees),
    },
    Column {
        csv_name: "steps_per_pixel",
        markdown_name: "steps/px",
        numeric: true,
        csv: |_, m| format!("{:.2}", m.steps_per_pixel),
        markdown: |_, m| format!("{:.1}", m.steps_per_pixel),
    },
    Column {
        csv_name: "frame_ms",
        markdown_name: "frame ms",
        numeric: true,
        csv: |_, m| format!("{:.3}", m.frame_ms),
        markdown: |_, m| format!("{:.2}", m.frame_ms),
    },
];

pub(super) fn csv(results: &[(&str, Config, Measured)]) -> String {
    let names: Vec<&str> = COLUMNS.iter().map(|column| column.csv_name).collect();
    let mut out = format!("sweep,{}\n", names.join(","));
    for (sweep, c, m) in results {
        let values: Vec<String> = COLUMNS.iter().map(|column| (column.csv)(c, m)).collect();
        let _ = writeln!(out, "{},{}", csv_field(sweep), values.join(","));
    }
    out
}

/// A CSV field (RFC 4180): quoted, with quotes doubled, where it holds a comma or a quote.
fn csv_field(text: &str) -> String {
    if text.contains([',', '"']) { format!("\"{}\"", text.replace('"', "\"\"")) } else { text.to_owned() }
}

/// A markdown table row of one configuration.
fn row(c: &Config, m: &Measured) -> String {
    let values: Vec<String> = COLUMNS.iter().map(|column| (column.markdown)(c, m)).collect();
    format!("| {} |", values.join(" | "))
}

/// The markdown tables' header: the names, then the alignment rule.
fn header() -> String {
    let names: Vec<&str> = COLUMNS.iter().map(|column| column.markdown_name).collect();
    let rule: String = COLUMNS.iter().map(|column| if column.numeric { "---:|" } else { "---|" }).collect();
    format!("| {} |\n|{rule}", names.join(" | "))
}

pub(super) fn report(
    results: &[(&str, Config, Measured)],
    shapes: &[(&str, Shape)],
    adapter: &str,
    quick: bool,
    seconds: f64,
    charts: &[&str],
) -> String {
    let mut out = String::new();
    let names: Vec<&str> = shapes.iter().map(|(n, _)| *n).collect();
    let _ = writeln!(out, "# Accuracy and cost of the quality settings\n");
    let _ = writeln!(
        out,
        "Regenerate with `cargo run --release -p editor -- bench accuracy`{}. Measured against exact\n\
         intersections (`renderer::analytic`, f64) of the analytic profiles {} rasterized at each map\n\
         size, seen by {} camera(s) per shape at {}×{}; errors are the worst over those scenes (mismatch:\n\
         all mismatching pixels over all object pixels), positions in texels of the map used. Cost: median\n\
         frame time at {}×{} on {adapter}, steps per pixel over the pixels the shape box covers. Run took\n\
         {seconds:.0} s.\n",
        if quick { " (this was a `--quick` run)" } else { "" },
        names.join(", "),
        if quick { 1 } else { 2 },
        ERROR_IMAGE[0],
        ERROR_IMAGE[1],
        COST_IMAGE[0],
        COST_IMAGE[1],
    );
    if charts.is_empty() {
        let _ = writeln!(out, "(No charts: they are drawn on the GPU adapter, and this run had none.)\n");
    }
    for chart in charts {
        let _ = writeln!(out, "![{chart}](images/{chart})\n");
    }
    let mut sweep_names: Vec<&str> = results.iter().map(|(s, _, _)| *s).collect();
    sweep_names.dedup();
    for sweep in &sweep_names {
        let _ = writeln!(out, "## {sweep}\n");
        if *sweep == "map size" {
            let _ = writeln!(
                out,
                "The test profiles are rasterized with (8192 / side)² anti-aliasing samples per texel, 2 to 16 a side: at 2048² and 4096² only 4 and 2, so part of the larger errors there (in those maps' smaller texels) is the input's coarser anti-aliasing; the two causes are not separated yet.\n"
            );
        }
        let _ = writeln!(out, "{}", header());
        for (_, c, m) in results.iter().filter(|(s, _, _)| s == sweep) {
            let _ = writeln!(out, "{}", row(c, m));
        }
        out.push('\n');
    }

    let header = header();
    let (columns, rule) = header.split_once('\n').expect("two lines");
    let _ = writeln!(
        out,
        "## Presets\n\nChosen from the preset grid, cost measured in steps per pixel (frame times on this shared machine vary by ±30 % between runs): *Draft* is the cheapest point with mismatch < 5 % and position median < 0.5 texel; *Balanced* the cheapest meeting mismatch < 0.5 %, position median < 0.1 and p99 < 1 texel, normal median < 1°; *Exact* the point with the lowest mismatch, then the lowest position p99, then median.\n\n| preset {columns}\n|---{rule}"
    );
    let presets = pick_presets(results);
    for name in ["Draft", "Balanced", "Exact"] {
        match presets.iter().find(|(n, _, _)| *n == name) {
            Some((_, c, m)) => {
                let _ = writeln!(out, "| **{name}** {}", row(c, m));
            }
            None => {
                let _ = writeln!(out, "| **{name}** | no point of the grid qualifies |");
            }
        }
    }

    let _ = writeln!(
        out,
        "\nThe editor shows these presets with their measured error and cost (`crates/renderer/src/quality_presets.json`, written by full runs of this command)."
    );

    // Safe stepping against the paper's fixed 20 + 10.
    let paper = results.iter().find(|(_, c, _)| {
        c.quality.stepping == Stepping::Paper && c.quality.iterations == 20 && c.quality.refinement == 10
    });
    if let Some((_, _, paper)) = paper {
        // Equal or lower error: no more mismatch, and position and normal medians within 10 %
        // (or 0.002 texel, 0.02°) of the paper's — the medians move by that much between
        // budgets that hit the same pixels.
        let no_worse = |m: &Measured| {
            m.mismatch_percent <= paper.mismatch_percent
                && m.position_median_texels
                    <= (paper.position_median_texels * 1.1).max(paper.position_median_texels + 0.002)
                && m.normal_median_degrees
                    <= (paper.normal_median_degrees * 1.1).max(paper.normal_median_degrees + 0.02)
        };
        let safe = results
            .iter()
            .filter(|(_, c, m)| {
                c.quality.stepping == Stepping::Safe && c.variant.0 == "chamfered" && no_worse(m)
            })
            .min_by(|a, b| a.2.steps_per_pixel.total_cmp(&b.2.steps_per_pixel));
        let _ =
            writeln!(out, "\n## Safe stepping against the paper's fixed 20 + 10 steps (chamfered variant)\n");
        match safe {
            Some((_, c, m)) => {
                let fixed = 30.0;
                let _ = writeln!(
                    out,
                    "The paper marches a fixed 20 steps and bisects 10 times: {fixed:.0} steps per pixel. Its stepping with that budget (here with an early exit once converged, which changes no result) errs by: mismatch {:.3} %, position median {:.4} texel, {:.1} steps/px spent. The cheapest safe-stepping point with equal or lower error: {} iterations + {} refinement steps, mismatch {:.3} %, position median {:.4} texel, **{:.1} steps/px = {:.2} × the paper's fixed {fixed:.0}** (goal ≤ 0.5: {}); against the early-exit count of the paper's stepping it is {:.2} ×.",
                    paper.mismatch_percent,
                    paper.position_median_texels,
                    paper.steps_per_pixel,
                    c.quality.iterations,
                    c.quality.refinement,
                    m.mismatch_percent,
                    m.position_median_texels,
                    m.steps_per_pixel,
                    m.steps_per_pixel / fixed,
                    if m.steps_per_pixel <= 0.5 * fixed { "met" } else { "not met" },
                    m.steps_per_pixel / paper.steps_per_pixel
                );
            }
            None => {
                let _ = writeln!(
                    out,
                    "No safe-stepping point measured here has equal or lower error than the paper's 20 + 10 on all three measures."
                );
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The column table writes what the hand-written rows wrote, digit for digit.
    #[test]
    fn a_sweep_name_with_a_comma_stays_one_csv_field() {
        assert_eq!(csv_field("map size"), "map size");
        assert_eq!(csv_field("grid (safe, float)"), "\"grid (safe, float)\"");
        assert_eq!(csv_field("a \"b\""), "\"a \"\"b\"\"\"");
    }

    #[test]
    fn the_column_table_writes_the_former_rows() {
        let c = Config {
            variant: variants()[3],
            map_side: 1024,
            quality: Quality { iterations: 48, refinement: 6, ..Quality::default() },
        };
        let m = Measured {
            mismatch_percent: 0.123456,
            position_median_texels: 0.0123456,
            position_p99_texels: 0.987654,
            normal_median_degrees: 0.81234,
            normal_p99_degrees: 7.65432,
            steps_per_pixel: 12.3456,
            frame_ms: 3.45678,
        };
        let (precision, stepping) = (precision_name(c.quality.precision), stepping_name(c.quality.stepping));
        assert_eq!(
            csv(&[("map size", c, m)]),
            format!(
                "sweep,variant,map_side,precision,stepping,iterations,refinement,mismatch_percent,position_median_texels,position_p99_texels,normal_median_degrees,normal_p99_degrees,steps_per_pixel,frame_ms\n\
                 map size,chamfered,1024,{precision},{stepping},48,6,0.1235,0.01235,0.9877,0.8123,7.654,12.35,3.457\n"
            )
        );
        assert_eq!(
            row(&c, &m),
            format!(
                "| chamfered | 1024² | {precision} | {stepping} | 48 | 6 | 0.123 % | 0.0123 | 0.988 | 0.812 | 7.65 | 12.3 | 3.46 |"
            )
        );
        assert_eq!(
            header(),
            "| variant | map | precision | stepping | iterations | refinement | mismatch | pos median (texel) | pos p99 (texel) | normal median (°) | normal p99 (°) | steps/px | frame ms |\n|---|---:|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
        );
    }
}
