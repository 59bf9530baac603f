"""``python -m limbic_ray tune``: a grid over task-file parameters, every point and seed a Ray
Tune trial running ``limbic run --set PATH=VALUE ...``.

The metric is the mean return over the last 10 episodes (also the first solved episode); the
results are a table (``tune.md``, ``tune.json``) and a plot (``tune.svg``: the metric per point,
mean ± std over seeds). Each trial's run folder is written under ``OUT/runs/``.
"""

import itertools
import json
import math
import subprocess
import tempfile
from pathlib import Path

from ray import tune

from .progress import Progress
from .runner import RUN_FILES, limbic_command, write_run_files


class TrialProgress(tune.Callback):
    """One line per finished trial, with the counts and an estimate of the time left."""

    def __init__(self, total: int):
        self.progress = Progress(total)

    def _running(self, trials):
        return sum(1 for t in trials if t.status == "RUNNING")

    def on_trial_complete(self, iteration, trials, trial, **info):
        m = trial.last_result or {}
        what = (f"{label(trial.config['point'])} seed {trial.config['seed']}: mean return "
                f"(last 10) {m.get('mean_return_last10', float('nan')):.1f}")
        self.progress.line(what, self._running(trials))

    def on_trial_error(self, iteration, trials, trial, **info):
        self.progress.line(f"{label(trial.config['point'])} seed {trial.config['seed']} FAILED",
                           self._running(trials), ok=False)
from .svg import bar_chart


def parse_params(params: list) -> list:
    """``["emotion.k=20,40", "emotion.window=500,1000"]`` → the grid of {path: value} points."""
    axes = []
    for p in params:
        path, _, values = p.partition("=")
        if not path or not values:
            raise SystemExit(f"limbic_ray: --param {p}: expected PATH=V1,V2,...")
        axes.append([(path, v) for v in values.split(",")])
    return [dict(point) for point in itertools.product(*axes)]


def label(point: dict) -> str:
    return ",".join(f"{k}={v}" for k, v in point.items())


def metrics(report: dict) -> dict:
    returns = [e["return"] for e in report["episodes"]]
    tail = returns[-10:]
    first = report.get("first_solved_episode")
    return {
        "mean_return_last10": sum(tail) / len(tail),
        "first_solved": None if first is None else first + 1,
        "returns": returns,
    }


def make_trainable(opts, binary: str):
    def trainable(config):
        point, seed = config["point"], config["seed"]
        with tempfile.TemporaryDirectory() as scratch:
            args = ["run", "--task", opts.task, "--method", opts.method, "--seed", str(seed),
                    "--episodes", str(opts.episodes), "--in-process", "--quiet", "--out", scratch]
            if opts.horizon is not None:
                args += ["--horizon", str(opts.horizon)]
            for s in opts.set or []:
                args += ["--set", s]
            for k, v in point.items():
                args += ["--set", f"{k}={v}"]
            proc = subprocess.run([limbic_command(binary)] + args, capture_output=True, text=True)
            if proc.returncode != 0:
                raise RuntimeError(f"limbic run failed ({proc.returncode}): {proc.stderr[-2000:]}")
            files = {n: (Path(scratch) / n).read_bytes().decode("latin-1")
                     for n in RUN_FILES if (Path(scratch) / n).exists()}
        report = json.loads(files["report.json"])
        return {**metrics(report), "files": files}
    return trainable


def mean_std(values):
    values = [v for v in values if v is not None and not math.isnan(v)]
    if not values:
        return float("nan"), float("nan")
    m = sum(values) / len(values)
    return m, math.sqrt(sum((v - m) ** 2 for v in values) / len(values))


def run_tune(opts, worker_binary: str) -> int:
    points = parse_params(opts.param)
    seeds = list(range(opts.seeds))
    out = Path(opts.out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    try:
        from ray.tune import RunConfig
    except ImportError:  # Ray before 2.41
        from ray.train import RunConfig
    tuner = tune.Tuner(
        tune.with_resources(make_trainable(opts, worker_binary), {"cpu": 1}),
        param_space={"point": tune.grid_search(points), "seed": tune.grid_search(seeds)},
        tune_config=tune.TuneConfig(metric="mean_return_last10", mode="max"),
        run_config=RunConfig(storage_path=str(out / "ray"), name="tune", verbose=0,
                             callbacks=[TrialProgress(len(points) * len(seeds))]),
    )
    results = tuner.fit()
    rows, failed = {}, 0
    for r in results:
        if r.error is not None or r.metrics is None or "files" not in r.metrics:
            failed += 1
            print(f"limbic_ray: a trial failed: {r.error}")
            continue
        point, seed = r.config["point"], r.config["seed"]
        files = {n: t.encode("latin-1") for n, t in r.metrics["files"].items()}
        write_run_files(out / "runs" / label(point) / f"seed{seed}", files)
        rows.setdefault(label(point), {})[seed] = {
            "mean_return_last10": r.metrics["mean_return_last10"],
            "first_solved": r.metrics["first_solved"],
        }
    table = []
    for p in points:
        per_seed = rows.get(label(p), {})
        m, s = mean_std([v["mean_return_last10"] for v in per_seed.values()])
        table.append({
            "point": p,
            "seeds": sorted(per_seed),
            "mean_return_last10": m,
            "std": s,
            "per_seed": per_seed,
        })
    report = {"task": opts.task, "method": opts.method, "episodes": opts.episodes,
              "seeds": len(seeds), "metric": "mean return over the last 10 episodes",
              "points": table, "failed_trials": failed}
    (out / "tune.json").write_text(json.dumps(report, indent=2))
    md = [f"Sweep of {opts.task}, method {opts.method}, {len(seeds)} seeds x {opts.episodes} "
          f"episodes; metric: mean return over the last 10 episodes.", "",
          "| point | mean return, last 10 episodes (mean ± std over seeds) | first solved episode per seed |",
          "|---|---:|---|"]
    for row in table:
        firsts = [row["per_seed"][s]["first_solved"] for s in row["seeds"]]
        md.append(f"| {label(row['point'])} | {row['mean_return_last10']:.1f} ± {row['std']:.1f} | "
                  + ", ".join("—" if f is None else str(f) for f in firsts) + " |")
    (out / "tune.md").write_text("\n".join(md) + "\n")
    (out / "tune.svg").write_text(bar_chart(
        f"{opts.task} {opts.method}: mean return over the last 10 episodes",
        [label(r["point"]) for r in table],
        [r["mean_return_last10"] for r in table],
        [r["std"] for r in table]))
    print("\n".join(md))
    print(f"limbic_ray: wrote {out}/tune.md, tune.json, tune.svg and runs/")
    return 1 if failed else 0
