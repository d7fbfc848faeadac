"""Sweeps on Dask and MPI (docs/python.md "Sweeps on Dask or MPI"): the same
packings and tables as the local executor, nothing lost when a worker dies,
and clear errors (exit 2, no hang) for executors that cannot be used. Each
test bounds its waits and stops every process it started."""
import csv
import os
import signal
import socket
import subprocess
import sys
import time

import numpy as np
import pytest

import granpack

BIN = os.environ["GRANPACK_BIN"]
SWEEP = ["--pressures", "1e5,1e6", "--seeds", "3", "--N", "150"]  # 6 runs of about 0.2 s
WALL_COLUMNS = ("wall_s", "wall_s_mean", "wall_s_se")


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def sweep(out, *extra, timeout=120, env=None):
    return subprocess.run([BIN, "sweep", *SWEEP, "--out", str(out), *extra], capture_output=True, text=True,
                          timeout=timeout, env=env)


def table(path):
    """A sweep table without its wall times (the only columns that may differ)."""
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return [{k: v for k, v in r.items() if k not in WALL_COLUMNS} for r in rows]


def assert_same_sweep(a, b):
    assert table(a / "sweep.csv") == table(b / "sweep.csv")
    assert table(a / "runs.csv") == table(b / "runs.csv")
    for run in os.listdir(a / "runs"):
        pa, pb = granpack.read(str(a / "runs" / run / "packing.h5")), granpack.read(str(b / "runs" / run / "packing.h5"))
        assert np.array_equal(pa.positions, pb.positions) and np.array_equal(pa.cell, pb.cell)  # bit for bit


@pytest.fixture(scope="module")
def local_sweep(tmp_path_factory):
    out = tmp_path_factory.mktemp("local") / "sweep"
    r = sweep(out)
    assert r.returncode == 0, r.stdout + r.stderr
    return out


class DaskCluster:
    """A scheduler and `workers` single-process workers on free ports of 127.0.0.1."""

    def __init__(self, workers, log_dir):
        self.port = free_port()
        self.address = "tcp://127.0.0.1:%d" % self.port
        self.procs = []
        self.log = open(log_dir / "dask.log", "w")
        # This interpreter's Dask: the workers import granpack as it does (an installed package, or PYTHONPATH).
        dask = [sys.executable, "-m", "distributed.cli."]
        self.procs.append(self._start([dask[0], dask[1], dask[2] + "dask_scheduler", "--host", "127.0.0.1", "--port",
                                       str(self.port), "--no-dashboard"]))
        self.workers = [self._start([dask[0], dask[1], dask[2] + "dask_worker", self.address, "--nthreads", "1",
                                     "--no-nanny", "--no-dashboard", "--name", "w%d" % k]) for k in range(workers)]
        self.procs += self.workers
        from distributed import Client
        with Client(self.address, timeout=30) as c:  # bounded: the scheduler and its workers are up
            c.wait_for_workers(workers, timeout=30)

    def _start(self, command):
        return subprocess.Popen(command, stdout=self.log, stderr=subprocess.STDOUT, start_new_session=True)

    def stop(self):
        for p in self.procs:
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGTERM)
        for p in self.procs:
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()
        self.log.close()


@pytest.fixture
def cluster(tmp_path):
    c = DaskCluster(2, tmp_path)
    yield c
    c.stop()


def test_a_dask_sweep_equals_the_local_one(local_sweep, cluster, tmp_path):
    out = tmp_path / "dask"
    r = sweep(out, "--executor", "dask://127.0.0.1:%d" % cluster.port)
    assert r.returncode == 0, r.stdout + r.stderr
    assert_same_sweep(local_sweep, out)


def sweep_hit_after_the_first_run(out, cluster, hit):
    """A Dask sweep (in its own session) that calls hit(sweep process) once
    its first run is back; its exit code and output."""
    p = subprocess.Popen([BIN, "sweep", *SWEEP, "--out", str(out), "--executor", "dask://127.0.0.1:%d" % cluster.port],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True)
    lines = []
    try:
        for line in p.stdout:
            lines.append(line)
            if line.startswith("sweep: [1/"):
                hit(p)
                break
        lines += p.stdout.readlines()
        code = p.wait(timeout=120)
    finally:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()
    return code, "".join(lines)


def test_a_worker_killed_mid_sweep_loses_nothing(local_sweep, cluster, tmp_path):
    out = tmp_path / "dask_killed"
    code, output = sweep_hit_after_the_first_run(out, cluster, lambda p: os.killpg(cluster.workers[0].pid, signal.SIGKILL))
    assert code == 0, output
    assert cluster.workers[0].poll() is not None  # it really died
    assert_same_sweep(local_sweep, out)


