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
opencv=$("$venv/bin/python" benches/opencv_edt.py "$images")
cargo bench --quiet -p profile_painter --bench bake >/dev/null
"$venv/bin/python" - "$opencv" <<'PY'
import json, sys
opencv = {}
header = ""
for line in sys.argv[1].splitlines():
    if line.startswith("#"):
        header = line[1:].strip()
        continue
    size, ms = line.split()
    opencv[int(size)] = float(ms)
def median_ms(name, size):
    with open(f"target/criterion/bake/{name}/{size}/new/estimates.json") as f:
        return json.load(f)["median"]["point_estimate"] / 1e6
print(f"OpenCV: {header}")
print("| size | revbump full bake (reused baker) | full bake (cold) | exact binary EDT | OpenCV EDT | full bake / OpenCV |")
print("|---:|---:|---:|---:|---:|---:|")
for size in sorted(opencv):
    full = median_ms("full_bake_rgba8", size)
    cold = median_ms("full_bake_rgba8_cold", size)
    edt = median_ms("exact_binary_edt", size)
    print(f"| {size}² | {full:.1f} ms | {cold:.1f} ms | {edt:.1f} ms | {opencv[size]:.1f} ms | {full / opencv[size]:.2f} |")
PY
