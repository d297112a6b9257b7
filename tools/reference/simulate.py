"""Drape a gensim scene folder with Newton's Style3D cloth solver on the CPU.

The body moves from the template to the target over one second (smoothstep; `--move-seconds`),
carrying the pins with it, then the cloth settles until its kinetic energy stays low. Writes
`reference.obj` (the garment at rest) and `settle.json` (settle statistics) into the output
folder.

    python tools/reference/simulate.py SCENE_DIR [--out DIR] [--move-seconds S] [--max-seconds T]
        [--snapshot-seconds T1,T2,...]

`--snapshot-seconds` also writes the cloth at those simulated times (`state_at_T1s.obj`, ...;
the nearest frame, if the run gets that far), to see how far a long settle moves it.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from sceneio import read_scene, write_obj  # noqa: E402

# Settings measured to give settled references on this machine (../shared notes of the project).
FPS = 60
SUBSTEPS = 2
ITERATIONS = 10
LINEAR_ITERATIONS = 10
PARTICLE_RADIUS_M = 0.004
CONTACT_KE = 1.0e4
CONTACT_KD = 1.0e-2
CONTACT_MU = 0.3
CONTACT_GAP_M = 0.01
MOVE_S = 1.0
MIN_S = 2.5
MAX_S = 40.0
SETTLE_KE_J_PER_KG = 2.0e-7
SETTLE_FRAMES = 10
PIN_MASS_FACTOR = 1.0e4


def smoothstep(t: float) -> float:
    t = min(max(t, 0.0), 1.0)
    return t * t * (3.0 - 2.0 * t)


def simulate(
    scene_dir: Path,
    out_dir: Path,
    max_s: float = MAX_S,
    quiet: bool = False,
    move_s: float = MOVE_S,
    snapshots: tuple[float, ...] = (),
    min_s: float = MIN_S,
) -> dict:
    import warp as wp

    cache = os.environ.get("WARP_CACHE_PATH")
    if cache:
        wp.config.kernel_cache_dir = cache
    wp.config.quiet = True
    wp.init()
    wp.set_device("cpu")
    import newton
    from newton.solvers import SolverStyle3D, style3d

    from geometry import Binding, MeshQuery, flat_triangles, mesh_edges

    sc = read_scene(scene_dir)
    g, gf = sc.garment, sc.garment_faces
    fab = sc.fabric
    builder = newton.ModelBuilder(up_axis=newton.Axis.Y)
    SolverStyle3D.register_custom_attributes(builder)
    builder.default_edge_ke = fab.bending_stiffness_nm
    k = fab.stretch_stiffness_n_m
    panel = flat_triangles(g, gf)
    style3d.add_cloth_mesh(
        builder,
        pos=wp.vec3(0.0, 0.0, 0.0),
        rot=wp.quat_identity(),
        vel=wp.vec3(0.0, 0.0, 0.0),
        vertices=g.tolist(),
        indices=gf.reshape(-1).tolist(),
        density=fab.density_kg_m2,
        panel_verts=panel.tolist(),
        panel_indices=list(range(3 * len(gf))),
        tri_aniso_ke=wp.vec3(k, k, 0.5 * k),
        particle_radius=PARTICLE_RADIUS_M,
    )
    body_mesh = newton.Mesh(sc.body_template, sc.body_faces.reshape(-1), compute_inertia=False, is_solid=False)
    cfg = newton.ModelBuilder.ShapeConfig(mu=CONTACT_MU)
    builder.add_shape_mesh(body=-1, mesh=body_mesh, cfg=cfg)
    model = builder.finalize(device="cpu")
    model.soft_contact_ke = CONTACT_KE
    model.soft_contact_kd = CONTACT_KD
    model.soft_contact_mu = CONTACT_MU
    # The body moves: widen its broad-phase box to cover the whole motion.
    both = np.concatenate([sc.body_template, sc.body_target])
    lo, hi = both.min(axis=0) - 0.05, both.max(axis=0) + 0.05
    model.shape_collision_aabb_lower.assign(np.asarray([lo], dtype=np.float32))
    model.shape_collision_aabb_upper.assign(np.asarray([hi], dtype=np.float32))
    if model.shape_collision_radius is not None:
        model.shape_collision_radius.assign(np.asarray([float(np.linalg.norm(hi - lo))], dtype=np.float32))

    # Pins: Style3D's inactive particles break its self-contact (NaN), so pinned particles stay
    # active but are made PIN_MASS_FACTOR times heavier and, every substep, given the velocity
    # that carries them onto their target, then put exactly there.
    mass = model.particle_mass.numpy().astype(np.float64)
    mass[sc.pins] *= PIN_MASS_FACTOR
    model.particle_mass.assign(mass.astype(np.float32))
    if getattr(model, "particle_inv_mass", None) is not None:
        model.particle_inv_mass.assign(np.where(mass > 0, 1.0 / np.maximum(mass, 1e-30), 0.0).astype(np.float32))
    pin_binding = Binding(MeshQuery(sc.body_template, sc.body_faces), g[sc.pins]) if len(sc.pins) else None

    solver = SolverStyle3D(model, config=SolverStyle3D.Config(iterations=ITERATIONS, linear_iterations=LINEAR_ITERATIONS))
    pipeline = newton.CollisionPipeline(model, soft_contact_gap=CONTACT_GAP_M)
    contacts = pipeline.contacts()
    s0, s1, control = model.state(), model.state(), model.control()

    wmesh = body_mesh.mesh
    free = np.ones(len(g), dtype=bool)
    free[sc.pins] = False
    free_mass = float(mass[free].sum())
    dt = 1.0 / (FPS * SUBSTEPS)
    prev_body = sc.body_template.copy()
    pin_before = g[sc.pins].copy()
    quiet_frames, frame, t0 = 0, 0, time.time()
    ke_log, history = [], []
    max_frames = int(round(max_s * FPS))
    # Frame number -> the snapshot times written after it (the nearest frame, at least the first).
    snapshot_at: dict[int, list[float]] = {}
    for ts in snapshots:
        snapshot_at.setdefault(max(1, int(round(ts * FPS))), []).append(ts)
    while frame < max_frames:
        for s in range(SUBSTEPS):
            t = (frame * SUBSTEPS + s + 1) * dt
            a = smoothstep(t / move_s)
            body = (1.0 - a) * sc.body_template + a * sc.body_target
            wmesh.points.assign(body.astype(np.float32))
            wmesh.velocities.assign(((body - prev_body) / dt).astype(np.float32))
            wmesh.refit()
            prev_body = body
            target = pin_binding.place(body) if pin_binding is not None else None
            if target is not None:
                q, qd = s0.particle_q.numpy(), s0.particle_qd.numpy()
                qd[sc.pins] = (target - q[sc.pins]) / dt - np.array([0.0, -9.81, 0.0]) * dt
                s0.particle_qd.assign(qd)
            pipeline.collide(s0, contacts)
            s0.clear_forces()
            solver.step(s0, s1, control, contacts, dt)
            s0, s1 = s1, s0
            if target is not None:
                q, qd = s0.particle_q.numpy(), s0.particle_qd.numpy()
                q[sc.pins] = target
                qd[sc.pins] = (target - pin_before) / dt
                s0.particle_q.assign(q)
                s0.particle_qd.assign(qd)
                pin_before = target
        frame += 1
        for ts in snapshot_at.get(frame, ()):
            out_dir.mkdir(parents=True, exist_ok=True)
            write_obj(out_dir / f"state_at_{ts:g}s.obj", s0.particle_q.numpy().astype(np.float64), gf)
        v = s0.particle_qd.numpy().astype(np.float64)
        ke = 0.5 * float((mass[free] * (v[free] ** 2).sum(axis=1)).sum())
        ke_log.append(ke)
        if frame % 15 == 0:
            history.append(s0.particle_q.numpy().astype(np.float64))
        t = frame / FPS
        if not np.isfinite(ke):
            break
        if t > move_s and ke < SETTLE_KE_J_PER_KG * free_mass:
            quiet_frames += 1
        else:
            quiet_frames = 0
        if t >= min_s and quiet_frames >= SETTLE_FRAMES:
            break
        if not quiet and frame % 30 == 0:
            print(f"  t={t:.2f}s  KE={ke:.3e} J  ({time.time() - t0:.0f} s)", file=sys.stderr)
    x = s0.particle_q.numpy().astype(np.float64)
    wall = time.time() - t0
    out_dir.mkdir(parents=True, exist_ok=True)
    write_obj(out_dir / "reference.obj", x, gf)

    e, _ = mesh_edges(gf)
    l0 = np.linalg.norm(g[e[:, 0]] - g[e[:, 1]], axis=1)
    strain = np.linalg.norm(x[e[:, 0]] - x[e[:, 1]], axis=1) / np.maximum(l0, 1e-12) - 1.0
    body_q = MeshQuery(sc.body_target, sc.body_faces)
    inside = body_q.inside(x)
    _, _, cp = body_q.closest(x)
    depth = np.linalg.norm(x - cp, axis=1)
    drift = float(np.linalg.norm(x - history[-2], axis=1).max()) if len(history) >= 2 else float("nan")
    stats = {
        "scene": str(scene_dir),
        "finite": bool(np.isfinite(x).all()),
        "simulated_s": frame / FPS,
        "wall_s": wall,
        "steps": frame * SUBSTEPS,
        "settled": quiet_frames >= SETTLE_FRAMES,
        "kinetic_energy_j_per_kg": ke_log[-1] / max(free_mass, 1e-12),
        "drift_mm_last_0p25s": 1e3 * drift,
        "strain_mean": float(np.abs(strain).mean()),
        "strain_p99": float(np.quantile(np.abs(strain), 0.99)),
        "inside_pct": 100.0 * float(inside.mean()),
        "penetration_mm_max": 1e3 * float(depth[inside].max()) if inside.any() else 0.0,
        "n_vertices": len(g),
        "fabric": fab.name,
        "garment_type": sc.garment_type,
        "settings": {
            "fps": FPS, "substeps": SUBSTEPS, "iterations": ITERATIONS, "linear_iterations": LINEAR_ITERATIONS,
            "particle_radius_m": PARTICLE_RADIUS_M, "contact_ke": CONTACT_KE, "contact_kd": CONTACT_KD,
            "contact_mu": CONTACT_MU, "move_s": move_s, "min_s": min_s, "tri_ke_n_m": k, "edge_ke_nm": fab.bending_stiffness_nm,
        },
    }
    (out_dir / "settle.json").write_text(json.dumps(stats, indent=2) + "\n")
    return stats


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scene", type=Path)
    ap.add_argument("--out", type=Path, help="output folder (default: the scene folder)")
    ap.add_argument("--max-seconds", type=float, default=MAX_S, help="simulated time limit")
    ap.add_argument("--min-seconds", type=float, default=MIN_S, help="simulated time before the rest test may stop the run")
    ap.add_argument("--move-seconds", type=float, default=MOVE_S, help="time the body takes from template to target")
    ap.add_argument("--snapshot-seconds", default="", help="comma-separated simulated times to also write the cloth at")
    ap.add_argument("--quiet", action="store_true")
    a = ap.parse_args()
    if not (a.move_seconds > 0.0 and a.max_seconds > 0.0):
        ap.error("--move-seconds and --max-seconds must be positive")
    if not (0.0 <= a.min_seconds < float("inf")):
        ap.error("--min-seconds must be zero or positive and finite (a run still stops at --max-seconds)")
    try:
        snapshots = tuple(float(t) for t in a.snapshot_seconds.split(",") if t.strip())
    except ValueError:
        ap.error(f"--snapshot-seconds: not a list of numbers: {a.snapshot_seconds!r}")
    if any(not (0.0 < t < float("inf")) for t in snapshots):
        ap.error("--snapshot-seconds must be positive and finite")
    stats = simulate(a.scene, a.out or a.scene, a.max_seconds, a.quiet, a.move_seconds, snapshots, a.min_seconds)
    print(json.dumps(stats))


if __name__ == "__main__":
    main()
