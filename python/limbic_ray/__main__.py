"""The command line: ``python -m limbic_ray figure ...`` and ``python -m limbic_ray tune ...``."""

import argparse
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path


def common(p):
    p.add_argument("--task", default="cartpole", help="a built-in task or a task file")
    p.add_argument("--episodes", type=int, default=50)
    p.add_argument("--seeds", type=int, default=5)
    p.add_argument("--out", required=True)
    p.add_argument("--set", action="append", help="task-file override PATH=VALUE (repeatable)")
    p.add_argument("--address", default="auto",
                   help="the Ray cluster (`auto`, `HOST:PORT`, or `local` for a new local one)")
    p.add_argument("--limbic", default=None,
                   help="the limbic binary on this machine (default: limbic on PATH, or "
                        "target/release/limbic)")
    p.add_argument("--worker-limbic", default=None,
                   help="the binary's path on the workers when they share a filesystem "
                        "(default: the same as --limbic)")
    p.add_argument("--ship-binary", action="store_true",
                   help="ship the binary to the workers in Ray's runtime environment "
                        "(working_dir) instead of relying on a shared filesystem")


def find_limbic(given):
    if given:
        return str(Path(given).resolve())
    on_path = shutil.which("limbic")
    if on_path:
        return on_path
    local = Path("target/release/limbic")
    if local.exists():
        return str(local.resolve())
    sys.exit("limbic_ray: no limbic binary (build it: cargo build --release; or pass --limbic)")


def stage_binary(limbic: str) -> str:
    """A working directory holding a stripped copy of the binary as `limbic` (Ray uploads it to
    every node of the cluster)."""
    stage = Path(tempfile.mkdtemp(prefix="limbic-ray-stage-"))
    target = stage / "limbic"
    shutil.copy2(limbic, target)
    if shutil.which("strip"):
        subprocess.run(["strip", "--strip-debug", str(target)], check=False)
    target.chmod(0o755)
    return str(stage)


def forget_the_working_directory():
    """`python -m` puts the working directory first on sys.path; in limbic's repository that
    makes its `torch/` crate folder shadow PyTorch for the libraries Ray imports."""
    cwd = str(Path.cwd())
    sys.path[:] = [p for p in sys.path if p not in ("", cwd)]


def main(argv=None) -> int:
    forget_the_working_directory()
    parser = argparse.ArgumentParser(prog="python -m limbic_ray")
    sub = parser.add_subparsers(dest="command", required=True)
    fig = sub.add_parser("figure", help="run a figure's runs as Ray tasks, then draw it")
    common(fig)
    fig.add_argument("--figure", required=True, help="a figure the task file defines (7, change, ...)")
    fig.add_argument("--retries", type=int, default=3, help="retries of a failed run")
    tun = sub.add_parser("tune", help="sweep task-file parameters with Ray Tune")
    common(tun)
    tun.add_argument("--method", default="emotion", choices=["emotion", "mb", "mf", "ilqr"])
    tun.add_argument("--horizon", type=int, default=None)
    tun.add_argument("--param", action="append", required=True,
                     help="PATH=V1,V2,... (repeatable: the grid is their product)")
    opts = parser.parse_args(argv)
    opts.limbic = find_limbic(opts.limbic)
    if opts.address == "local":
        opts.address = None
    # The workers import this package to run its tasks: ship it with them.
    runtime_env = {"py_modules": [str(Path(__file__).resolve().parent)]}
    worker = opts.worker_limbic or opts.limbic
    stage = None
    if opts.ship_binary:
        stage = stage_binary(opts.limbic)
        runtime_env["working_dir"] = stage
        worker = "limbic"  # relative: the task runs in the unpacked working directory
    try:
        if opts.command == "figure":
            from .figure import run_figure
            return run_figure(opts, runtime_env, worker)
        import ray
        ray.init(address=opts.address, runtime_env=runtime_env or None, log_to_driver=False)
        from .tune import run_tune
        code = run_tune(opts, worker)
        ray.shutdown()
        return code
    finally:
        # Ray has uploaded the staged binary by now; the copy is not needed after the run.
        if stage:
            shutil.rmtree(stage, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
