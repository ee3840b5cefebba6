"""vbvfe-analyze: ε* and σ* of a recording against a fine conventional reference."""
import json

import numpy as np
import pytest
import yaml
from rosbags import highlevel, typesys

from model_cases import DRONE_SCENE
from vbvfe_ros import runner
from vbvfe_ros.analysis import analyse_recording
from vbvfe_ros.analysis.cli import main as analyze
from vbvfe_ros.scenario import load_scenario


def _record(tmp_path, name, alpha, duration):
    d = load_scenario("config/scenarios/model1_vbvfe_alpha0.2.yaml").to_dict()
    d["duration"], d["output"]["rate"], d["method"]["alpha"] = duration, 50, alpha
    d["method"]["vfe"] = "paper"         # the paper's VFE: the error the tool must find
    src = tmp_path / f"{name}.yaml"
    src.write_text(yaml.safe_dump(d))
    out = tmp_path / f"{name}.mcap"
    assert runner.main(["run", str(src), "--out", str(out)]) == 0
    return out


@pytest.fixture(scope="module")
def moving(tmp_path_factory):
    return _record(tmp_path_factory.mktemp("a2"), "alpha02", 0.2, 1.0)


def test_alpha_zero_is_the_reference_system(tmp_path):
    path = _record(tmp_path, "alpha0", 0.0, 0.2)
    r = analyse_recording(path, reference_elements=40, reference_dt=1e-5)
    assert r["summary"]["eps_star_max"] < 1e-6                  # % of L
    assert r["summary"]["sigma_star_max"] == 0.0


def test_moving_boundary_error_is_positive_and_grows_with_sigma(moving):
    r = analyse_recording(moving)
    eps, sigma = r["eps_star"], r["sigma_star"]
    assert r["summary"]["eps_star_max"] > 1e-3
    assert np.all(np.diff(sigma) > 0)
    assert np.corrcoef(eps, sigma)[0, 1] > 0.9


def _tip_positions(path):
    typestore = typesys.get_typestore(typesys.Stores.ROS2_JAZZY)
    tips = []
    with highlevel.AnyReader([path], default_typestore=typestore) as reader:
        conns = [c for c in reader.connections if c.topic == "/tether/nodes"]
        for conn, _, raw in reader.messages(connections=conns):
            p = reader.deserialize(raw, conn.msgtype).poses[-1].position
            tips.append((p.x, p.y, p.z))
    return np.array(tips)


def test_eps_star_equals_an_independent_computation_from_both_files(moving, tmp_path):
    ref = tmp_path / "reference.mcap"
    out = tmp_path / "analysis"
    assert analyze([str(moving), "--out", str(out), "--save-reference", str(ref)]) == 0
    summary = json.loads((out / "summary.json").read_text())
    eps = 100 * np.linalg.norm(_tip_positions(moving) - _tip_positions(ref), axis=1) / 10.0
    assert summary["eps_star_max"] == pytest.approx(eps.max(), rel=1e-9)
    assert summary["eps_star_final"] == pytest.approx(eps[-1], rel=1e-9)
    for name in ("eps_sigma.png", "snapshots.png", "force_alpha.png", "report.md"):
        assert (out / name).stat().st_size > 1000 or name == "report.md"
    assert "eps_star_max" in (out / "report.md").read_text()


def test_a_truncated_recording_is_analysed_to_its_end_with_a_warning(tmp_path, capsys):
    full = _record(tmp_path, "long", 0.2, 3.0)              # several chunks
    cut = tmp_path / "cut.mcap"
    data = full.read_bytes()
    cut.write_bytes(data[: int(len(data) * 0.6)])
    assert analyze([str(cut), "--out", str(tmp_path / "cut")]) == 0
    summary = json.loads((tmp_path / "cut" / "summary.json").read_text())
    assert 10 < summary["samples"] < 151
    assert "warning" in capsys.readouterr().err
    whole = analyse_recording(full)["eps_star"]
    assert summary["eps_star_final"] == pytest.approx(whole[summary["samples"] - 1], rel=1e-9)


