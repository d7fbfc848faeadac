"""Sweeps on an existing distributed engine (docs/python.md "Sweeps on Dask or MPI").

`granpack sweep` plans the runs (granpack command lines) and builds the
tables; this module runs those jobs on a concurrent.futures executor and
sends each job's files back through its future, so no filesystem is shared
with the workers. Each worker needs the same granpack binary at the same
path (the same build, for the same bits), and this package.

    granpack sweep --executor dask://HOST:PORT ...
        starts `python3 -m granpack.sweep --serve dask://HOST:PORT`, which
        takes the jobs on stdin and answers each on stdout.
    mpirun -n K /usr/bin/python3 -m mpi4py.futures -m granpack.sweep ...
    python3 -m granpack.sweep [--executor local|dask://HOST:PORT] ...
        the whole sweep: `granpack sweep ...` runs as a child whose jobs
        this process serves (on MPI: K - 1 worker processes).

Executors: "local" (processes on this machine), "dask://HOST:PORT" (a Dask
distributed scheduler; connection timeout 10 s), "mpi" (mpi4py.futures).
Bad executors exit 2 with a message that names what is wrong or missing.
"""
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

# Options whose value names an input file or folder (shipped to the worker)
# and the folder the job writes (shipped back).
_INPUT_FILES = ("--in", "--config")
_INPUT_DIRS = ("--resume",)
_OUTPUT_DIRS = ("--out", "--resume")
CONNECT_TIMEOUT_S = 10
# Variables an executor sets for its workers that change a job's speed:
# Dask's nanny sets MALLOC_TRIM_THRESHOLD_=65536, which slows granpack by
# about 30 % (docs/performance.md). Jobs get the driver's values instead
# (None: unset), and one OpenMP thread each, as the local pool runs them.
_DRIVER_ENVIRONMENT = ("MALLOC_TRIM_THRESHOLD_", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS")


class ExecutorError(Exception):
    """An executor that cannot be used (exit 2)."""


def _read_tree(root):
    files = {}
    for folder, _, names in os.walk(root):
        for name in names:
            path = os.path.join(folder, name)
            with open(path, "rb") as f:
                files[os.path.relpath(path, root)] = f.read()
    return files


def _write_tree(root, files):
    # summary.json last: a run folder with a summary is a finished run to a
    # resumed sweep, so it must not appear before the files it sums up.
    for rel, data in sorted(files.items(), key=lambda item: os.path.basename(item[0]) == "summary.json"):
        path = os.path.join(root, rel)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path + ".part", "wb") as f:
            f.write(data)
        os.replace(path + ".part", path)


def run_job(binary, arguments, inputs, environment):
    """Runs one granpack command line in a private folder (on a worker).

    inputs: {argument index: ("file", bytes) | ("dir", {relpath: bytes})};
    environment: {name: value, or None to unset} over the worker's.
    Returns the exit code, the output (stdout and stderr), the files of the
    folder the job wrote, its wall time and the host."""
    work = tempfile.mkdtemp(prefix="granpack-job-")
    try:
        args = list(arguments)
        out_index = None
        for k in range(len(args) - 1):
            if args[k] in _OUTPUT_DIRS:
                out_index = k + 1
        for k, (kind, data) in inputs.items():
            local = os.path.join(work, "input%d" % k)
            if kind == "file":
                with open(local, "wb") as f:
                    f.write(data)
            else:
                _write_tree(local, data)
            args[k] = local
        if out_index is not None:
            if out_index not in inputs:
                args[out_index] = os.path.join(work, "output")
        env = dict(os.environ, OMP_NUM_THREADS="1")
        for name, value in environment.items():
            if value is None:
                env.pop(name, None)
            else:
                env[name] = value
        t0 = time.monotonic()
        run = subprocess.run([binary] + args, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, env=env)
        wall = time.monotonic() - t0
        files = _read_tree(args[out_index]) if out_index is not None and os.path.isdir(args[out_index]) else {}
        return {"exit_code": run.returncode, "output": run.stdout, "files": files, "wall_s": wall, "host": os.uname().nodename}
    finally:
        shutil.rmtree(work, ignore_errors=True)


def _job_inputs(arguments):
    inputs = {}
    for k in range(len(arguments) - 1):
        option, value = arguments[k], arguments[k + 1]
        if option in _INPUT_FILES:
            with open(value, "rb") as f:
                inputs[k + 1] = ("file", f.read())
        elif option in _INPUT_DIRS:
            inputs[k + 1] = ("dir", _read_tree(value))
    return inputs


def _output_dir(arguments):
    out = None
    for k in range(len(arguments) - 1):
        if arguments[k] in _OUTPUT_DIRS:
            out = arguments[k + 1]
    return out


def parse_executor(url):
    """("local", None) | ("dask", "HOST:PORT") | ("mpi", None); ExecutorError otherwise."""
    if url in ("local", "mpi"):
        return url, None
    m = re.fullmatch(r"dask://([A-Za-z0-9._-]+|\[[0-9A-Fa-f:]+\]):([0-9]{1,5})", url)
    if m and 0 < int(m.group(2)) < 65536:
        return "dask", "%s:%s" % (m.group(1), m.group(2))
    raise ExecutorError("--executor %s: not an executor: use local, dask://HOST:PORT or (under mpirun) mpi" % url)


