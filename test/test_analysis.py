"""vbvfe-analyze: ε* and σ* of a recording against a fine conventional reference, and the
pilot's quantities (top force, tension along the line, wetted length)."""
import json
import math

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
    for name in PILOT_PLOTS + ("eps_sigma.png", "force_alpha.png"):
        _assert_png(out / name)
    report = (out / "report.md").read_text()
    assert "eps_star_max" in report
    assert all(f"- `{name}`: " in report for name in PILOT_PLOTS + ("eps_sigma.png",))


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
    r = run_sweep([0.1, 0.2], [0.5, 1.0], workers=2, vfe="paper")
    assert r["vfe"] == "paper"
    assert {"slope", "intercept", "correlation", "paper_check", "points"} <= set(r)
    assert len(r["points"]) == 4 and r["slope"] > 0
    assert r["paper_check"]["points_below_0.38"] == 4 and r["paper_check"]["holds"]
    eps = {(p["alpha"], p["t"]): p["eps_star"] for p in r["points"]}
    sig = {(p["alpha"], p["t"]): p["sigma_star"] for p in r["points"]}
    for t in (0.5, 1.0):
        assert sig[(0.2, t)] / sig[(0.1, t)] == pytest.approx(4.0, rel=0.05)     # σ* ∝ α²
        assert eps[(0.2, t)] / eps[(0.1, t)] == pytest.approx(2.0, rel=0.15)     # ε* ∝ α


def test_the_sweep_defaults_to_the_simulators_vfe():
    """One VFE form across the tools: what a scenario without method.vfe gets (vbvfe-sim),
    sim_node's parameter default and the sweep's (function and command line) are the same."""
    import inspect
    from vbvfe_ros.analysis.cli import sweep_parser
    from vbvfe_ros.analysis.sweep import run_sweep
    from vbvfe_ros.model import TetherParams
    from vbvfe_ros.node.params import PARAMETERS
    from vbvfe_ros.scenario import parse_scenario
    d = load_scenario("config/scenarios/model1_vbvfe_alpha0.2.yaml").to_dict()
    d["method"].pop("vfe")
    simulator = parse_scenario(d).method.vfe
    node = next(p.default for p in PARAMETERS if p.name == "method.vfe")
    assert simulator == node == TetherParams.__dataclass_fields__["vfe"].default == "ale"
    assert inspect.signature(run_sweep).parameters["vfe"].default == simulator
    assert sweep_parser().parse_args([]).vfe == simulator
    assert sweep_parser().parse_args(["--vfe", "paper"]).vfe == "paper"


def test_a_sweep_with_no_elements_is_refused_in_one_line(tmp_path, capsys):
    assert analyze(["sweep", "--elements", "0", "--out", str(tmp_path / "s")]) == 2
    err = capsys.readouterr().err.strip()
    assert "elements must be a positive integer" in err and "\n" not in err
    assert not (tmp_path / "s").exists()


def test_the_sweep_on_a_dask_cluster_gives_what_the_local_pool_gives():
    """The same small grid on a Dask cluster (a local one: a scheduler and two worker
    processes on this machine, reached by its address, as a remote one would be), to
    round-off: a kernel compiled in this process and one its workers load from numba's cache
    differ in their last bits (2e-10 of ε* here)."""
    distributed = pytest.importorskip("distributed")
    from vbvfe_ros.analysis.sweep import run_sweep
    grid = ([0.2], [0.3])
    local = run_sweep(*grid, workers=1)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        remote = run_sweep(*grid, scheduler=cluster.scheduler_address)
    np.testing.assert_allclose([p["eps_star"] for p in remote["points"]],
                               [p["eps_star"] for p in local["points"]], rtol=1e-8, atol=0)
    np.testing.assert_allclose(remote["slope"], local["slope"], rtol=1e-8)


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


# -- the pilot's quantities ----------------------------------------------------------------

PILOT_PLOTS = ("snapshots.png", "top_force.png", "tension_along_line.png", "wetted_sigma.png")


def _assert_png(path):
    """A PNG a third-party decoder opens, of a plot's size."""
    from PIL import Image
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", path
    with Image.open(path) as image:
        image.load()                                # decodes every row
        assert image.format == "PNG" and min(image.size) > 200, (path, image.size)


def _wrench_forces(path):
    """(log times in s, forces (n, 3)) of /tether/top_force, read with rosbags."""
    typestore = typesys.get_typestore(typesys.Stores.ROS2_JAZZY)
    times, forces = [], []
    with highlevel.AnyReader([path], default_typestore=typestore) as reader:
        conns = [c for c in reader.connections if c.topic == "/tether/top_force"]
        for conn, log_ns, raw in reader.messages(connections=conns):
            f = reader.deserialize(raw, conn.msgtype).wrench.force
            times.append(log_ns * 1e-9)
            forces.append((f.x, f.y, f.z))
    return np.array(times), np.array(forces)