def test_sweep_returns_the_fit_and_the_papers_check_as_data(tmp_path):
    """Model I, VB-VFE 20+20 against ANCF 40 on a small grid, two processes.  What the run
    shows (recorded in the README): at a fixed time ε* grows in proportion to |α|, i.e. like
    √σ*, not linearly in σ* ∝ α² as the paper's Fig. 13 has it."""
    from vbvfe_ros.analysis.sweep import run_sweep
    r = run_sweep([0.1, 0.2], [0.5, 1.0], workers=2)
    assert {"slope", "intercept", "correlation", "paper_check", "points"} <= set(r)
    assert len(r["points"]) == 4 and r["slope"] > 0
    assert r["paper_check"]["points_below_0.38"] == 4 and r["paper_check"]["holds"]
    eps = {(p["alpha"], p["t"]): p["eps_star"] for p in r["points"]}
    sig = {(p["alpha"], p["t"]): p["sigma_star"] for p in r["points"]}
    for t in (0.5, 1.0):
        assert sig[(0.2, t)] / sig[(0.1, t)] == pytest.approx(4.0, rel=0.05)     # σ* ∝ α²
        assert eps[(0.2, t)] / eps[(0.1, t)] == pytest.approx(2.0, rel=0.15)     # ε* ∝ α


def test_the_sweep_on_a_dask_cluster_gives_what_the_local_pool_gives():
    """The same small grid on a Dask cluster (a local one: a scheduler and two worker
    processes on this machine, reached by its address, as a remote one would be)."""
    distributed = pytest.importorskip("distributed")
    from vbvfe_ros.analysis.sweep import run_sweep
    grid = ([0.2], [0.3])
    local = run_sweep(*grid, workers=1)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        remote = run_sweep(*grid, scheduler=cluster.scheduler_address)
    assert [p["eps_star"] for p in remote["points"]] == [p["eps_star"] for p in local["points"]]
    assert remote["slope"] == local["slope"]


def test_a_recording_through_the_birth_of_body_b_analyses_against_the_reference(tmp_path):
    """The drone scene to 8 s, past the payload's entry (one body of 60, then 51 + 9): each
    node is compared at its own material point, from the element counts of /tether/bodies;
    the recording ends mid-descent, so the reference's top must not brake at the end."""
    from vbvfe_ros.io.reader import tether_arrays
    from vbvfe_ros.runner import run_scenario
    from vbvfe_ros.scenario import parse_scenario
    d = load_scenario(DRONE_SCENE).to_dict()
    d["duration"] = 8.0
    rec = tmp_path / "dl.mcap"
    assert run_scenario(parse_scenario(d), rec)["status"] == "ok"
    bodies = tether_arrays(rec)["bodies"]
    assert tuple(bodies[0]) == (60, 0) and bodies[-1, 1] > 0
    s = analyse_recording(rec, reference_elements=60)["summary"]
    assert s["eps_star_worst_node_max"] < 0.01, s          # % of L
    assert s["top_force_error_max"] < 0.01 * 2.4, s        # 1 % of the pull


def test_the_reference_rule_keeps_the_reference_step_stable_for_any_n():
    """Twice the elements and half the step, and a step that shrinks with any larger N, so
    that the reference stays below its stability limit (which goes as 1/N)."""
    from vbvfe_ros.analysis.compare import reference_rule
    s = load_scenario("config/scenarios/model1_vbvfe_alpha0.2.yaml")      # [20, 20], dt 1e-5
    assert reference_rule(s) == (80, 0.5e-5)
    n, dt = reference_rule(s, elements=240)
    assert n == 240 and dt == pytest.approx(0.5e-5 * 80 / 240)
    assert reference_rule(s, elements=40)[1] == 0.5e-5                    # never larger
