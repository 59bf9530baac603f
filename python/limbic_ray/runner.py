"""Running ``limbic`` on a Ray worker and bringing the run's files back to the driver.

The worker needs the ``limbic`` binary and, for the Jaco arm, Debian's Bullet libraries. Either
the cluster shares a filesystem (pass the binary's absolute path), or the driver ships a
working directory with the binary in it (``--working-dir``; Ray's runtime environment unpacks
it on every worker and the task runs there). Either way the task returns the files of the run
folder, and the driver writes them into the experiment's folder: no shared filesystem needed.
"""

import os
import subprocess
import tempfile
import time
from pathlib import Path

import ray

# The files of a run folder worth bringing back (the FMU folder is not made by in-process runs).
RUN_FILES = ("report.json", "traces.json", "last_episode.json", "learning_curve.svg", "weights.json")


def limbic_command(binary: str):
    """The command that starts ``binary`` on this node (made executable if the runtime
    environment's unpacking lost the mode bits)."""
    path = Path(binary)
    if not path.is_absolute():
        path = Path.cwd() / path
    if path.exists() and not os.access(path, os.X_OK):
        path.chmod(0o755)
    return str(path)


def with_out(args: list, out: str) -> list:
    """The run's arguments with its ``--out`` replaced by ``out``."""
    args = list(args)
    i = args.index("--out")
    args[i + 1] = out
    return args


@ray.remote(num_cpus=1, max_retries=0)
def run_limbic(binary: str, args: list, tag: str) -> dict:
    """Run ``limbic <args>`` with its ``--out`` in a fresh scratch folder of the worker's and
    return the run's files (the folder is removed afterwards).

    The folder is new for every attempt (``tag``, the run's folder name, only names it), so
    two runs never share one — not two wirings of one seed, not a retry and the attempt it
    replaces — and nothing is left in the worker's working directory. A non-zero exit (the run
    failed, or its process was killed) raises; the driver retries the run and reports every
    retry (Ray's own retries are off, so that none goes unreported).
    """
    start = time.time()
    with tempfile.TemporaryDirectory(prefix=f"limbic-ray-{tag}-") as scratch:
        run_args = with_out(args, scratch)
        proc = subprocess.run([limbic_command(binary)] + run_args, capture_output=True, text=True)
        if proc.returncode != 0:
            tail = (proc.stderr or proc.stdout)[-2000:]
            raise RuntimeError(
                f"limbic {' '.join(args[:3])} ... exited with {proc.returncode}: {tail}")
        files = {}
        for name in RUN_FILES:
            p = Path(scratch) / name
            if p.exists():
                files[name] = p.read_bytes()
    return {"files": files, "seconds": time.time() - start, "node": ray.util.get_node_ip_address()}


def write_run_files(out_dir: Path, files: dict):
    """Write a run's files atomically (a reader sees the old file or the new one)."""
    out_dir.mkdir(parents=True, exist_ok=True)
    for name, data in files.items():
        target = out_dir / name
        tmp = out_dir / f".{name}.{os.getpid()}.tmp"
        with open(tmp, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, target)