def make_executor(url, workers=None):
    """A concurrent.futures-style executor for the URL (ExecutorError when it cannot be had)."""
    kind, address = parse_executor(url)
    if kind == "local":
        from concurrent.futures import ProcessPoolExecutor
        return ProcessPoolExecutor(max_workers=workers)
    if kind == "dask":
        try:
            from distributed import Client
        except ImportError as e:
            raise ExecutorError("--executor %s: the Dask executor needs Debian's python3-distributed (%s)" % (url, e))
        try:
            client = Client("tcp://" + address, timeout=CONNECT_TIMEOUT_S, set_as_default=False)
        except Exception as e:  # OSError, TimeoutError, CommClosedError, ...
            raise ExecutorError("--executor %s: no Dask scheduler answered within %d s (%s)" % (url, CONNECT_TIMEOUT_S, e))
        return client.get_executor(pure=False)
    try:
        from mpi4py.futures import MPIPoolExecutor
    except ImportError as e:
        raise ExecutorError("--executor mpi: needs Debian's python3-mpi4py with OpenMPI (%s)" % e)
    return MPIPoolExecutor()


def serve(executor, binary, jobs_in, outcomes_out):
    """Runs the jobs `granpack sweep` sends (JSON lines on jobs_in, ended by
    {"end": true}) and answers each, as it ends, on outcomes_out."""
    from concurrent.futures import FIRST_COMPLETED, wait
    # The job function by its package name: run as `-m granpack.sweep`
    # this file is __main__, which the workers cannot import.
    from granpack.sweep import run_job as job_function
    environment = {name: os.environ.get(name) for name in _DRIVER_ENVIRONMENT}
    pending = {}
    for line in jobs_in:
        job = json.loads(line)
        if job.get("end"):
            break
        future = executor.submit(job_function, binary, job["arguments"], _job_inputs(job["arguments"]), environment)
        pending[future] = job
    while pending:
        done, _ = wait(list(pending), return_when=FIRST_COMPLETED)
        for future in done:
            job = pending.pop(future)
            try:
                r = future.result()
            except Exception as e:  # not the run's failure: the executor's (scheduler gone, binary missing)
                raise ExecutorError("the executor could not run %s (%r)"
                                    % (" ".join(job["arguments"][:1]), e))
            out = _output_dir(job["arguments"])
            if out is not None:
                _write_tree(out, r["files"])
            with open(job["log"], "wb") as f:
                f.write(r["output"])
            outcomes_out.write(json.dumps({"index": job["index"], "exit_code": r["exit_code"], "started": True,
                                           "wall_s": r["wall_s"]}) + "\n")
            outcomes_out.flush()


def _binary():
    if os.environ.get("GRANPACK_BIN"):
        return os.environ["GRANPACK_BIN"]
    from . import _build
    return _build.BINARY


def _under_mpi():
    try:
        from mpi4py import MPI
    except ImportError:
        return False
    return MPI.COMM_WORLD.Get_size() > 1


def main(argv):
    args = list(argv)
    if args[:1] == ["--serve"]:
        if len(args) < 4 or args[2] != "--binary":
            print("granpack.sweep: usage: --serve EXECUTOR --binary PATH", file=sys.stderr)
            return 2
        try:
            executor = make_executor(args[1])
        except ExecutorError as e:
            print("granpack: error: %s" % e, file=sys.stderr)
            return 2
        try:
            serve(executor, args[3], sys.stdin, sys.stdout)
        except ExecutorError as e:
            print("granpack: error: %s" % e, file=sys.stderr)
            return 1
        finally:
            executor.shutdown(wait=False)
        return 0
    url = None
    if "--executor" in args:
        k = args.index("--executor")
        if k + 1 >= len(args):
            print("granpack: error: --executor needs a value: local, dask://HOST:PORT or mpi", file=sys.stderr)
            return 2
        url = args[k + 1]
        del args[k:k + 2]
    if url is None:
        url = "mpi" if _under_mpi() else "local"
    try:
        executor = make_executor(url)
    except ExecutorError as e:
        print("granpack: error: %s" % e, file=sys.stderr)
        return 2
    binary = _binary()
    # The sweep runs as a child; its jobs come to this process on one pipe
    # and the outcomes go back on another.
    jobs_r, jobs_w = os.pipe()
    outcomes_r, outcomes_w = os.pipe()
    child = subprocess.Popen([binary, "sweep"] + args + ["--executor", "pipe:%d,%d" % (outcomes_r, jobs_w)],
                             pass_fds=(outcomes_r, jobs_w))
    os.close(outcomes_r)
    os.close(jobs_w)
    try:
        with os.fdopen(jobs_r, "r") as jobs_in, os.fdopen(outcomes_w, "w") as outcomes_out:
            try:
                serve(executor, binary, jobs_in, outcomes_out)
            except BrokenPipeError:
                pass  # the sweep stopped (a rejected run); its exit status says why
            except ExecutorError as e:
                print("granpack: error: %s" % e, file=sys.stderr)  # the sweep reads the missing outcomes
    finally:
        code = child.wait()
        executor.shutdown(wait=False)
    return code


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
