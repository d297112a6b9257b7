"""Drapes every scene of the reference set with gensim and scores each stage against the
simulator: writes docs/results/reference.md, reference.json and a picture per scene (the
default drape beside the simulator's rest state).

    python tools/reference/report.py [--scenes LIST --set DIR] [--gensim BIN] [--out docs/results]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from sceneio import REPO, read_obj, read_scene  # noqa: E402

# Each row: its key in reference.json, its label, the `gensim drape` arguments. The pictures
# show DEFAULT.
ROWS = [
    ("arap", "arap", ["--stages", "arap"]),
    ("arap+pen", "arap+pen", ["--stages", "arap+pen"]),
    ("arap+refine", "default drape (arap+refine)", ["--stages", "arap+refine"]),
    ("arap+pen+refine", "arap+pen+refine, the default K", ["--stages", "arap+pen+refine"]),
    ("arap+refine K=150", "default, K = 150", ["--stages", "arap+refine", "--refine-iters", "150"]),
]
STAGES = [key for key, _, _ in ROWS]
LABEL = {key: label for key, label, _ in ROWS}
ARGS = {key: args for key, _, args in ROWS}
DEFAULT = "arap+refine"


def scene_names(set_dir: Path, scenes: Path) -> list[str]:
    names = []
    for line in scenes.read_text().splitlines():
        if line.strip() and not line.startswith("#"):
            name = line.split()[0]
            if (set_dir / name / "settle.json").is_file():
                names.append(name)
    return names


def network_args(args: list[str], has_pen: bool) -> list[str]:
    """`args` for a drape with the network; without it, less `--checkpoint M` (gensim refuses a
    model it would not use)."""
    if has_pen:
        return args
    out, skip = [], False
    for arg in args:
        if skip:
            skip = False
        elif arg == "--checkpoint":
            skip = True
        else:
            out.append(arg)
    return out


def run(cmd: list[str]) -> str:
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed: {p.stderr.strip()}")
    return p.stdout


def main() -> None:
    import warp as wp

    wp.config.quiet = True
    from geometry import MeshQuery
    from score import score

    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    default_bin = Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target")) / "release" / "gensim"
    ap.add_argument("--scenes", type=Path, default=Path(__file__).parent / "scenes.txt", help="the scene list of the set")
    ap.add_argument("--set", type=Path, default=Path(os.environ.get("GENSIM_REFERENCE_DIR", Path.home() / ".cache/gensim-rs/reference")))
    ap.add_argument("--gensim", type=Path, default=default_bin)
    ap.add_argument("--out", type=Path, default=REPO / "docs" / "results")
    ap.add_argument("--no-pictures", action="store_true")
    ap.add_argument("--drape-args", default="", help="more arguments for every `gensim drape`, e.g. \"--checkpoint M\"")
    a = ap.parse_args()
    names = scene_names(a.set, a.scenes)
    if not names:
        raise SystemExit(f"no simulated scenes in {a.set} (tools/reference/build_set.sh)")
    pictures = a.out / "reference"
    pictures.mkdir(parents=True, exist_ok=True)
    # A K given in --drape-args replaces every row's, so the fixed-K row is left out.
    run_stages = [st for st in STAGES if not ("--refine-iters" in a.drape_args.split() and "--refine-iters" in ARGS[st])]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for name in names:
            scene = a.set / name
            settle = json.loads((scene / "settle.json").read_text())
            reference, _ = read_obj(scene / "reference.obj")
            sc = read_scene(scene)
            body = MeshQuery(sc.body_target, sc.body_faces)
            for stages in run_stages:
                out = Path(tmp) / f"{name}-{stages.replace(' ', '-')}.obj"
                report = json.loads(run([str(a.gensim), "drape", "--scene", str(scene), *ARGS[stages], "-o", str(out),
                                         "--json", *network_args(a.drape_args.split(), "+pen" in ARGS[stages][1])]))
                draped, _ = read_obj(out)
                s = score(scene, draped, reference, sc, body)
                s.update(scene=name, stages=stages, ms=report["stage_ms"]["total"], sim_s=settle["wall_s"],
                         sim_settled=settle["settled"], sim_time_s=settle["simulated_s"],
                         sim_drift_mm=settle["drift_mm_last_0p25s"], sim_inside_pct=settle["inside_pct"])
                rows.append(s)
                print(f"{name:28s} {stages:16s} err {s['vertex_error_mm']:6.1f} mm  chamfer {s['chamfer_mm']:5.1f} mm  "
                      f"inside {s['inside_pct']:.2f} %  {s['ms']:.0f} ms", file=sys.stderr)
                if stages == DEFAULT and not a.no_pictures:
                    run([str(a.gensim), "render", str(out), str(scene / "body_target.obj"), "-o", str(pictures / f"{name}_gensim.png"), "--size", "160"])
            if not a.no_pictures:
                run([str(a.gensim), "render", str(scene / "reference.obj"), str(scene / "body_target.obj"), "-o", str(pictures / f"{name}_simulator.png"), "--size", "160"])
    (a.out / "reference.json").write_text(json.dumps(rows, indent=1) + "\n")
    write_markdown(a.out / "reference.md", rows, names, a.drape_args.strip(), a.scenes.name)


def write_markdown(path: Path, rows: list[dict], names: list[str], drape_args: str = "", scenes: str = "scenes.txt") -> None:
    # Every row's label says what --drape-args added to its drapes.
    def label(stages):
        return LABEL[stages] + (f" with `{drape_args}`" if drape_args else "")

    def mean(stages, key):
        return statistics.fmean(r[key] for r in rows if r["stages"] == stages)

    def median(stages, key):
        return statistics.median(r[key] for r in rows if r["stages"] == stages)

    lines = [
        "# Drapes against a cloth simulator",
        "",
        f"{len(names)} scenes of `tools/reference/{scenes}`, each draped by Newton's Style3D solver",
        "(`tools/reference/simulate.py`: the body moves from the template to the target in 1 s, then the",
        "cloth settles, for up to 40 s) and by gensim. Error: mean vertex distance to the simulator's",
        "rest state; chamfer: symmetric mean vertex-to-surface distance; inside: vertices inside the body by",
        "winding number; crossed: garment faces that a garment edge passes through (the cloth crossing",
        "itself); strain: mean |stretch| of the free edges; hem: mean height of the free",
        "boundary minus the simulator's. Times on this project's 2-core CPU machine (gensim: the whole",
        *(["`gensim drape` run; the simulator: its wall time). Reproduce: `tools/reference/build_set.sh`,",
           "then `python tools/reference/report.py`."] if scenes == "scenes.txt" else
          ["`gensim drape` run; the simulator: its wall time). Reproduce:",
           f"`GENSIM_REFERENCE_SCENES=tools/reference/{scenes} GENSIM_REFERENCE_DIR=DIR tools/reference/build_set.sh`,",
           f"then `python tools/reference/report.py --scenes tools/reference/{scenes} --set DIR --out OUT`."]),
        "",
        "| stages | mean error mm | mean chamfer mm | worst inside % | mean crossed % | mean free-edge strain | median ms |",
        "|---|---:|---:|---:|---:|---:|---:|",
    ]
    for st in [st for st in STAGES if any(r["stages"] == st for r in rows)]:
        worst = max(r["inside_pct"] for r in rows if r["stages"] == st)
        lines.append(f"| {label(st)} | {mean(st, 'vertex_error_mm'):.1f} | {mean(st, 'chamfer_mm'):.1f} | {worst:.2f} | "
                     f"{mean(st, 'self_crossed_pct'):.2f} | {mean(st, 'free_edge_strain'):.4f} | {median(st, 'ms'):.0f} |")
    sim = statistics.median(r["sim_s"] for r in rows if r["stages"] == STAGES[0])
    ref_strain = statistics.fmean(r["reference_free_edge_strain"] for r in rows if r["stages"] == STAGES[0])
    ref_crossed = statistics.fmean(r["reference_self_crossed_pct"] for r in rows if r["stages"] == STAGES[0])
    lines += [f"| simulator | 0 | 0 | | {ref_crossed:.2f} | {ref_strain:.4f} | {1e3 * sim:.0f} |", "", "## Every scene", "",
              "| scene | stages | error mm | chamfer mm | inside % | crossed % | strain | hem mm | ms |",
              "|---|---|---:|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        if r["stages"] == STAGES[0]:
            how = ("settled" if r["sim_settled"] else "still moving") + f" at {r['sim_time_s']:.1f} s"
            lines.append(f"| {r['scene']} | simulator ({how}, {r['sim_drift_mm']:.1f} mm in its last 0.25 s) | | | "
                         f"{r['sim_inside_pct']:.2f} | {r['reference_self_crossed_pct']:.2f} | {r['reference_free_edge_strain']:.4f} | | "
                         f"{1e3 * r['sim_s']:.0f} |")
        lines.append(f"| {r['scene']} | {label(r['stages'])} | {r['vertex_error_mm']:.1f} | {r['chamfer_mm']:.1f} | "
                     f"{r['inside_pct']:.2f} | {r['self_crossed_pct']:.2f} | {r['free_edge_strain']:.4f} | "
                     f"{r['hem_height_diff_mm']:+.1f} | {r['ms']:.0f} |")
    lines += ["", "## Pictures: the default drape (left) and the simulator (right)", ""]
    for n in names:
        lines.append(f"**{n}**  ")
        lines.append(f"![gensim](reference/{n}_gensim.png) ![simulator](reference/{n}_simulator.png)")
        lines.append("")
    path.write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
