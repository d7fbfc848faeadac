"""import granpack (docs/python.md): round trips, the same results as the
command line on the same packing, views that are views, bad input that
raises the right error. Run by ctest (tests/python/CMakeLists.txt) with
PYTHONPATH at the build's python/ and GRANPACK_BIN the granpack command."""
import gc
import json
import os
import subprocess

import numpy as np
import pytest

import granpack

DATA = os.environ["GRANPACK_TEST_DATA"]
PACKING = os.path.join(DATA, "3d_frictionless", "packing.h5")


@pytest.fixture(scope="module")
def packing():
    return granpack.read(PACKING)


def granpack_cli(*args, cwd):
    run = subprocess.run([os.environ["GRANPACK_BIN"], *args], cwd=cwd, capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr


def test_arrays_have_the_packings_shapes(packing):
    n = packing.N
    assert packing.dim == 3
    assert packing.positions.shape == (n, 3) and packing.velocities.shape == (n, 3) and packing.spins.shape == (n, 3)
    assert packing.radii.shape == (n,) and packing.cell.shape == (3, 3)
    c = packing.contacts()
    m = len(c["i"])
    assert m > 0 and c["branch"].shape == (m, 3) and c["force"].shape == (m, 3)
    # Newton's third law closes each grain's balance: the packing is at rest
    # to its stored force ratio 1e-10 of the mean contact force, so the sum
    # over contacts of the force on each grain is ~1e-10 of a mean force.
    net = np.zeros((n, 3))
    np.add.at(net, c["j"], c["force"])
    np.add.at(net, c["i"], -c["force"])
    assert np.abs(net).max() < 1e-8 * c["normal_force"].mean()


def test_views_are_read_only_views_that_outlive_the_name(packing):
    a, b = packing.positions, packing.positions
    assert np.shares_memory(a, b)  # two copies would not share memory
    assert not a.flags.writeable
    with pytest.raises(ValueError):
        a[0, 0] = 0.0
    p = granpack.read(PACKING)
    radii = p.radii
    first = radii[0]
    del p
    gc.collect()
    assert radii[0] == first  # the array holds the Packing alive


def test_round_trips(packing, tmp_path):
    h5 = tmp_path / "copy.h5"
    packing.write(str(h5))
    again = granpack.read(str(h5))
    assert np.array_equal(again.positions, packing.positions)  # the state file is bitwise
    assert np.array_equal(again.radii, packing.radii)
    dump = tmp_path / "copy.dump"
    packing.write(str(dump))
    back = granpack.read(str(dump))
    # Reading sorts grains spatially: match them by id. A dump holds
    # positions wrapped into the cell, in 17 significant digits: equal to a
    # few ulps of the cell side.
    order, back_order = np.argsort(packing.ids), np.argsort(back.ids)
    assert np.array_equal(packing.ids[order], back.ids[back_order])
    L = np.diag(packing.cell)
    d = back.positions[back_order] - packing.positions[order]
    d -= L * np.round(d / L)
    assert np.abs(d).max() < 4 * np.finfo(float).eps * L.max()
    assert np.array_equal(back.radii[back_order], packing.radii[order])
    # A LAMMPS data file (atom_style sphere) holds the same 17 digits, and
    # the density the masses follow from.
    data = tmp_path / "copy.data"
    packing.write(str(data))
    again = granpack.read(str(data))
    again_order = np.argsort(again.ids)
    d = again.positions[again_order] - packing.positions[order]
    d -= L * np.round(d / L)
    assert np.abs(d).max() < 4 * np.finfo(float).eps * L.max()
    assert np.array_equal(again.radii[again_order], packing.radii[order])
    assert np.allclose(again.masses[again_order], packing.masses[order], rtol=4 * np.finfo(float).eps, atol=0)


def test_moduli_equal_the_command_lines(packing, tmp_path):
    granpack_cli("moduli", "--in", PACKING, "--method", "linear", "--alpha", "0,1", "--out", str(tmp_path / "m"), cwd=tmp_path)
    cli = json.loads((tmp_path / "m" / "summary.json").read_text())
    py = granpack.moduli(packing, alpha=[0, 1])
    for alpha in ("0", "1"):
        for key in ("K", "mu", "K_affine", "mu_affine", "poisson", "v_p", "v_s"):
            assert py["linear"][alpha][key] == cli["linear"][alpha][key]  # the same functions, bit for bit
        assert np.array_equal(py["linear"][alpha]["B"], np.array(cli["linear"][alpha]["B"]))


def test_strain_step_moduli_equal_the_command_lines(packing, tmp_path):
    granpack_cli("moduli", "--in", PACKING, "--method", "dynamic", "--alpha", "1", "--out", str(tmp_path / "m"), cwd=tmp_path)
    cli = json.loads((tmp_path / "m" / "summary.json").read_text())
    records = []
    py = granpack.moduli(packing, alpha=[1], method="dynamic", progress=records.append)
    assert list(py["dynamic"]) == ["1"] and list(cli["dynamic"]) == ["1"]  # keyed by alpha, also for one
    for key in ("K", "mu", "K_affine", "mu_affine", "poisson", "v_p", "v_s", "converged"):
        assert py["dynamic"]["1"][key] == cli["dynamic"]["1"][key]  # the same strain steps, bit for bit
    assert np.array_equal(py["dynamic"]["1"]["B"], np.array(cli["dynamic"]["1"]["B"]))
    log = [json.loads(l) for l in (tmp_path / "m" / "log.jsonl").read_text().splitlines()]
    assert [(r["test"], r["sign"], r["steps"]) for r in records] == [(r["test"], r["sign"], r["steps"]) for r in log]


def test_modes_equal_the_command_lines(packing, tmp_path):
    granpack_cli("modes", "--in", PACKING, "--no-plots", "--out", str(tmp_path / "modes"), cwd=tmp_path)
    cli = json.loads((tmp_path / "modes" / "summary.json").read_text())
    py = granpack.modes(packing)
    for key in ("dofs", "zero_modes", "unstable_modes", "omega_star", "debye", "mean_participation"):
        assert py[key] == cli[key]
    omega2 = np.loadtxt(tmp_path / "modes" / "modes.csv", delimiter=",", skiprows=1, usecols=1)
    # modes.csv holds 12 significant digits
    assert np.allclose(py["omega2"], omega2, rtol=1e-11, atol=1e-11 * np.abs(omega2).max())


def test_analyze_equals_the_command_lines(packing, tmp_path):
    granpack_cli("analyze", "--in", PACKING, "--zeta", "--chains", "--out", str(tmp_path / "a"), cwd=tmp_path)
    cli = json.loads((tmp_path / "a" / "summary.json").read_text())
    py = granpack.analyze(packing, zeta=True, chains=True)
    for key in ("Z", "Z_nonrattler", "phi"):
        assert py[key] == cli[key]
    assert np.array_equal(py["contacts_per_grain"]["count"], cli["contacts_per_grain"]["count"])
    assert np.array_equal(py["force_distribution"]["P"], cli["force_distribution"]["P"])
    assert np.array_equal(py["fabric"]["tensor"], np.array(cli["fabric"]["tensor"]))
    for key in ("mu_full", "transition", "weak_network_Z"):
        assert py["zeta"][key] == cli["zeta"][key]  # the same library call, bit for bit
    zeta = np.loadtxt(tmp_path / "a" / "zeta.csv", delimiter=",", skiprows=1)
    # zeta.csv holds mu in 10 significant digits
    assert np.allclose(py["zeta"]["table"]["mu"], zeta[:, 2], rtol=1e-9, atol=0)
    assert py["chains"]["spanning"] == cli["chains"]["spanning"]
    chains = np.loadtxt(tmp_path / "a" / "chains.csv", delimiter=",", skiprows=1, ndmin=2)
    assert len(py["chains"]["segments"]["force"]) == len(chains)
    with pytest.raises(ValueError, match="chain_axis = w"):
        granpack.analyze(packing, chains=True, chain_axis="w")


def granpack_json(*args):
    run = subprocess.run([os.environ["GRANPACK_BIN"], *args], capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr
    return json.loads(run.stdout)


def test_theories_equal_the_command_lines(packing):
    # The same report functions: the same JSON, number for number.
    assert granpack.theory.emt(packing=packing) == granpack_json("theory", "emt", "--in", PACKING)
    assert granpack.theory.scema(p=1e6, phi=0.63, contacts=[(5, 1), (7, 1)]) == granpack_json(
        "theory", "scema", "--p", "1e6", "--phi", "0.63", "--contacts-per-grain", "5:1,7:1")
    assert granpack.theory.gap(a1=2000.0, fit=[(1e5, 2e8), (1e6, 5e8)]) == granpack_json(
        "theory", "gap", "--a1", "2000", "--fit", "1e5:2e8,1e6:5e8")
    assert granpack.theory.acoustics(v_p=400.0, v_s=250.0) == granpack_json("theory", "acoustics", "--v-p", "400", "--v-s", "250")
    assert granpack.theory.emt(corrected=True, p=1e6)["crossover_pressure"] > 0
    with pytest.raises(ValueError, match="nu_g = 0.7"):
        granpack.theory.emt(nu_g=0.7)
    with pytest.raises(ValueError, match="directions = sideways"):
        granpack.theory.single_particle(directions="sideways")


def test_bad_input_raises_value_error_naming_the_argument(packing, tmp_path):
    with pytest.raises(ValueError, match="alpha = 2"):
        granpack.moduli(packing, alpha=[2])
    with pytest.raises(ValueError, match="method = fast: must be dynamic, linear or both"):
        granpack.moduli(packing, method="fast")
    with pytest.raises(ValueError, match=r"strain = 0.1: amplitudes must lie in \(0, 1e-2\]"):
        granpack.moduli(packing, method="dynamic", strain=[0.1])
    with pytest.raises(ValueError, match="bins = 0"):
        granpack.modes(packing, bins=0)
    with pytest.raises(ValueError, match="polarisation = 'up'"):
        granpack.sound(packing, polarisation="up")
    with pytest.raises(ValueError, match="sample too short"):
        granpack.sound(packing)
    with pytest.raises(ValueError, match="mpi, lammps and mpi_launcher are for engine = lammps"):
        granpack.sound(packing, mpi=2)
    with pytest.raises(ValueError, match="LAMMPS '/nonexistent/lmp' not found"):
        granpack.sound(packing, engine="lammps", lammps="/nonexistent/lmp", lammps_dir=str(tmp_path))
    with pytest.raises(ValueError, match="unknown extension"):
        packing.write(str(tmp_path / "x.xyz"))
    with pytest.raises(ValueError, match="threads = 0"):
        granpack.set_threads(0)
    granpack.set_threads(1)
    granpack.set_threads("auto")


def test_python_users_get_the_exceptions_and_types_they_expect(packing, tmp_path):
    # Scalars where a list is allowed, numpy scalars among them: the same
    # result as the one-item list.
    one = granpack.moduli(packing, alpha=[1])
    for alpha in (1, 1.0, np.float64(1)):
        assert granpack.moduli(packing, alpha=alpha)["linear"]["1"]["K"] == one["linear"]["1"]["K"]
    assert granpack.moduli(packing, alpha=np.array([0.0, 1.0]))["linear"].keys() == {"0", "1"}
    # Keys as the docstring says: the shortest text that reads back as alpha.
    assert set(granpack.moduli(packing, alpha=[0.5, 1 / 3])["linear"]) == {"0.5", repr(1 / 3)}
    # A path is a packing.
    assert granpack.moduli(PACKING, alpha=1)["linear"]["1"]["K"] == one["linear"]["1"]["K"]
    # Wrong types: TypeError with a plain message naming the argument.
    with pytest.raises(TypeError, match=r"^p = '1e5': expected a number$"):
        granpack.theory.emt(p="1e5")
    with pytest.raises(TypeError, match=r"^alpha = 'one': expected a number or a sequence of numbers$"):
        granpack.moduli(packing, alpha="one")
    with pytest.raises(TypeError, match=r"^packing = 3: expected a granpack.Packing"):
        granpack.moduli(3)
    # Files: FileNotFoundError for one that is not there, a plain word for a directory.
    with pytest.raises(FileNotFoundError, match="no-such-file.h5: no such file"):
        granpack.read(str(tmp_path / "no-such-file.h5"))
    with pytest.raises(ValueError, match="a directory, not a packing file"):
        granpack.read(str(tmp_path))
    # Tensors are arrays.
    m = packing.measures()
    assert isinstance(m["stress"], np.ndarray) and m["stress"].shape == (3, 3)
    assert np.isclose(np.trace(m["stress"]) / 3, m["p"], rtol=1e-12)  # p = tr(sigma)/3 (docs/conventions.md)
    assert isinstance(one["linear"]["1"]["C"], np.ndarray)
    # N = -5: the library's refusal, not a pybind TypeError.
    with pytest.raises(ValueError, match=r"N = -5: need at least one grain"):
        granpack.prepare(N=-5)
    # A count written as a float is a count (N=1e4, as --N 1e4); a fraction or a string is a plain TypeError.
    assert granpack.prepare(N=60.0, p=1e6, seed=1)["packing"].N == 60
    for bad in (60.5, "60"):
        with pytest.raises(TypeError, match=r"^N = .*: expected a whole number"):
            granpack.prepare(N=bad, p=1e6)


def test_a_packing_out_of_balance_raises_convergence_error(packing, tmp_path):
    dump = tmp_path / "moved.dump"
    packing.write(str(dump))
    lines = dump.read_text().splitlines()
    first_atom = lines.index(next(l for l in lines if l.startswith("ITEM: ATOMS"))) + 1
    fields = lines[first_atom].split()
    columns = lines[first_atom - 1].split()[2:]
    x = columns.index("x")
    fields[x] = repr(float(fields[x]) + 0.05 * packing.radii.mean())  # one grain pushed by 5 % of a radius
    lines[first_atom] = " ".join(fields)
    dump.write_text("\n".join(lines) + "\n")
    moved = granpack.read(str(dump))
    with pytest.raises(granpack.ConvergenceError, match="not at equilibrium"):
        granpack.modes(moved)


def test_prepare_makes_the_command_lines_packing(tmp_path):
    granpack_cli("prepare", "--N", "150", "--p", "1e5", "--seed", "4", "--out", str(tmp_path / "prep"), cwd=tmp_path)
    cli = json.loads((tmp_path / "prep" / "summary.json").read_text())
    records = []
    py = granpack.prepare(N=150, p=1e5, seed=4, progress=records.append)
    assert py["converged"] and py["equilibrium"]["verdict"] == cli["equilibrium"]["verdict"]
    for key in ("p", "phi", "Z", "Z_nonrattler", "unbalanced_force_ratio", "steps", "newton_iterations"):
        assert py[key] == cli[key]  # the same library run, bit for bit
    from_file = granpack.read(str(tmp_path / "prep" / "packing.h5"))
    assert np.array_equal(py["packing"].positions, from_file.positions)
    assert np.array_equal(py["packing"].cell, from_file.cell)
    # The progress records are log.jsonl's lines, and the trajectory its points.
    log = [json.loads(l) for l in (tmp_path / "prep" / "log.jsonl").read_text().splitlines()]
    assert [r["step"] for r in records] == [r["step"] for r in log]
    assert list(py["trajectory"]["step"]) == [r["step"] for r in log]
    assert py["trajectory"]["p"][-1] == cli["p"]


def test_prepare_refuses_bad_input_naming_the_argument():
    with pytest.raises(ValueError, match=r"p = 0: the target pressure must be > 0"):
        granpack.prepare(N=150, p=0)
    with pytest.raises(ValueError, match=r"N = 10: too few grains"):
        granpack.prepare(N=10)
    with pytest.raises(ValueError, match=r"aspect: side ratio 0 must be"):
        granpack.prepare(N=150, aspect=[1, 1, 0])
    with pytest.raises(ValueError, match=r"max_steps = 0"):
        granpack.prepare(N=150, max_steps=0)
    with pytest.raises(ValueError, match=r"protocol = 'squeeze'|protocol = squeeze"):
        granpack.prepare(N=150, protocol="squeeze")


def test_prepare_out_of_budget_raises_convergence_error_with_the_last_state():
    # 3000 iterations leave the 150 grains of the test above far from
    # balance (it needs about 10,000): the run must say so, not return.
    with pytest.raises(granpack.ConvergenceError, match="step budget spent") as caught:
        granpack.prepare(N=150, p=1e5, seed=4, max_steps=3000)
    last = caught.value.result
    assert not last["converged"] and last["equilibrium"]["verdict"] == "not at equilibrium"
    assert last["packing"].N == 150 and last["steps"] <= 3000


def granpack_cli_run(*args, cwd):
    """The command's exit code and its output (stdout and stderr)."""
    run = subprocess.run([os.environ["GRANPACK_BIN"], *args], cwd=cwd, capture_output=True, text=True)
    return run.returncode, run.stdout + run.stderr


def test_prepare_outcomes_are_the_command_lines(tmp_path):
    # One run, two front ends: the same refusal, blow-up, spent budget and
    # converged 2D packing (the same library path, workflow/prepare_job.h).
    # A 2D pressure beyond the model (the old default 1e5, read as N/m):
    code, text = granpack_cli_run("prepare", "--dim", "2", "--N", "300", "--p", "1e5", "--out", str(tmp_path / "high"),
                                  cwd=tmp_path)
    assert code == 2 and "beyond the model" in text and not (tmp_path / "high").exists()
    with pytest.raises(ValueError, match=r"p = 100000: beyond the model"):
        granpack.prepare(N=300, dim=2, p=1e5)
    # The overlap guard tripped by a step far too large (the damped dynamics):
    # the same step of the same trajectory.
    args = dict(N=200, p=1e5, seed=3, relaxer="damped", time_step=9e-7)
    code, text = granpack_cli_run("prepare", "--N", "200", "--p", "1e5", "--seed", "3", "--relaxer", "damped",
                                  "--time-step", "9e-7", "--out", str(tmp_path / "blow"), cwd=tmp_path)
    assert code == 1 and "blow-up at step" in text
    step = text.split("blow-up at step ")[1].split(":")[0]
    with pytest.raises(granpack.ConvergenceError, match="blow-up at step " + step + ":"):
        granpack.prepare(**args)
    # A wall-time budget spent before equilibrium: not converged, with the last state.
    code, text = granpack_cli_run("prepare", "--N", "2000", "--max-time", "0.5", "--out", str(tmp_path / "slow"), cwd=tmp_path)
    assert code == 1 and "wall-time budget --max-time 0.5 s spent" in text
    with pytest.raises(granpack.ConvergenceError, match=r"wall-time budget max_time = 0.5 s spent") as caught:
        granpack.prepare(N=2000, max_time=0.5)
    assert not caught.value.result["converged"] and caught.value.result["packing"].N == 2000
    # The default 2D run: 20 N/m, amorphous, the same bits.
    granpack_cli("prepare", "--dim", "2", "--N", "300", "--seed", "2", "--out", str(tmp_path / "d2"), cwd=tmp_path)
    cli = json.loads((tmp_path / "d2" / "summary.json").read_text())
    py = granpack.prepare(N=300, dim=2, seed=2)
    assert cli["p_target"] == py["p_target"] == 20.0
    assert cli["structure"] == py["structure"] == "amorphous"
    assert np.array_equal(py["packing"].positions, granpack.read(str(tmp_path / "d2" / "packing.h5")).positions)


def test_a_two_dimensional_dump_reads_back_as_two_dimensional(tmp_path):
    planar = granpack.read(os.path.join(DATA, "2d_frictionless", "packing.h5"))
    planar.write(str(tmp_path / "c2d.dump"))
    back = granpack.read(str(tmp_path / "c2d.dump"))  # no dim: the file's own (every grain at z = 0)
    assert back.dim == 2 and back.N == planar.N
    assert granpack.read(str(tmp_path / "c2d.dump"), dim=3).dim == 3  # as asked
