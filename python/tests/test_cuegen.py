"""The Python package against the command-line tool: chain outputs and
Jacobians against `cuegen eval --json`, the closed loop's summary against
`cuegen cue --json`, and every error path of the API."""

import json
import math
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import cuegen

ROOT = Path(__file__).resolve().parents[2]
CONFIGS = ROOT / "kinematics-gen" / "configs"


def cli():
    """The `cuegen` binary: $CUEGEN_BIN, else target/release or target/debug."""
    if "CUEGEN_BIN" in os.environ:
        return os.environ["CUEGEN_BIN"]
    for profile in ("release", "debug"):
        exe = ROOT / "target" / profile / "cuegen"
        if exe.exists():
            return str(exe)
    pytest.skip("no cuegen binary: build it or set CUEGEN_BIN")


def run_cli(*args, cwd=ROOT):
    out = subprocess.run([cli(), *args], cwd=cwd, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


def state(n, seed):
    rng = np.random.default_rng(seed)
    return [rng.uniform(-0.05, 0.05, n) for _ in range(3)]


def csv(v):
    return ",".join(repr(float(x)) for x in v)


@pytest.mark.parametrize("preset", ["hexapod", "ruby-space", "sapphire-space", "moog-class"])
def test_eval_matches_cli_eval(preset):
    ch = cuegen.Chain.preset(preset)
    q, qd, qdd = state(ch.dof, 7)
    y, jac = ch.eval(q, qd, qdd)
    assert y.shape == (6,) and jac.shape == (6, 3 * ch.dof)
    out = run_cli("eval", "--preset", preset, "--q", csv(q), "--qd", csv(qd), "--qdd", csv(qdd), "--json")
    assert ch.dof_names == out["dof_names"]
    np.testing.assert_array_equal(y, out["f_crp"] + out["omega"])
    np.testing.assert_array_equal(jac, np.array(out["jacobian"]))


def test_config_chain_matches_cli_eval_through_the_tape():
    path = CONFIGS / "ruby-space.toml"
    ch = cuegen.Chain.from_config(path)
    q, qd, qdd = state(ch.dof, 3)
    y, jac = ch.eval(q, qd, qdd)
    out = run_cli("eval", "--config", str(path), "--q", csv(q), "--qd", csv(qd), "--qdd", csv(qdd), "--json")
    assert out["backend"] == "tape"
    np.testing.assert_array_equal(y, out["f_crp"] + out["omega"])
    np.testing.assert_array_equal(jac, np.array(out["jacobian"]))


def test_chain_properties_and_array_likes():
    ch = cuegen.Chain.preset("sapphire-space")
    assert ch.dof == 9 and ch.name == "sapphire-space"
    assert ch.dof_names == ["x_d", "y_d", "psi_d", "x_h", "y_h", "z_h", "phi", "theta", "psi"]
    y, _ = ch.eval([0] * 9, (0.0,) * 9, np.zeros(9, dtype=np.float32))
    np.testing.assert_array_equal(y, [0, 0, 9.81, 0, 0, 0])
    # A strided (non-contiguous) view is read correctly.
    q = np.zeros(18)[::2]
    y2, _ = ch.eval(q, q, q)
    np.testing.assert_array_equal(y, y2)
    assert "sapphire-space" in repr(ch)


def test_chain_errors():
    with pytest.raises(ValueError, match=r"unknown preset `sapphire`: expected one of .*sapphire-space"):
        cuegen.Chain.preset("sapphire")
    with pytest.raises(ValueError, match="no-such.toml"):
        cuegen.Chain.from_config("no-such.toml")
    ch = cuegen.Chain.preset("hexapod")
    z = np.zeros(6)
    with pytest.raises(ValueError, match=r"`q` has 5 entries, expected 6"):
        ch.eval(np.zeros(5), z, z)
    with pytest.raises(ValueError, match=r"`qd\[2\]` = NaN is not finite"):
        ch.eval(z, [0, 0, math.nan, 0, 0, 0], z)
    with pytest.raises(ValueError, match=r"`qdd\[0\]` = inf is not finite"):
        ch.eval(z, z, [math.inf, 0, 0, 0, 0, 0])
    with pytest.raises(TypeError):
        ch.eval(np.zeros((2, 3)), z, z)


def test_bad_config_names_file_line_and_field(tmp_path):
    text = (CONFIGS / "hexapod.toml").read_text()
    bad = tmp_path / "bad.toml"
    bad.write_text(text + "\n[mpc]\nhorizon = 0\n")
    line = len((text + "\n[mpc]\n").splitlines()) + 1
    with pytest.raises(ValueError, match=rf"bad.toml:{line}:11: mpc.horizon:"):
        cuegen.Chain.from_config(bad)


def braking(t):
    return -4.0 * min(max((t - 0.5) / 0.5, 0.0), 1.0)


def test_mpc_closed_loop_on_braking():
    ch = cuegen.Chain.preset("sapphire-space")
    n = ch.dof
    mpc = cuegen.Mpc(ch, dt=0.05, horizon=40)
    assert (mpc.horizon, mpc.dt) == (40, 0.05)
    rest, _ = ch.eval(np.zeros(n), np.zeros(n), np.zeros(n))
    q, qd = np.zeros(n), np.zeros(n)
    f = []
    for k in range(60):
        ref = np.tile(rest, (40, 1))
        ref[:, 0] += [braking((k + j) * 0.05) for j in range(40)]
        cmd = mpc.step(q, qd, ref)
        assert cmd.status == "solved" and cmd.fallback is None
        assert cmd.qdd.shape == (n,)
        np.testing.assert_allclose(cmd.q_next, q + 0.05 * qd + 0.5 * 0.05**2 * cmd.qdd, rtol=0, atol=1e-15)
        f.append(ch.eval(q, qd, cmd.qdd)[0][0])
        q, qd = cmd.q_next, cmd.qd_next
    # The braking force is rendered: over half of the 4 m/s² peak, and
    # the force follows the reference's shape.
    reference = [braking(k * 0.05) for k in range(60)]
    assert min(f) < -2.0
    assert np.corrcoef(f, reference)[0, 1] > 0.7  # measured 0.77 (preview: the MPC leans in early)


def test_mpc_solver_keyword():
    """`solver="riccati"` is the `[mpc]` key: the same first command as
    Clarabel's to 1e-4 of each acceleration range; an unknown solver is a
    ValueError naming the choices."""
    ch = cuegen.Chain.preset("sapphire-space")
    n = ch.dof
    rest, _ = ch.eval(np.zeros(n), np.zeros(n), np.zeros(n))
    ref = np.tile(rest, (40, 1))
    ref[:, 0] -= 3.0
    cmds = [cuegen.Mpc(ch, solver=s).step(np.zeros(n), np.zeros(n), ref) for s in ("clarabel", "riccati")]
    assert all(c.status == "solved" for c in cmds)
    np.testing.assert_allclose(cmds[0].qdd, cmds[1].qdd, rtol=0, atol=1e-3)  # 1e-4 of the ranges (about 10 m/s²)
    with pytest.raises(ValueError, match="riccati"):
        cuegen.Mpc(ch, solver="osqp")


def test_mpc_settings_are_the_mpc_table():
    ch = cuegen.Chain.preset("hexapod")
    mpc = cuegen.Mpc(ch, horizon=20, blocking="uniform", weights={"specific_force": [20, 20, 10], "input": 0.1},
                     false_rotation_limit=2.0, iterative_refinement=True, mode="sqp")
    assert mpc.horizon == 20
    assert cuegen.Mpc(ch).horizon == 40


def test_mpc_errors():
    ch = cuegen.Chain.preset("hexapod")
    with pytest.raises(ValueError, match=r"mpc.horizon"):
        cuegen.Mpc(ch, horizon=0)
    with pytest.raises(ValueError, match=r"horizn"):
        cuegen.Mpc(ch, horizn=20)
    with pytest.raises(ValueError, match=r"mpc.weights.input"):
        cuegen.Mpc(ch, weights={"input": -1.0})
    with pytest.raises(ValueError, match=r"unknown weight|weights.speed"):
        cuegen.Mpc(ch, weights={"speed": 1.0})
    with pytest.raises(ValueError, match=r"keyword `dt`: object is not"):
        cuegen.Mpc(ch, dt=object())
    with pytest.raises(ValueError, match=r"not an MPC mode"):
        cuegen.Mpc(ch, mode="washout")
    with pytest.raises(ValueError, match=r"unknown mode `fast`"):
        cuegen.Mpc(ch, mode="fast")
    mpc = cuegen.Mpc(ch, horizon=10)
    z = np.zeros(6)
    ref = np.tile([0, 0, 9.81, 0, 0, 0], (10, 1)).astype(float)
    with pytest.raises(ValueError, match=r"shape \(10, 5\), expected \(horizon, 6\)"):
        mpc.step(z, z, ref[:, :5])
    with pytest.raises(ValueError, match=r"`reference` has 0 entries"):
        mpc.step(z, z, np.zeros((0, 6)))
    with pytest.raises(ValueError, match=r"`q` has 7 entries"):
        mpc.step(np.zeros(7), z, ref)
    with pytest.raises(ValueError, match=r"`q\[1\]` = NaN"):
        mpc.step([0, math.nan, 0, 0, 0, 0], z, ref)
    ref[2, 0] = math.nan
    with pytest.raises(ValueError, match=r"`reference\[2\]\[0\]` = NaN is not finite"):
        mpc.step(z, z, ref)
    ref[2, 0] = 0.0
    assert mpc.step(z, z, ref).status == "solved"


def without_timings(summary):
    """The summary without what the wall clock decides: step times, and the
    steps that took longer than dt (a loaded machine misses some)."""
    s = json.loads(json.dumps(summary))
    for key in ("step_us_p50", "step_us_p99", "step_us_max"):
        s["solver"].pop(key)
    s.pop("deadline_misses")
    return s


@pytest.mark.parametrize("preset,scenario,mode", [("hexapod", "corner", "rti"), ("sapphire-space", "braking", "washout")])
def test_closed_loop_summary_matches_cli_cue(tmp_path, preset, scenario, mode):
    run = cuegen.cue(preset=preset, scenario=scenario, mode=mode)
    out = run_cli("cue", "--preset", preset, "--scenario", scenario, "--mode", mode, "--json", "--out", str(tmp_path))
    assert without_timings(run["summary"]) == without_timings(out)
    s = run["summary"]
    steps, n = s["steps"], len(run["dof_names"])
    assert run["t"].shape == (steps,)
    assert run["q"].shape == run["qd"].shape == run["qdd"].shape == (steps, n)
    for key in ("f", "f_reference", "omega", "omega_reference"):
        assert run[key].shape == (steps, 3)
    assert s["limit_violations"] == 0 and s["fallbacks"] == 0
    rmse_fx = math.sqrt(np.mean((run["f"][:, 0] - run["f_reference"][:, 0]) ** 2))
    assert rmse_fx == pytest.approx(s["rmse"]["f_x"], rel=1e-12)


def test_cue_settings_and_errors(tmp_path):
    run = cuegen.cue(preset="hexapod", scenario="braking", horizon=20)
    assert run["summary"]["horizon"] == 20
    with pytest.raises(ValueError, match="exactly one of preset= and config="):
        cuegen.cue(scenario="corner")
    with pytest.raises(ValueError, match="exactly one of scenario= and input="):
        cuegen.cue(preset="hexapod")
    with pytest.raises(ValueError, match=r"unknown scenario|corners"):
        cuegen.cue(preset="hexapod", scenario="corners")
    with pytest.raises(ValueError, match=r"unknown mode"):
        cuegen.cue(preset="hexapod", scenario="corner", mode="fast")
    bad = tmp_path / "drive.csv"
    bad.write_text("t,f_x,f_y,f_z,omega_x,omega_y,omega_z\n0,0,0,9.81,0,0,0\n0.05,zero,0,9.81,0,0,0\n")
    with pytest.raises(ValueError, match=r"drive.csv:3"):
        cuegen.cue(preset="hexapod", input=bad)


def test_keyword_settings_override_the_config_key_by_key(tmp_path):
    """As `cuegen cue --config F --dt ... --weight ...`: a keyword sets its
    key (a weights key that weight alone) and the file's other keys stay."""
    text = (CONFIGS / "hexapod.toml").read_text()
    text = text.split("[mpc]")[0] if "[mpc]" in text else text
    config = tmp_path / "tuned.toml"
    config.write_text(text + "\n[mpc]\nhorizon = 20\ndt = 0.1\n[mpc.weights]\ninput = 0.2\nposition = 3\n")
    run = cuegen.cue(config=config, scenario="braking", dt=0.05, weights={"position": 2})
    out = run_cli("cue", "--config", str(config), "--scenario", "braking", "--dt", "0.05",
                  "--weight", "position=2", "--json", "--out", str(tmp_path))
    assert without_timings(run["summary"]) == without_timings(out)
    assert (run["summary"]["horizon"], run["summary"]["dt"]) == (20, 0.05)
    ch = cuegen.Chain.from_config(config)
    assert cuegen.Mpc(ch, dt=0.05).horizon == 20
    assert cuegen.Mpc(ch, horizon=10).dt == 0.1


def test_washout_oracle_as_on_the_cli(tmp_path):
    run = cuegen.cue(preset="hexapod", scenario="braking", mode="washout-oracle")
    out = run_cli("cue", "--preset", "hexapod", "--scenario", "braking", "--mode", "washout-oracle",
                  "--json", "--out", str(tmp_path))
    assert without_timings(run["summary"]) == without_timings(out)
    assert run["summary"]["mode"] == "washout-oracle"
