#!/usr/bin/env bash
# Builds the reference set once: generates each scene of scenes.txt with `gensim scene` and drapes
# it with the simulator, $JOBS scenes at a time (default: one per core; the simulator runs on
# one). Scenes already simulated are skipped. The set lives outside the repository, in
# $GENSIM_REFERENCE_DIR (default ~/.cache/gensim-rs/reference).
#   tools/reference/build_set.sh [PYTHON]   (PYTHON: an interpreter with newton installed)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
py="${1:-python3}"
gensim="${GENSIM:-${CARGO_TARGET_DIR:-$repo/target}/release/gensim}"
dir="${GENSIM_REFERENCE_DIR:-$HOME/.cache/gensim-rs/reference}"
scenes="${GENSIM_REFERENCE_SCENES:-$here/scenes.txt}"
jobs="${JOBS:-$(nproc 2>/dev/null || echo 1)}"
export WARP_CACHE_PATH="${WARP_CACHE_PATH:-$HOME/.cache/gensim-rs/warp}"
[ -x "$gensim" ] || { echo "no gensim binary at $gensim (cargo build --release -p gensim-cli)" >&2; exit 1; }
[[ "$jobs" =~ ^[1-9][0-9]*$ ]] || { echo "JOBS must be a positive whole number, not '$jobs'" >&2; exit 1; }
mkdir -p "$dir"

simulate() {
  local name="$1"
  echo "$name: simulating"
  if "$py" "$here/simulate.py" "$dir/$name" --quiet > "$dir/$name/simulate.log" 2>&1; then
    echo "$name: $(tail -n 1 "$dir/$name/simulate.log")"
  else
    echo "$name: the simulator failed, see $dir/$name/simulate.log" >&2
  fi
}

while read -r name args; do
  [ -n "$name" ] || continue
  if [ -s "$dir/$name/settle.json" ]; then echo "$name: done"; continue; fi
  # shellcheck disable=SC2086
  (cd "$repo" && "$gensim" scene $args --out "$dir/$name" >/dev/null)
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n || true; done
  simulate "$name" &
done < <(grep -v '^#' "$scenes")
wait
