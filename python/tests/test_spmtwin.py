"""The Python bindings against the reference values and the C++ command line; bad input
raises ValueError naming the argument. Run by ctest (python_tests) with PYTHONPATH at the
built module."""
import csv
import json
import os
import subprocess

import numpy as np
import pytest

import spmtwin

OK = spmtwin.STATUS.index("ok")


def names(codes):
    return [spmtwin.STATUS[c] for c in codes]

SOURCE = os.environ.get("SPMTWIN_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
POSES = os.path.join(SOURCE, "tests", "data", "master_poses.csv")


def reference():
    with open(POSES, newline="") as f:
        rows = list(csv.DictReader(f))
    quats = np.array([[float(r[k]) for k in ("qw", "qx", "qy", "qz")] for r in rows])
    joints = np.full((len(rows), len(spmtwin.JOINTS)), np.nan)
    for i, r in enumerate(rows):
        for j, name in enumerate(spmtwin.JOINTS):
            if name in r:
                joints[i, j] = float(r[name])
    dexterity = np.array([float(r["dexterity"]) for r in rows])
    return quats, joints, dexterity


def cli_rows(*args):
    """The rows (dicts) of the CSV that `spmtwin ARGS...` writes to standard output."""
    cli = os.environ.get("SPMTWIN_CLI")
    if cli is None:
        pytest.fail("SPMTWIN_CLI is not set (ctest sets it to the spmtwin program)")
    out = subprocess.run([cli, *args], capture_output=True, text=True, check=True).stdout
    return list(csv.DictReader(out.splitlines()))


def quaternions_of(rows):
    return np.array([[float(r[k]) for k in ("qw", "qx", "qy", "qz")] for r in rows])


def angle_between(q1, q2):
    """The rotation angle between rows of unit quaternions, robust near 0 (atan2, not acos)."""
    q1 = q1 / np.linalg.norm(q1, axis=1, keepdims=True)
    q2 = q2 / np.linalg.norm(q2, axis=1, keepdims=True)
    sign = np.where(np.sum(q1 * q2, axis=1) < 0.0, -1.0, 1.0)[:, None]
    return 2.0 * np.arctan2(np.linalg.norm(q1 - sign * q2, axis=1), np.linalg.norm(q1 + sign * q2, axis=1))


def test_ikm_reproduces_the_reference_joint_angles():
    quats, joints, _ = reference()
    q, status = spmtwin.ikm(spmtwin.Geometry(), quats)
    assert status.dtype == np.int8 and np.all(status == OK)
    known = ~np.isnan(joints)
    wrapped = np.angle(np.exp(1j * (q[known] - joints[known])))
    assert np.max(np.abs(wrapped)) < 1e-9


@pytest.mark.parametrize("method", ["classic", "improved", "serial", "fused"])
def test_every_forward_model_reproduces_the_reference_poses(method):
    quats, _, _ = reference()
    geometry = spmtwin.Geometry()
    joints, _ = spmtwin.ikm(geometry, quats)
    solved, status = spmtwin.fkm(geometry, method, joints)
    assert all(s in ("ok", "near_singular") for s in names(status))
    assert np.max(angle_between(solved, quats)) < 1e-9
    assert np.all(solved[:, 0] >= 0.0)  # w >= 0, as in the files


def test_the_fused_covariance_comes_with_its_pose_and_is_the_command_lines():
    quats, _, _ = reference()
    geometry = spmtwin.Geometry()
    joints, _ = spmtwin.ikm(geometry, quats)
    solved, cov, status = spmtwin.fkm(geometry, "fused", joints, covariance=True)
    assert cov.shape == (len(quats), 3, 3) and np.all(status == OK)
    assert np.allclose(cov, np.transpose(cov, (0, 2, 1)))  # symmetric
    assert np.all(np.linalg.eigvalsh(cov) > 0.0)           # positive definite
    with pytest.raises(ValueError, match="covariance: only the fused method"):
        spmtwin.fkm(geometry, "classic", joints, covariance=True)
    rows = cli_rows("fkm", "--method", "fused", "--details", "--in", POSES)
    from_cli = np.array([[float(r[k]) for k in ("cov_xx", "cov_xy", "cov_xz", "cov_yy", "cov_yz",
                                                "cov_zz")] for r in rows])
    ours = cov[:, [0, 0, 0, 1, 1, 2], [0, 1, 2, 1, 2, 2]]
    assert np.max(np.abs(ours - from_cli) / np.abs(cov).max()) < 1e-9


def test_fkm_equals_the_command_line_to_1e_12():
    quats, _, _ = reference()
    geometry = spmtwin.Geometry()
    joints, _ = spmtwin.ikm(geometry, quats)
    solved, _ = spmtwin.fkm(geometry, "classic", joints, track=True)
    from_cli = quaternions_of(cli_rows("fkm", "--method", "classic", "--track", "--in", POSES))
    assert np.max(angle_between(solved, from_cli)) < 1e-12


def test_an_identified_geometry_reads_as_the_command_line_does(tmp_path):
    """An identified file (offsets, a play, leg errors written by hand, as spmtwin calibrate
    writes them): fkm corrects the rows and reads them through the identified legs, as
    `spmtwin fkm --geometry` does, to 1e-12; the nominal reading of the same rows differs."""
    nominal_file = os.path.join(SOURCE, "models", "master_default.yaml")
    identified = tmp_path / "identified.yaml"
    identified.write_text(open(nominal_file).read() + (
        "identified:\n"
        "  joint_offsets_rad: {t1A: 0.002, t2B: -0.003}\n"
        "  joint_harmonics_rad: {t2B: {cos: 0.01, sin: -0.005}}\n"
        "  joint_plays_rad: {t2B: 0.0025}\n"
        "  leg_errors_rad: {B: {alpha: 0.0015}, C: {beta: -0.001}}\n"))
    geometry = spmtwin.Geometry.from_file(str(identified))
    assert geometry.identified and not spmtwin.Geometry.from_file(nominal_file).identified
    quats, _, _ = reference()
    joints, _ = spmtwin.ikm(spmtwin.Geometry(), quats)
    bench = tmp_path / "rows.csv"
    with open(bench, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(spmtwin.JOINTS)
        w.writerows(joints.tolist())
    for method in ("classic", "improved", "serial", "fused"):
        solved, status = spmtwin.fkm(geometry, method, joints)
        assert np.all(status == OK), names(status)
        from_cli = quaternions_of(cli_rows("fkm", "--method", method, "--geometry",
                                           str(identified), "--in", str(bench)))
        assert np.max(angle_between(solved, from_cli)) < 1e-12, method
        nominal, _ = spmtwin.fkm(spmtwin.Geometry(), method, joints)
        assert np.max(angle_between(solved, nominal)) > 1e-4, method


def test_jacobian_and_dexterity_match_the_reference():
    quats, _, dexterity = reference()
    J, eta, status = spmtwin.jacobian(spmtwin.Geometry(), quats)
    assert J.shape == (len(quats), 3, 3)
    assert np.all(status == OK)
    assert np.max(np.abs(eta - dexterity)) < 1e-9


def test_a_failed_pose_has_nan_beside_its_status():
    geometry = spmtwin.Geometry()
    joints = np.tile(geometry.home_joints, (2, 1))
    joints[1, 5] += 3.0  # theta1B far off: no assembly
    solved, status = spmtwin.fkm(geometry, "classic", joints)
    assert status[0] == OK
    if names(status)[1] not in ("ok", "near_singular"):
        assert np.all(np.isnan(solved[1]))


@pytest.mark.parametrize("call, argument", [
    (lambda g: spmtwin.fkm(g, "classic", np.zeros((3, 4))), "joints: expected an N x 11"),
    (lambda g: spmtwin.fkm(g, "classic", np.zeros(11)), "joints: expected an N x 11"),
    (lambda g: spmtwin.fkm(g, "classic", [[0.0] * 11]), "joints: expected a numpy array"),
    (lambda g: spmtwin.fkm(g, "classic", np.array([["a"] * 11])), "joints: expected a numeric"),
    (lambda g: spmtwin.fkm(g, "classic", np.full((1, 11), np.nan)), "joints: row 0 holds a non-finite"),
    (lambda g: spmtwin.fkm(g, "magic", np.zeros((1, 11))), "method: unknown method 'magic'"),
    (lambda g: spmtwin.ikm(g, np.array([[2.0, 0, 0, 0]])), "quaternions: row 0 is not a unit"),
    (lambda g: spmtwin.jacobian(g, np.zeros((2, 3))), "quaternions: expected an N x 4"),
])
def test_bad_input_raises_value_error_naming_the_argument(call, argument):
    with pytest.raises(ValueError, match=argument.replace("(", r"\(")):
        call(spmtwin.Geometry())


def test_a_bad_geometry_file_raises_value_error(tmp_path):
    default = open(os.path.join(SOURCE, "models", "master_default.yaml")).read()
    bad = tmp_path / "bad.yaml"
    bad.write_text(default.replace("alpha_deg: 40", "alpha_deg: 400"))
    assert "alpha_deg: 400" in bad.read_text()
    with pytest.raises(ValueError, match="alpha"):
        spmtwin.Geometry.from_file(str(bad))


def test_run_scenario_returns_the_summary(tmp_path):
    scenario = tmp_path / "s.yaml"
    scenario.write_text(f"duration_s: 0.2\nmodel: {SOURCE}/models/master.xml\n"
                        "hand: {kind: random, seed: 1, segment_s: 0.2}\n")
    summary = spmtwin.run_scenario(str(scenario), out=str(tmp_path / "out"))
    assert summary["status"] == "ok"
    assert summary["ticks"] == 200
    assert json.load(open(tmp_path / "out" / "summary.json"))["ticks"] == 200
    log = spmtwin.load_log(str(tmp_path / "out" / "log.csv"))
    assert log["time_s"].dtype == np.float64 and len(log["time_s"]) == 200
    assert np.all(np.diff(log["time_s"]) > 0)
    assert set(log["classic_status"]) <= set(spmtwin.STATUS)
    # The readings under the names spmtwin.fkm takes: the log replays through the bindings.
    joints = np.stack([log[name] for name in spmtwin.JOINTS], axis=1)
    solved, _ = spmtwin.fkm(spmtwin.Geometry(), "serial", joints)
    logged = np.stack([log["serial_" + c] for c in ("qw", "qx", "qy", "qz")], axis=1)
    assert np.max(angle_between(solved, logged)) < 1e-12
    with pytest.raises(ValueError, match="cannot open"):
        spmtwin.load_log(str(tmp_path / "none.csv"))
    with pytest.raises(ValueError, match="duration_s"):
        bad = tmp_path / "bad.yaml"
        bad.write_text("duration_s: -1\n")
        spmtwin.run_scenario(str(bad))


def test_run_scenario_takes_settings_as_the_command_line_does(tmp_path):
    scenario = tmp_path / "s.yaml"
    scenario.write_text(f"duration_s: 0.2\nmodel: {SOURCE}/models/master.xml\n"
                        "hand: {kind: random, seed: 1, segment_s: 0.2}\n"
                        "controllers: [{builtin: fkm_monitor, params: {methods: [serial]}}]\n")
    summary = spmtwin.run_scenario(str(scenario), out=str(tmp_path / "out"),
                                   settings={"duration_s": 0.1, "controllers[0].params.methods": ["classic"]})
    assert summary["ticks"] == 100
    assert summary["settings"] == ["duration_s=0.1", 'controllers[0].params.methods=["classic"]']
    assert "classic" in summary["methods"] and "serial" not in summary["methods"]
    with pytest.raises(ValueError, match="duration_s: "):
        spmtwin.run_scenario(str(scenario), out=str(tmp_path / "bad"), settings={"duration_s": -1})
    with pytest.raises(ValueError, match="no \\[3\\]"):
        spmtwin.run_scenario(str(scenario), out=str(tmp_path / "bad"),
                             settings={"controllers[3].params.methods": ["classic"]})


def short_scenario(tmp_path, duration_s=0.1, extra=""):
    scenario = tmp_path / "twin.yaml"
    scenario.write_text(f"duration_s: {duration_s}\nmodel: {SOURCE}/models/master.xml\n"
                        "hand: {kind: random, seed: 1, segment_s: 0.2}\nlog_solve_time: false\n"
                        + extra)
    return str(scenario)


def same(a, b):
    """Equal numbers, or both NaN."""
    return a == b or (isinstance(a, float) and isinstance(b, float) and np.isnan(a) and np.isnan(b))


def test_the_stepped_twin_with_no_commands_is_the_run_tick_for_tick(tmp_path):
    scenario = short_scenario(tmp_path)
    spmtwin.run_scenario(scenario, out=str(tmp_path / "out"))
    log = spmtwin.load_log(str(tmp_path / "out" / "log.csv"))
    twin = spmtwin.Twin(scenario)
    obs = twin.observation()
    assert obs["tick"] == 0 and twin.time_s == 0.0 and twin.status == "running"
    ticks = 0
    while True:
        assert set(obs) - {"tick"} == set(log), "the observation is the log's row"
        for column, values in log.items():
            assert same(obs[column], values[ticks]), f"tick {ticks}, {column}"
        ticks += 1
        obs = twin.step()
        if twin.done:
            break
    assert ticks == len(log["time_s"]) == 100
    assert twin.status == "ok"
    with pytest.raises(RuntimeError, match="the run has ended"):
        twin.step()
    first = twin.reset()  # the same run again
    assert first["tick"] == 0 and all(same(first[c], log[c][0]) for c in log)


def test_a_command_acts_for_its_control_period_on_top_of_the_scenario(tmp_path):
    scenario = short_scenario(tmp_path)
    free, pushed = spmtwin.Twin(scenario), spmtwin.Twin(scenario)
    motor = [i for i, name in enumerate(pushed.actuators) if "1A" in name]
    assert len(motor) == 1, pushed.actuators
    torque = np.zeros(len(pushed.actuators))
    torque[motor[0]] = 0.05  # N m on leg A's base motor, for one tick
    for _ in range(10):
        free.step(), pushed.step()
    assert np.array_equal(free.qpos, pushed.qpos)
    assert np.array_equal(free.ctrl, pushed.ctrl)  # what the scenario's controllers set
    a, b = free.step(), pushed.step(torque)
    # One period (1 ms) of 0.05 N m moves the motor's joint; nothing had moved it before.
    assert b["t1A"] != a["t1A"]
    assert free.ctrl[motor[0]] == 0.0 and pushed.ctrl[motor[0]] == 0.0  # the next tick: zero again
    for _ in range(20):
        a, b = free.step(), pushed.step()
    assert abs(b["gt_psi_rad"] - a["gt_psi_rad"]) > 1e-6


def test_the_stepped_twin_refuses_bad_commands_naming_them(tmp_path):
    twin = spmtwin.Twin(short_scenario(tmp_path))
    n = len(twin.actuators)
    for bad, message in [(np.zeros(n + 1), "ctrl: expected"), (np.zeros((n, 1)), "ctrl: expected"),
                         (np.array(["a"] * n), "ctrl: expected numbers"),
                         (np.full(n, np.nan), r"ctrl\[0\] is not finite"), ("abc", "ctrl"),
                         (np.ones(n), r"\(hand_finger\) is the hand's actuator")]:
        with pytest.raises(ValueError, match=message):
            twin.step(bad)
    assert twin.tick == 0, "a refused command steps nothing"
    twin.step([0.0] * n)  # a list is an array
    assert twin.tick == 1
    with pytest.raises(ValueError, match="duration_s"):
        bad = tmp_path / "bad.yaml"
        bad.write_text("duration_s: -1\n")
        spmtwin.Twin(str(bad))


def test_status_lists_every_solve_status_of_the_library():
    # The enumerators of SolveStatus (src/core/status.h), in order, as the files name them.
    header = open(os.path.join(SOURCE, "src", "core", "status.h")).read()
    body = header[header.index("enum class SolveStatus"):]
    body = body[body.index("{") + 1:body.index("};")]
    enumerators = [line.split(",")[0].strip() for line in body.splitlines()
                   if line.strip().startswith("k")]
    snake = ["".join("_" + c.lower() if c.isupper() else c for c in e[1:]).lstrip("_")
             for e in enumerators]
    assert "ambiguous" in snake
    assert spmtwin.STATUS == snake


def test_a_conversion_that_cannot_be_made_raises_instead_of_crashing():
    # 10**10 rows of one (the broadcast view has stride 0): converting them to a contiguous
    # float64 array needs 820 GiB, which numpy refuses with MemoryError.
    overcommit = "/proc/sys/vm/overcommit_memory"
    if os.path.exists(overcommit) and open(overcommit).read().strip() == "1":
        pytest.skip("the kernel overcommits always: the allocation would succeed and be touched")
    geometry = spmtwin.Geometry()
    huge = np.broadcast_to(geometry.home_joints, (10**10, len(spmtwin.JOINTS)))
    with pytest.raises((MemoryError, ValueError)):
        spmtwin.fkm(geometry, "classic", huge)
    quaternions = np.broadcast_to(np.array([1.0, 0.0, 0.0, 0.0]), (10**10, 4))
    with pytest.raises((MemoryError, ValueError)):
        spmtwin.ikm(geometry, quaternions)
    # A wrong shape is refused before any conversion, whatever its size.
    wrong = np.broadcast_to(np.zeros(len(spmtwin.JOINTS) + 1), (10**10, len(spmtwin.JOINTS) + 1))
    with pytest.raises(ValueError, match="joints: expected an N x 11 array, got shape"):
        spmtwin.fkm(geometry, "classic", wrong)
    # And the module still works after the failures.
    _, status = spmtwin.fkm(geometry, "classic", np.tile(geometry.home_joints, (2, 1)))
    assert list(status) == [OK, OK]


def test_load_log_reads_numbers_with_the_strict_reader(tmp_path):
    log = tmp_path / "log.csv"
    log.write_text("time_s,a,b,c\n0.001,1.5,0x10,inf\n0.002,nan,1,2\n")
    columns = spmtwin.load_log(str(log))
    assert columns["a"].dtype == np.float64
    assert columns["a"][0] == 1.5 and np.isnan(columns["a"][1])
    # Hexadecimal and infinities are not numbers of spmtwin's files: their columns are text.
    assert columns["b"] == ["0x10", "1"]
    assert columns["c"] == ["inf", "2"]
