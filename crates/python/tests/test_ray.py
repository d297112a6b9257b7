"""The Ray example drapes a manifest on a local Ray (skipped when ray is not installed)."""

import json
import os
import sys

import pytest

ray = pytest.importorskip("ray", reason="ray is not installed")

import gensim_rs  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "examples"))
import ray_batch  # noqa: E402


def test_ray_drapes_a_manifest(tmp_path):
    for g in ("skirt-short", "top"):
        gensim_rs.make_scene(g, vertices=500, pose="walk", out=tmp_path / g)
    jobs = [{"scene": "skirt-short"}, {"scene": "top", "id": "top"}, {"scene": "missing"},
            {"garment": "top/garment_template.obj", "body_template": "top/body_template.obj",
             "body_target": "top/body_target.obj", "garment_type": "top", "fabric": "silk"}]
    manifest = tmp_path / "jobs.jsonl"
    manifest.write_text("".join(json.dumps(j) + "\n" for j in jobs))
    done = ray_batch.run(str(manifest), str(tmp_path / "out"), num_cpus=2)
    ray.shutdown()
    assert sorted(r["job"] for r in done) == [1, 2, 3, 4]
    assert [r["job"] for r in done if "error" in r] == [3]
    for r in done:
        if "garment" in r:
            assert (tmp_path / "out" / r["garment"]).is_file()
    lines = (tmp_path / "out" / "results.jsonl").read_text().splitlines()
    assert len(lines) == 4
