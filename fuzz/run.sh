#!/usr/bin/env bash
# Fuzzes the project loader for SECONDS (default 120) from the committed seeds, with a 2 GiB
# memory limit, and prints libFuzzer's count of inputs run. Needs `cargo install cargo-fuzz`;
# on a stable toolchain RUSTC_BOOTSTRAP=1 lets cargo-fuzz use the sanitizer flags.
set -euo pipefail
cd "$(dirname "$0")"
seconds="${1:-120}"
mkdir -p corpus/load_project
cp -n seeds/* corpus/load_project/ 2>/dev/null || true
RUSTC_BOOTSTRAP=1 cargo fuzz run load_project corpus/load_project -- \
  -max_total_time="$seconds" -rss_limit_mb=2048 -max_len=262144 -print_final_stats=1
