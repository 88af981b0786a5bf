#!/usr/bin/env bash
# Runs the bake benchmark and OpenCV's exact EDT on the same images in one go and prints the
# comparison table (markdown). Not part of CI: it installs opencv-python-headless into a
# virtual environment under benches/.venv.
#
#   bash benches/compare_opencv.sh            # all sizes
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
venv=benches/.venv
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet opencv-python-headless numpy
fi
images=target/bench-images
cargo run --quiet --release -p profile_painter --example bench_profiles "$images"
# Size by size, OpenCV is timed right before and right after criterion's benchmarks of that size
# (seconds apart: this machine's speed drifts within minutes, so the table shows both and the
# ratio against their mean; a large gap marks a run to repeat).
cargo bench --quiet -p profile_painter --bench bake --no-run 2>/dev/null
before="" after=""
for size in 512 1024 2048 4096; do
  before+=$("$venv/bin/python" benches/opencv_edt.py "$images" "$size")$'\n'
  cargo bench --quiet -p profile_painter --bench bake -- "/$size\$" >/dev/null
  after+=$("$venv/bin/python" benches/opencv_edt.py "$images" "$size")$'\n'
done
"$venv/bin/python" - "$before" "$after" <<'PY'
import json, sys
def parse(text):
    table, header = {}, ""
    for line in text.splitlines():
        if not line.strip():
            continue
        if line.startswith("#"):
            header = line[1:].strip()
            continue
        size, ms = line.split()
        table[int(size)] = float(ms)
    return table, header
before, header = parse(sys.argv[1])
after, _ = parse(sys.argv[2])
def median_ms(name, size):
    with open(f"target/criterion/bake/{name}/{size}/new/estimates.json") as f:
        return json.load(f)["median"]["point_estimate"] / 1e6
print(f"OpenCV: {header}")
print("| size | revbump full bake (reused baker) | full bake (cold) | exact binary EDT | OpenCV EDT before / after | full bake / OpenCV (mean) |")
print("|---:|---:|---:|---:|---:|---:|")
for size in sorted(before):
    full = median_ms("full_bake_rgba8", size)
    cold = median_ms("full_bake_rgba8_cold", size)
    edt = median_ms("exact_binary_edt", size)
    opencv = 0.5 * (before[size] + after[size])
    print(f"| {size}² | {full:.1f} ms | {cold:.1f} ms | {edt:.1f} ms | {before[size]:.1f} / {after[size]:.1f} ms | {full / opencv:.2f} |")
PY
# Alternating rounds at the goal's sizes: OpenCV's median and the bake's median, timed back to
# back (about a second a round), and the ratio per round; the median of the rounds' ratios is
# the least disturbed by the machine's drift (criterion's runs above take seconds per size).
cargo build --quiet --release -p profile_painter --example bake_median
echo
echo "| size | rounds: full bake / OpenCV (ms) | ratio per round | median ratio |"
echo "|---:|---|---|---:|"
for size in 1024 2048; do
  pairs="" ratios=()
  for round in 1 2 3 4 5 6 7; do
    opencv=$("$venv/bin/python" benches/opencv_edt.py "$images" "$size" | awk '!/^#/{print $2}')
    ours=$(target/release/examples/bake_median "$size" 21 | awk '{print $2}')
    pairs+="$(printf '%.1f/%.1f ' "$ours" "$opencv")"
    ratios+=("$(awk -v a="$ours" -v b="$opencv" 'BEGIN{printf "%.2f", a / b}')")
  done
  median=$(printf '%s\n' "${ratios[@]}" | sort -n | sed -n 4p)
  echo "| ${size}² | ${pairs% } | ${ratios[*]} | **${median}** |"
done