def test_the_peak_top_force_is_the_largest_recorded_one_at_a_recorded_time(moving, tmp_path):
    """Model I swinging from 30°: the summary's peak is the largest |F| of /tether/top_force as
    a third-party reader decodes it, at the log time of that message; the plots are PNGs."""
    out = tmp_path / "pilot"
    assert analyze([str(moving), "--out", str(out), "--no-reference"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    times, forces = _wrench_forces(moving)
    magnitude = np.linalg.norm(forces, axis=1)
    assert np.ptp(magnitude) > 0.01 * magnitude.max()           # a run with a real peak
    assert summary["top_force_peak"] == pytest.approx(magnitude.max(), rel=1e-12)
    assert summary["top_force_peak_t"] == pytest.approx(times[np.argmax(magnitude)], abs=1e-12)
    assert summary["wetted_length_max"] is None                  # model I has no water
    for name in PILOT_PLOTS:
        _assert_png(out / name)
    assert "eps_star_max" not in summary
    report = (out / "report.md").read_text()
    assert all(f"- `{name}`: " in report for name in PILOT_PLOTS)


def test_the_tension_at_the_top_is_the_top_force_at_the_peak(moving):
    """The top element's tension against |F| at the peak, within the weight of that element
    (the tension is the element's, at its middle; the top force is at the node)."""
    r = analyse_recording(moving, reference=False)
    pilot = r["pilot"]
    i = pilot["peak"]
    d = load_scenario("config/scenarios/model1_vbvfe_alpha0.2.yaml").to_dict()["tether"]
    element = pilot["s_nodes"][i, 1]
    weight = d["density"] * math.pi * d["diameter"] ** 2 / 4 * 9.81 * element
    assert abs(r["tension"][i, 0] - pilot["top_force_magnitude"][i]) < weight


def _hover_scene(tmp_path, formulation):
    """The payload hanging at rest from a fixed point 4 m above still water, 0.3 s."""
    d = load_scenario("config/scenarios/hanging_payload_tracking.yaml").to_dict()
    d["duration"], d["output"]["rate"] = 0.3, 50
    if formulation == "vb-vfe":
        d["method"].update(elements=[24, 36], initial_length_a=4.0, dt="auto")
    else:
        d["method"] = {"formulation": "ancf", "elements": [60], "dt": "auto"}
    src = tmp_path / f"hover_{formulation}.yaml"
    src.write_text(yaml.safe_dump(d))
    out = tmp_path / f"hover_{formulation}.mcap"
    assert runner.main(["run", str(src), "--out", str(out)]) == 0
    return d, out


def _hover_closed_form(d):
    """Dry length L_A (unstretched) of a vertical line hanging from height H above the water:
    H = ∫_0^L_A (1 + T(s)/EA) ds with T(s) = W_p + w_w (L − L_A) + w_a (L_A − s), a
    quadratic in L_A; and the payload's apparent weight W_p."""
    g, line, payload, water = d["gravity"], d["tether"], d["bottom"], d["water"]
    area = math.pi * line["diameter"] ** 2 / 4
    ea = line["youngs_modulus"] * area
    w_air = line["density"] * area * g
    w_water = (line["density"] - water["density"]) * area * g
    w_p = (payload["mass"] - water["density"] * payload["volume"]) * g
    height = d["top"]["fixed"][-1] - water["level"]
    a, b = (w_air / 2 - w_water) / ea, 1 + (w_p + w_water * line["length"]) / ea
    l_a = (-b + math.sqrt(b * b + 4 * a * height)) / (2 * a)
    return l_a, w_p, w_air, w_water


@pytest.mark.parametrize("formulation", ["vb-vfe", "ancf"])
def test_a_hover_has_the_wetted_length_and_the_tensions_of_the_closed_form(tmp_path, formulation):
    """VB-VFE 24 + 36 (the junction on the water line) and the conventional ANCF 60 (the water
    line inside an element): the length under water is L − L_A of the closed form over the
    whole run; the bottom element carries the payload's apparent weight and the top element
    the top force, each within the weight of that element."""
    d, path = _hover_scene(tmp_path, formulation)
    l_a, w_p, w_air, w_water = _hover_closed_form(d)
    r = analyse_recording(path, reference=False)
    pilot, length = r["pilot"], d["tether"]["length"]
    assert pilot["wetted_length"] == pytest.approx(length - l_a, abs=1e-6)
    assert r["summary"]["wetted_length_min"] == pytest.approx(length - l_a, abs=1e-6)
    for i in (pilot["peak"], pilot["end"]):
        s = pilot["s_nodes"][i]
        assert abs(r["tension"][i, -1] - w_p) < w_water * (s[-1] - s[-2])
        assert abs(r["tension"][i, 0] - pilot["top_force_magnitude"][i]) < w_air * s[1]
