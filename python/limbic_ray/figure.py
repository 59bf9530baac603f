"""``python -m limbic_ray figure``: a figure's runs as Ray tasks, then the figure itself.

1. ``limbic experiment ... --plan --json`` lists the runs the figure needs, their folders,
   whether a matching report is already there, and the ``limbic run`` arguments of each: the
   plan lives in the harness alone.
2. Every run not yet done becomes a Ray task on any node (``runner.run_limbic``); its files come
   back and are written into its folder. A failed task (the run failed, its process or node
   died) is retried up to ``--retries`` times, each retry reported; one that still fails is
   reported and makes the command fail — never silently dropped.
3. ``limbic experiment`` on the same ``--out`` reuses every run and draws the figure.
"""

import json
import subprocess
import sys
from pathlib import Path

import ray

from .progress import Progress
from .runner import run_limbic, write_run_files


def experiment_args(opts, figure: str) -> list:
    args = ["experiment", "--task", opts.task, "--figure", figure, "--seeds", str(opts.seeds),
            "--episodes", str(opts.episodes), "--out", opts.out]
    for s in opts.set or []:
        args += ["--set", s]
    return args


def plan(opts) -> list:
    out = subprocess.run([opts.limbic] + experiment_args(opts, opts.figure) + ["--plan", "--json"],
                         capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"limbic_ray: the plan failed: {out.stderr.strip()}")
    return json.loads(out.stdout)


def submit(binary: str, run: dict):
    # The run's folder (…/wiring_paper/emotion_h0/seed1) names its scratch folder.
    tag = "_".join(Path(run["dir"]).parts[-3:])
    return run_limbic.remote(binary, run["args"], tag)


def run_figure(opts, runtime_env: dict, worker_binary: str) -> int:
    runs = plan(opts)
    # Seed by seed: Ray starts tasks about in the order they are submitted, so a figure
    # stopped part-way holds every row for its first seeds rather than all seeds of a few rows.
    todo = sorted((r for r in runs if not r["done"]), key=lambda r: r["seed"])
    print(f"limbic_ray: figure {opts.figure} of {opts.task}: {len(runs)} runs, "
          f"{len(runs) - len(todo)} already done, {len(todo)} to run", flush=True)
    if todo:
        ray.init(address=opts.address, runtime_env=runtime_env or None, log_to_driver=False)
        progress = Progress(len(todo))
        pending = {submit(worker_binary, r): (r, 0) for r in todo}
        failures = []
        while pending:
            ready, _ = ray.wait(list(pending), num_returns=1)
            ref = ready[0]
            run, attempt = pending.pop(ref)
            name = f"{run['method']} H={run['horizon']} seed {run['seed']}"
            try:
                result = ray.get(ref)
            except Exception as e:  # a failed run, a killed process, a lost node
                reason = str(e).strip().splitlines()[-1][:300]
                if attempt < opts.retries:
                    print(f"limbic_ray: {name} failed (attempt {attempt + 1}): {reason}; "
                          f"retrying", flush=True)
                    pending[submit(worker_binary, run)] = (run, attempt + 1)
                    continue
                failures.append((name, reason))
                progress.line(f"{name} FAILED after {attempt + 1} attempts", len(pending), ok=False)
                continue
            write_run_files(Path(run["dir"]), result["files"])
            progress.line(f"{name} on {result['node']} ({result['seconds']:.0f} s)", len(pending))
        ray.shutdown()
        if failures:
            for name, reason in failures:
                print(f"limbic_ray: run {name} failed: {reason}", file=sys.stderr)
            print(f"limbic_ray: {len(failures)} of {len(todo)} runs failed; the figure is "
                  f"incomplete (rerun the same command to retry them)", file=sys.stderr)
            return 1
    # Every run is in place: the harness draws the figure, reusing all of them.
    return subprocess.run([opts.limbic] + experiment_args(opts, opts.figure)).returncode