def test_a_killed_dask_sweep_resumes_like_a_local_one(local_sweep, cluster, tmp_path):
    out = tmp_path / "dask_resumed"
    # The whole sweep stopped: the command and its executor's server.
    sweep_hit_after_the_first_run(out, cluster, lambda p: os.killpg(p.pid, signal.SIGTERM))
    assert not (out / "sweep.csv").exists()  # it really stopped before the end
    r = subprocess.run([BIN, "sweep", "--resume", str(out)], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "on dask://" in r.stdout  # the executor it started with
    assert_same_sweep(local_sweep, out)


def test_a_scheduler_that_dies_mid_sweep_stops_it_with_the_finished_runs_kept(local_sweep, cluster, tmp_path):
    out = tmp_path / "dask_lost"
    code, output = sweep_hit_after_the_first_run(out, cluster, lambda p: os.killpg(cluster.procs[0].pid, signal.SIGKILL))
    assert code == 2 and "runs that finished are kept" in output, output  # not a table of failed runs
    assert not (out / "sweep.csv").exists()
    r = subprocess.run([BIN, "sweep", "--resume", str(out), "--executor", "local"], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr
    assert_same_sweep(local_sweep, out)


def test_a_reproduction_on_dask_draws_the_local_ones_tables(cluster, tmp_path):
    # The smallest scale (about 15 s each way): every figure's data table is
    # the same, byte for byte, when the jobs ran on the cluster.
    runs = {}
    for name, extra in (("local", []), ("dask", ["--executor", "dask://127.0.0.1:%d" % cluster.port])):
        out = tmp_path / name
        r = subprocess.run([BIN, "reproduce", "--scale", "tiny", "--out", str(out), *extra], capture_output=True, text=True,
                           timeout=300)
        assert r.returncode == 0, r.stdout + r.stderr
        runs[name] = out / "figures"
    tables = sorted(f for f in os.listdir(runs["local"]) if f.endswith(".csv"))
    assert len(tables) > 10
    for f in tables:
        assert (runs["local"] / f).read_bytes() == (runs["dask"] / f).read_bytes(), f


def test_an_mpi_sweep_equals_the_local_one(local_sweep, tmp_path):
    out = tmp_path / "mpi"
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1", OMPI_MCA_rmaps_base_oversubscribe="1")
    r = subprocess.run(["mpirun", "-n", "3", "--oversubscribe", "-x", "PYTHONPATH", "-x", "GRANPACK_BIN", sys.executable, "-m",
                        "mpi4py.futures", "-m", "granpack.sweep", *SWEEP, "--out", str(out)],
                       capture_output=True, text=True, timeout=120, env=env)
    assert r.returncode == 0, r.stdout + r.stderr
    assert_same_sweep(local_sweep, out)


def test_executors_that_cannot_be_used_exit_2_and_name_what_is_wrong(tmp_path):
    dead = free_port()  # nothing listens there
    t0 = time.monotonic()
    r = sweep(tmp_path / "dead", "--executor", "dask://127.0.0.1:%d" % dead)
    assert r.returncode == 2 and "no Dask scheduler answered within 10 s" in r.stderr, r.stderr
    assert time.monotonic() - t0 < 30  # the 10 s connection timeout, not a hang
    assert not (tmp_path / "dead").exists()  # bad input leaves nothing behind
    r = sweep(tmp_path / "bad", "--executor", "dask:/127.0.0.1")
    assert r.returncode == 2 and "not an executor" in r.stderr, r.stderr
    r = sweep(tmp_path / "mpi", "--executor", "mpi")
    assert r.returncode == 2 and "mpirun -n K" in r.stderr, r.stderr
    # The packages shadowed by modules that fail to import, as on a machine without them.
    shadow = tmp_path / "shadow"
    shadow.mkdir()
    (shadow / "distributed.py").write_text("raise ImportError('No module named distributed')\n")
    (shadow / "mpi4py.py").write_text("raise ImportError('No module named mpi4py')\n")
    env = dict(os.environ, PYTHONPATH=os.environ["PYTHONPATH"] + os.pathsep + str(shadow))
    r = sweep(tmp_path / "nodask", "--executor", "dask://127.0.0.1:%d" % dead, env=env)
    assert r.returncode == 2 and "needs Debian's python3-distributed" in r.stderr, r.stderr
    r = subprocess.run([sys.executable, "-m", "granpack.sweep", "--executor", "mpi", *SWEEP, "--out", str(tmp_path / "nompi")],
                       capture_output=True, text=True, timeout=60, env=env)
    assert r.returncode == 2 and "needs Debian's python3-mpi4py" in r.stderr, r.stderr
