"""Drape a `gensim batch` manifest with Ray Data over the gensim_rs package.

    python crates/python/examples/ray_batch.py jobs.jsonl out/ [--num-cpus N]

Each manifest line is a job as for `gensim batch` (a scene folder, or garment and bodies as
OBJ files, with optional id, fabric, garment_type, stages, refine_iters); relative paths are
taken from the manifest's folder. Ray spreads the jobs over its workers (one machine here,
a cluster with `ray start`); each writes `out/garments/ID.obj`, and the driver writes
`out/results.jsonl` with the report or the error of every job.
"""

import argparse
import json
import os
import sys


def drape_job(row):
    import gensim_rs  # imported in the worker

    job = json.loads(row["line"])
    base, out, name = row["base"], row["out"], job.get("id") or f"job-{row['job']:06d}"
    at = lambda p: os.path.join(base, p)  # noqa: E731
    try:
        # The job's settings where it has them, the package's defaults (the default drape) where not.
        kw = {k: job[k] for k in ("stages", "refine_iters") if k in job}
        if "scene" in job:
            vertices, faces, report = gensim_rs.drape_scene(at(job["scene"]), **kw)
        else:
            garment = gensim_rs.read_obj(at(job["garment"]))
            template = gensim_rs.read_obj(at(job["body_template"]))
            target = gensim_rs.read_obj(at(job["body_target"]))
            faces = garment[1]
            vertices, report = gensim_rs.drape(
                garment, template, target,
                fabric=job.get("fabric", "cotton"), garment_type=job.get("garment_type", "skirt-long"), **kw)
        path = f"garments/{name}.obj"
        gensim_rs.write_obj(os.path.join(out, path), vertices, faces)
        result = {"job": row["job"], "id": name, "garment": path, "report": report}
    except Exception as e:  # a bad job is a result line, never the end of the batch
        result = {"job": row["job"], "id": name, "error": str(e)}
    return {"result": json.dumps(result)}


def run(manifest, out, num_cpus=None):
    import ray

    # Workers import this file's drape_job and gensim_rs from the driver's paths.
    here = os.path.dirname(os.path.abspath(__file__))
    path = os.pathsep.join([here] + [p for p in sys.path if p])
    ray.init(num_cpus=num_cpus, ignore_reinit_error=True, include_dashboard=False,
             runtime_env={"env_vars": {"PYTHONPATH": path}})
    base = os.path.dirname(os.path.abspath(manifest))
    os.makedirs(os.path.join(out, "garments"), exist_ok=True)
    with open(manifest) as f:
        rows = [{"job": i + 1, "line": line, "base": base, "out": os.path.abspath(out)}
                for i, line in enumerate(f) if line.strip()]
    results = ray.data.from_items(rows).map(drape_job).take_all()
    with open(os.path.join(out, "results.jsonl"), "w") as f:
        for r in sorted(results, key=lambda r: json.loads(r["result"])["job"]):
            f.write(r["result"] + "\n")
    return [json.loads(r["result"]) for r in results]


if __name__ == "__main__":
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("manifest")
    p.add_argument("out")
    p.add_argument("--num-cpus", type=int, default=None)
    a = p.parse_args()
    done = run(a.manifest, a.out, a.num_cpus)
    failed = sum("error" in r for r in done)
    print(f"{len(done)} jobs: {len(done) - failed} draped, {failed} failed")
    sys.exit(0)
