#!/usr/bin/env bash
# The network-against-baselines comparison on several held-out draws: for each seed, `gensim eval` of configs/eval.toml
# with that seed, SCENES scenes (15), only the rows lbs+pen, arap, arap+pen and their unguarded
# twins (no refinement rows, one run), then one line per seed: the four halves (energy < ARAP,
# collision < ARAP, energy < LBS + PEN, collision < LBS + PEN) with and without the PEN guard.
#   scripts/held-out-draws.sh 7 11 101            # needs target/release/gensim and the assets
# Env: GENSIM (the binary), SCENES, OUT (work dir, default a temp dir), EXTRA (lines appended
# to each config, e.g. 'checkpoint = "runs/x/best.bpk"').
set -euo pipefail
cd "$(dirname "$0")/.."
gensim=${GENSIM:-${CARGO_TARGET_DIR:-target}/release/gensim}
scenes=${SCENES:-15}
out=${OUT:-$(mktemp -d)}
[ $# -gt 0 ] || { echo "usage: $0 SEED..." >&2; exit 2; }
for seed in "$@"; do
  dir="$out/seed$seed"
  mkdir -p "$dir"
  sed -e "s/^seed = .*/seed = $seed/" -e "s/^scenes = .*/scenes = $scenes/" \
      -e 's/^methods = .*/methods = ["lbs+pen", "arap", "arap+pen"]/' \
      -e 's/^unguarded = .*/unguarded = ["lbs+pen", "arap+pen"]/' \
      -e 's/^refine_iters = .*/refine_iters = []/' -e 's/^reference_iters = .*/reference_iters = 1/' \
      -e 's/^runs = .*/runs = 1/' -e "s#^out_dir = .*#out_dir = \"$dir\"#" configs/eval.toml > "$dir/eval.toml"
  if [ -n "${EXTRA:-}" ]; then printf "%s\n" "$EXTRA" >> "$dir/eval.toml"; fi
  "$gensim" eval --config "$dir/eval.toml" > "$dir/log.txt" 2>&1 || { echo "seed $seed: eval failed, see $dir/log.txt" >&2; exit 1; }
  python3 - "$dir/eval.json" "$seed" <<'PY'
import json, sys
rows = {r["method"]: r for r in json.load(open(sys.argv[1]))}
a = rows["arap"]
def halves(p, l):
    return [p["energy_total"] < a["energy_total"], p["collision_pct"] < a["collision_pct"],
            p["energy_total"] < l["energy_total"], p["collision_pct"] < l["collision_pct"]]
mark = lambda h: "".join("✓" if x else "✗" for x in h)
g = halves(rows["arap+pen"], rows["lbs+pen"])
u = halves(rows["arap+pen unguarded"], rows["lbs+pen unguarded"])
p, l = rows["arap+pen"], rows["lbs+pen"]
print(f"seed {sys.argv[2]}: guarded {mark(g)} unguarded {mark(u)} | arap+pen {p['energy_total']:.1f} "
      f"{p['collision_pct']:.3f}% | arap {a['energy_total']:.1f} {a['collision_pct']:.3f}% | "
      f"lbs+pen {l['energy_total']:.0f} {l['collision_pct']:.3f}%")
PY
done
