#!/usr/bin/env bash
# Runs the bake benchmark and OpenCV's exact EDT on the same images in one go and prints the
# comparison tables (markdown): the example vase against one EDT at every size (criterion), and
# every stress profile (vase, noise, blocks, text, photo; `profile_painter::stress`) against
# OpenCV's signed EDT (two EDTs) at 1024² and 2048², in alternating rounds. Not part of CI: it
# installs opencv-python-headless into a virtual environment under benches/.venv.
#
#   bash benches/compare_opencv.sh                  # both tables
#   STRESS_ONLY=1 bash benches/compare_opencv.sh    # the stress table only
#   BASELINE=path/to/bake_median bash benches/compare_opencv.sh
#       # adds a column timed by another build's `bake_median` example in the same rounds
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
cargo build --quiet --release -p profile_painter --example bake_median
if [ -z "${STRESS_ONLY:-}" ]; then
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
fi
# Every stress profile against OpenCV's signed EDT, rounds back to back: OpenCV, this build's
# bake (and the baseline's), the ratio per round; the table gives the medians.
median() { sort -n | awk '{v[NR] = $1} END {print v[int((NR + 1) / 2)]}'; }
echo
echo "OpenCV: $("$venv/bin/python" benches/opencv_edt.py "$images" --kind vase --signed 512 | awk 'NR == 1 {sub(/^# /, ""); print}')"
echo
header="| profile | size | revbump bake | OpenCV signed EDT | bake / OpenCV signed |"
rule="|---|---:|---:|---:|---:|"
if [ -n "${BASELINE:-}" ]; then
  header+=" baseline bake | baseline / OpenCV signed |"
  rule+="---:|---:|"
fi
echo "$header"
echo "$rule"
for size in 1024 2048; do
  for kind in vase noise blocks text photo; do
    runs=$([ "$size" = 1024 ] && echo 9 || echo 5)
    opencv=() ours=() theirs=()
    for round in 1 2 3 4 5; do
      opencv+=("$("$venv/bin/python" benches/opencv_edt.py "$images" --kind "$kind" --signed "$size" | awk '!/^#/{print $2}')")
      ours+=("$(target/release/examples/bake_median "$size" "$runs" "$kind" | awk '{print $2}')")
      if [ -n "${BASELINE:-}" ]; then
        theirs+=("$("$BASELINE" "$size" 3 "$kind" | awk '{print $2}')")
      fi
    done
    o=$(printf '%s\n' "${opencv[@]}" | median)
    b=$(printf '%s\n' "${ours[@]}" | median)
    row="| $kind | ${size}² | $(printf '%.1f' "$b") ms | $(printf '%.1f' "$o") ms | **$(awk -v a="$b" -v c="$o" 'BEGIN{printf "%.2f", a / c}')** |"
    if [ -n "${BASELINE:-}" ]; then
      t=$(printf '%s\n' "${theirs[@]}" | median)
      row+=" $(printf '%.1f' "$t") ms | $(awk -v a="$t" -v c="$o" 'BEGIN{printf "%.2f", a / c}') |"
    fi
    echo "$row"
  done
done
