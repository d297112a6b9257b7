#!/usr/bin/env bash
# Coverage-guided fuzzing of every parser a user's file reaches, with AFL++ through cargo-afl
# (stable Rust). Each target runs until it has made EXECS executions or SECONDS have passed,
# two targets at a time (one per core). Crashes and hangs are copied into
# fuzz/regressions/<target>/, which `cargo test` replays.
#
#   scripts/fuzz.sh [EXECS [SECONDS [TARGET...]]]     defaults: 1000000 1800, every target
#
# Work folder: $GENSIM_FUZZ_DIR (default ~/.cache/gensim-rs/fuzz); build folder:
# $GENSIM_FUZZ_TARGET_DIR (default ~/.cache/gensim-rs/fuzz-target).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
execs=${1:-1000000}
seconds=${2:-1800}
shift $(( $# > 2 ? 2 : $# ))
work=${GENSIM_FUZZ_DIR:-$HOME/.cache/gensim-rs/fuzz}
export CARGO_TARGET_DIR=${GENSIM_FUZZ_TARGET_DIR:-$HOME/.cache/gensim-rs/fuzz-target}
jobs=${GENSIM_FUZZ_JOBS:-$(nproc)}

if ! cargo afl --version >/dev/null 2>&1; then
  echo "installing cargo-afl (it builds AFL++ once)" >&2
  cargo install --locked cargo-afl
fi
(cd fuzz/afl && cargo afl build --release --quiet)
bin=$CARGO_TARGET_DIR/release/gensim-fuzz
targets=("$@")
[ ${#targets[@]} -gt 0 ] || mapfile -t targets < <("$bin" --list)

rm -rf "$work/seeds"
"$bin" --seeds "$work/seeds" "$root/assets"

export AFL_NO_UI=1 AFL_SKIP_CPUFREQ=1 AFL_I_DONT_CARE_ABOUT_MISSING_CRASHES=1 AFL_SUPPRESS_HINTS=1
run_one() {
  local t=$1
  rm -rf "$work/out/$t"
  mkdir -p "$work/out"
  cargo afl fuzz -i "$work/seeds/$t" -o "$work/out/$t" -m none -t 2000 -E "$execs" -V "$seconds" \
    -- "$bin" "$t" >"$work/out/$t.log" 2>&1 || echo "$t: afl-fuzz exited with $? (see $work/out/$t.log)" >&2
}
running=0
for t in "${targets[@]}"; do
  run_one "$t" &
  running=$((running + 1))
  if [ "$running" -ge "$jobs" ]; then wait -n; running=$((running - 1)); fi
done
wait

printf '| target | executions | seconds | execs/s | crashes | hangs |\n|---|---:|---:|---:|---:|---:|\n' | tee "$work/summary.md"
found=0
for t in "${targets[@]}"; do
  s=$work/out/$t/default/fuzzer_stats
  if [ ! -f "$s" ]; then echo "| $t | no stats (see $work/out/$t.log) | | | | |" | tee -a "$work/summary.md"; found=1; continue; fi
  get() { awk -F' *: *' -v k="$1" '$1 == k { print $2 }' "$s"; }
  start=$(get start_time); last=$(get last_update)
  n=$(get execs_done); secs=$((last - start))
  printf '| %s | %s | %s | %s | %s | %s |\n' "$t" "$n" "$secs" "$((n / (secs > 0 ? secs : 1)))" \
    "$(get saved_crashes)" "$(get saved_hangs)" | tee -a "$work/summary.md"
  for kind in crashes hangs; do
    for f in "$work/out/$t/default/$kind"/id:*; do
      [ -f "$f" ] || continue
      mkdir -p "fuzz/regressions/$t"
      cp "$f" "fuzz/regressions/$t/$kind-$(sha256sum "$f" | cut -c1-16)"
      found=1
    done
  done
done
if [ "$found" -ne 0 ]; then echo "crashes or hangs were found: see fuzz/regressions/" >&2; exit 1; fi
