"""The gensim_rs package: same drape as the CLI, threads in parallel, errors as exceptions.

Run with the package installed (maturin develop, or the built wheel) and GENSIM_BIN naming the
gensim binary: ``GENSIM_BIN=target/release/gensim pytest crates/python/tests``.
"""

import os
import subprocess
import threading
import time

import numpy as np
import pytest

import gensim_rs

GENSIM = os.environ.get("GENSIM_BIN")


def test_lists():
    assert "silk" in gensim_rs.fabrics() and "denim" in gensim_rs.fabrics()
    assert "skirt-long" in gensim_rs.garment_types() and len(gensim_rs.garment_types()) == 9


@pytest.mark.skipif(not GENSIM, reason="GENSIM_BIN is not set")
def test_same_vertices_as_the_cli(tmp_path):
    scene = tmp_path / "scene"
    subprocess.run(
        [GENSIM, "scene", "--garment", "skirt-short", "--vertices", "1000", "--pose", "walk", "--out", str(scene)],
        check=True,
        capture_output=True,
    )
    out = tmp_path / "cli.obj"
    files = [str(scene / f) for f in ("garment_template.obj", "body_template.obj", "body_target.obj")]
    subprocess.run(
        [GENSIM, "drape", "--garment", files[0], "--body-template", files[1], "--body-target", files[2],
         "--fabric", "silk", "--garment-type", "skirt-short", "-o", str(out)],
        check=True,
        capture_output=True,
    )
    garment, template, target = (gensim_rs.read_obj(f) for f in files)
    vertices, report = gensim_rs.drape(garment, template, target, fabric="silk", garment_type="skirt-short")
    cli, _ = gensim_rs.read_obj(out)
    assert vertices.shape == cli.shape == garment[0].shape
    assert np.abs(vertices - cli).max() <= 1e-9
    assert report["stages"] == "arap+refine" and report["metrics"]["collision_pct"] < 1.0
    # The scene folder gives the same drape (the type's pins).
    v2, f2, _ = gensim_rs.drape_scene(scene)
    assert v2.shape == vertices.shape and (f2 == garment[1]).all()


def test_threads_drape_in_parallel():
    scenes = [gensim_rs.make_scene(g, vertices=2000, pose="walk") for g in ("skirt-long", "t-shirt")]

    def one(s):
        gensim_rs.drape(s["garment"], s["body_template"], s["body_target"], garment_type=s["garment_type"])

    one(scenes[0])  # network and fabrics loaded once, outside the timing
    t0 = time.perf_counter()
    for s in scenes:
        one(s)
    in_turn = time.perf_counter() - t0
    threads = [threading.Thread(target=one, args=(s,)) for s in scenes]
    t0 = time.perf_counter()
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    parallel = time.perf_counter() - t0
    print(f"two drapes in turn {in_turn:.3f} s, in two threads {parallel:.3f} s")
    assert parallel < in_turn


def test_errors_are_exceptions_with_the_cli_messages():
    s = gensim_rs.make_scene("skirt-short", vertices=500)
    with pytest.raises(gensim_rs.GensimError, match="fabric"):
        gensim_rs.drape(s["garment"], s["body_template"], s["body_target"], fabric="tweed")
    v, f = s["body_target"]
    with pytest.raises(gensim_rs.GensimError, match="topology|vertices"):
        gensim_rs.drape(s["garment"], s["body_template"], (v[:-1], f[:10]))
    gv, gf = s["garment"]
    bad = gf.copy()
    bad[0, 0] = len(gv) + 5
    with pytest.raises(gensim_rs.GensimError, match="garment"):
        gensim_rs.drape((gv, bad), s["body_template"], s["body_target"])
    with pytest.raises(gensim_rs.GensimError, match="shape"):
        gensim_rs.drape((gv[:, :2], gf), s["body_template"], s["body_target"])
    with pytest.raises(gensim_rs.GensimError):
        gensim_rs.read_obj("/no/such/file.obj")
    huge = gv.copy()
    huge[0] = 1e308
    with pytest.raises(gensim_rs.GensimError, match="1.000e308"):
        gensim_rs.drape((huge, gf), s["body_template"], s["body_target"])
