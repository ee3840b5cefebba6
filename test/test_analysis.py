"""vbvfe-analyze: ε* and σ* of a recording against a fine conventional reference, and the
pilot's quantities (top force, tension along the line, wetted length); with a winch, samples
of their own node count and length out."""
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
from vbvfe_ros.analysis.pilot import material_points
from vbvfe_ros.analysis.recording import BOUNDARY_COLUMNS
from vbvfe_ros.io import McapRecorder, cdr
from vbvfe_ros.model import Samples
from vbvfe_ros.outputs import sample_messages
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


# -- a winch: the length out and the node count change along the recording --------------

WINCH_SCENE = "config/scenarios/hanging_payload_tracking.yaml"
G = 9.81
STRAIN = 1e-3


def _drum(t, extra=0.0):
    """The synthetic drum and bodies: L(t) = 10 + 0.2 t paid out at 0.2 m/s; one body until
    0.5 s, then A (in air, L_A = 4 + 0.5 (t − 0.5), α = 0.5) and B, which grows shorter than
    A from 3.125 s; (L, payout, L_A, L_B, α, two bodies).  extra: that much more paid out
    from the start, all of it in body A."""
    length = 10.0 + 0.2 * t + extra
    two = t >= 0.5
    l_a = np.where(two, 4.0 + 0.5 * (t - 0.5) + extra, length)
    return length, np.full_like(t, 0.2), l_a, length - l_a, np.where(two, 0.5, 0.0), two


def _line(sigma, t, wet):
    """The line at material coordinate σ from the payload end: a cubic in σ, z = 0 (the water
    line) at σ = wet."""
    x = 0.03 * sigma ** 2 + 0.1 * math.sin(t) * sigma - 0.001 * sigma ** 3
    return np.column_stack((x, np.zeros_like(sigma), (1 + STRAIN) * (sigma - wet)))


def _winch_recording(path, counts_of, offset=lambda sigma: (0, 0, 0), force_offset=(0, 0, 0),
                     columns=BOUNDARY_COLUMNS, extra=0.0, n_samples=201, rate=50.0):
    """A synthetic winch recording written as the runner writes one (sample_messages, the io
    recorder): the drum of _drum, the line of _line at each sample's own nodes, counts_of(t)
    its (N_A, N_B), displaced by offset(σ) (σ = L − s, from the payload end).  columns: the
    /tether/boundary columns written (an older recording: the first six, labelled so);
    extra: _drum's."""
    scenario = load_scenario(WINCH_SCENE)
    rec = McapRecorder(path)
    rec.add_metadata("scenario", {"yaml": json.dumps(scenario.to_dict()), "source": "test"})
    t = np.arange(n_samples) / rate
    length, payout, l_a, l_b, alpha, two = _drum(t, extra)
    for i, ti in enumerate(t):
        n_a, n_b = counts_of(ti)
        wet = l_b[i] if two[i] else length[i] - 4.0 - extra    # the junction on the water
        s = material_points(length[i], l_a[i], n_a, n_b)
        sigma = length[i] - s
        r = _line(sigma, ti, wet) + np.array([offset(x) for x in sigma])
        gradients = np.gradient(r, s, axis=0)
        tension = 1.0 + 0.1 * np.arange(n_a + n_b) + 0.05 * ti
        top_force = np.array([0.1 * math.sin(ti), 0.0, 2.0 + 0.1 * ti]) + force_offset
        boundary = [l_a[i], l_b[i], alpha[i], 0.0, 1e-5, 0.0, length[i], payout[i]]
        one = Samples(np.array([ti]), r[None], gradients[None], tension[None], top_force[None],
                      np.array([boundary]), np.array([[n_a, n_b]]))
        log_ns = int(round(ti * 1e9))
        for topic, type_name, data in sample_messages(one, 0, r[0]):
            if topic == "/tether/boundary" and len(columns) < len(Samples.BOUNDARY_LABELS):
                data = cdr.float64_multiarray(boundary[:len(columns)], label=list(columns))
            rec.write(topic, type_name, data, log_ns)
    rec.close()
    return t


def _counts(t):
    """One body of 18, then 8 + 12; an element added at the top at 1.5 s, one removed from B
    at 3 s: the node count changes three times."""
    if t < 0.5:
        return 18, 0
    return (8, 12) if t < 1.5 else (9, 12) if t < 3.0 else (9, 11)


def _fine_counts(t):
    """About twice the elements, changing at other times."""
    if t < 0.5:
        return 40, 0
    return (17, 25) if t < 2.2 else (18, 23)


@pytest.fixture(scope="module")
def winch(tmp_path_factory):
    path = tmp_path_factory.mktemp("winch") / "winch.mcap"
    return path, _winch_recording(path, _counts)


def test_a_winch_recording_is_read_at_its_own_length_and_node_count(winch):
    """L(t) is the length_out column (not the scenario's 10 m), each sample has its own
    nodes (18 + 1, 8 + 12 + 1, …), and the line under water, L − L_A, is not disturbed by the
    padding of the shorter samples."""
    path, t = winch
    r = analyse_recording(path, reference=False)
    length, payout, l_a, _, _, two = _drum(t)
    assert np.array_equal(r["length_out"], length) and np.array_equal(r["payout_speed"], payout)
    expected = np.array([sum(_counts(ti)) + 1 for ti in t])
    assert np.array_equal(r["n_nodes"], expected) and len(set(expected)) == 3
    s = r["pilot"]["s_nodes"]
    assert np.array_equal(s[np.arange(len(t)), expected - 1], length)   # the bottom end
    assert np.all(np.isnan(s[expected < s.shape[1], -1]))               # padded, not zeros
    wet = np.where(two, length - l_a, length - 4.0)
    np.testing.assert_allclose(r["pilot"]["wetted_length"], wet, rtol=0, atol=1e-12)
    summary = r["summary"]
    assert summary["winch"] and summary["length_out_start"] == 10.0
    assert summary["length_out_max"] == pytest.approx(10.8, abs=1e-12)
    assert (summary["nodes_min"], summary["nodes_max"]) == (19, 22)
    peak = max(1.0 + 0.1 * (sum(_counts(ti)) - 1) + 0.05 * ti for ti in t)   # the last element
    assert summary["tension_peak"] == pytest.approx(peak, rel=1e-12)


def test_a_winch_recording_against_itself_has_eps_star_zero(winch):
    path, _ = winch
    s = analyse_recording(path, reference_recording=path)["summary"]
    assert s["eps_star_worst_node_max"] < 1e-12 and s["top_force_error_max"] == 0.0


def test_eps_star_against_a_displaced_copy_of_other_node_counts(winch, tmp_path):
    """The reference: the same line, about twice the elements changing at other times,
    moved by d(σ) = (0.01 + 0.002 σ, 0, −0.005) m at the material point σ from the payload
    end.  ε* (Eq. 25, % of L(t)) of a node at σ is 100 |d(σ)| / L(t): at the tip (σ = 0) and
    the top node (σ = L, the worst); the top force is 0.5 N off."""
    path, t = winch
    copy = tmp_path / "copy.mcap"
    _winch_recording(copy, _fine_counts, offset=lambda sigma: (0.01 + 0.002 * sigma, 0, -0.005),
                     force_offset=(0.3, 0.0, 0.4))
    r = analyse_recording(path, reference_recording=copy)
    length = _drum(t)[0]
    tip = 100 * math.hypot(0.01, 0.005) / length
    top = 100 * np.hypot(0.01 + 0.002 * length, 0.005) / length
    np.testing.assert_allclose(r["eps_star"], tip, rtol=1e-9)
    np.testing.assert_allclose(r["eps_star_worst_node"], top, rtol=1e-9)
    assert r["summary"]["top_force_error_max"] == pytest.approx(0.5, rel=1e-12)


def test_points_are_compared_at_equal_material_coordinate_from_the_payload_end(winch,
                                                                               tmp_path):
    """The same line below, with 0.3 m more paid out above it (body A longer by as much):
    every recorded node is a material point of the copy at its σ = L − s, so ε* = 0; from
    the top (s) the points would be 0.3 m of line apart."""
    path, _ = winch
    longer = tmp_path / "longer.mcap"
    _winch_recording(longer, _fine_counts, extra=0.3)
    s = analyse_recording(path, reference_recording=longer)["summary"]
    assert s["eps_star_worst_node_max"] < 1e-12


def test_sigma_star_is_eq_26_of_the_recorded_body_lengths(winch):
    """σ* = (α_s/√(L g))(α_s t/L_s) with α_s t = L_s(t) − L_s(t_0), L the length out, s the
    shorter body: the whole line paid out at 0.2 m/s until 0.5 s; then A (α = 0.5 m/s, from
    4 m at 0.5 s) until 3.125 s; then B (L̇ − α = −0.3 m/s, from 6.1 m at 0.5 s)."""
    path, t = winch
    r = analyse_recording(path, reference=False)
    length, _, l_a, l_b, _, two = _drum(t)
    l_b = np.where(two, l_b, np.nan)                    # no body B (σ* takes the whole line)
    by_hand = np.where(~two, 0.2 * (length - 10.0) / length,
                       np.where(l_a <= l_b, 0.5 * (l_a - 4.0) / l_a,
                                0.3 * (6.1 - l_b) / l_b)) / np.sqrt(length * G)
    np.testing.assert_allclose(r["sigma_star"], by_hand, rtol=1e-12, atol=1e-15)
    assert np.sum(two & (l_b < l_a)) > 10 and np.sum(~two) > 10       # every branch taken
    assert r["summary"]["sigma_star_max"] == pytest.approx(by_hand.max(), rel=1e-12)


def test_an_older_recording_is_read_with_l_a_plus_l_b_and_a_locked_drum(tmp_path):
    """Without the length_out and payout_speed columns: L(t) = L_A + L_B, the drum locked."""
    path = tmp_path / "older.mcap"
    t = _winch_recording(path, _counts, columns=BOUNDARY_COLUMNS[:6])
    r = analyse_recording(path, reference=False)
    length, _, l_a, l_b, _, _ = _drum(t)
    assert np.array_equal(r["length_out"], l_a + l_b)
    assert not np.any(r["payout_speed"]) and r["summary"]["payout_speed_max"] == 0.0
    assert r["winch"] is False                  # not a payout: no winch reference for it


def test_vbvfe_analyze_reports_the_winch_and_eps_star_against_a_recording(winch, tmp_path,
                                                                           capsys):
    path, _ = winch
    out = tmp_path / "analysis"
    assert analyze([str(path), "--out", str(out), "--reference-recording", str(path)]) == 0
    printed = capsys.readouterr().out
    assert "length out 10 m at the start, 10.8 m at the end" in printed
    assert "payout 0.2 to 0.2 m/s; 19 to 22 nodes" in printed
    summary = json.loads((out / "summary.json").read_text())
    assert summary["length_out_end"] == pytest.approx(10.8) and summary["eps_star_max"] < 1e-12
    for name in PILOT_PLOTS + ("eps_sigma.png", "force_alpha.png"):
        _assert_png(out / name)
    assert "Reference: the recording `winch.mcap`" in (out / "report.md").read_text()


# -- a real winch run ----------------------------------------------------------------------
# Built through the model API (TetherParams.winch rows, Tether.set_winch, the element count by
# length of model.topology) until the scenario's `winch:` key reaches the runner.

REAL_WINCH_SCENE = {
    "duration": 2.0,
    "tether": {"length": 2.0, "diameter": 0.001, "density": 1780.0, "youngs_modulus": 1.3e9},
    "top": {"fixed": [0.0, 0.0, 10.0]},
    "bottom": {"type": "payload", "mass": 0.5},
    "initial": {"shape": "equilibrium"},
    "method": {"formulation": "vb-vfe", "elements": [4, 4], "initial_length_a": 1.0,
               "alpha": 0.1, "dt": "auto"},
    "output": {"rate": 50},
}
#: paid out from rest at 2 m/s² to 1.5 m/s, then held: L = 2 → 4.4375 m, so the element
#: count doubles (at L = 4 m, twice the nominal element length)
REAL_WINCH_ROWS = [[0.0, 0.0, 2.0], [0.75, 1.5, 2.5625], [2.0, 1.5, 4.4375]]


def _record_winch_run(path):
    from vbvfe_ros.model.topology import AirWaterTether
    from vbvfe_ros.scenario import parse_scenario
    from vbvfe_ros.scene import build_tether
    scenario = parse_scenario(REAL_WINCH_SCENE)
    tether = build_tether(scenario)
    tether.set_winch(REAL_WINCH_ROWS)
    tether.set_material_rest()
    model = AirWaterTether(tether, None)            # the element count follows L
    rec = McapRecorder(path)
    rec.add_metadata("scenario", {"yaml": json.dumps(scenario.to_dict()), "source": "test"})

    def write(samples):
        for k in range(len(samples)):
            n = samples.n_nodes_of(k)
            one = Samples(samples.t[k:k + 1], samples.positions[k:k + 1, :n],
                          samples.gradients[k:k + 1, :n], samples.tension[k:k + 1, :n - 1],
                          samples.top_force[k:k + 1], samples.boundary[k:k + 1],
                          samples.bodies[k:k + 1])
            top, _, _ = model.tether.top_motion(samples.t[k])
            for topic, type_name, data in sample_messages(one, 0, top):
                rec.write(topic, type_name, data, int(round(samples.t[k] * 1e9)))

    write(model.sample_now())
    write(model.advance(np.arange(1, 101) / 50.0))
    rec.close()
    assert model.tether.status == "ok" and [e[1] for e in model.events] == ["resize"]
    return path


@pytest.fixture(scope="module")
def winch_run(tmp_path_factory):
    return _record_winch_run(tmp_path_factory.mktemp("winch_run") / "run.mcap")


def test_a_real_winch_run_against_its_converged_reference(winch_run, tmp_path):
    """VB-VFE 4 + 4 paying out 2 → 4.4 m (8 elements, then 16): the reference (one body, 40
    then 80 elements, its own count following L, by generalized-α) converges, and ε* is what the two files give
    independently: the tips (the last node of each message, σ = 0) apart / L(t)."""
    out, ref = tmp_path / "analysis", tmp_path / "reference.mcap"
    assert analyze([str(winch_run), "--out", str(out), "--save-reference", str(ref)]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert (s["length_out_start"], s["length_out_end"]) == (2.0, pytest.approx(4.4375, abs=1e-12))
    assert (s["nodes_min"], s["nodes_max"]) == (9, 17) and s["payout_speed_max"] == 1.5
    assert s["reference_converged"] and s["reference_change"] < s["reference_tolerance"]
    assert s["reference_elements"] == 80 and s["reference_integrator"] == "generalized-alpha"
    length = analyse_recording(winch_run, reference=False)["length_out"]
    eps = 100 * np.linalg.norm(_tip_positions(winch_run) - _tip_positions(ref), axis=1) / length
    assert s["eps_star_max"] == pytest.approx(eps.max(), rel=1e-9)
    assert 0 < s["eps_star_max"] < 0.01                         # % of L
    assert s["top_force_error_max"] < 0.01 * s["top_force_peak"]


def test_sigma_star_of_a_real_winch_run_is_that_of_its_body_lengths(winch_run):
    """α = 0.1 m/s from L_A = L_B = 1 m: B is the shorter at first (the drum pays out slower
    than α takes line into A: L̇_B = L̇ − α < 0), then A.  σ* of Eq. (26) by hand from the
    drum's rows: L(t), L̇(t), L_A = 1 + 0.1 t, L_B = L − L_A."""
    r = analyse_recording(winch_run, reference=False)
    t = r["t"]
    length = np.where(t < 0.75, 2.0 + t ** 2, 2.5625 + 1.5 * (t - 0.75))
    payout = np.where(t < 0.75, 2.0 * t, 1.5)
    l_a = 1.0 + 0.1 * t
    l_b = length - l_a
    assert np.allclose(r["length_out"], length, rtol=0, atol=1e-12)
    assert np.allclose(r["L_A"], l_a, rtol=0, atol=1e-12)
    b_shorter = l_b < l_a
    assert 5 < np.sum(b_shorter) < len(t) - 5                     # both branches
    by_hand = np.where(b_shorter, np.abs(payout - 0.1) * np.abs(l_b - 1.0) / l_b,
                       0.1 * (l_a - 1.0) / l_a) / np.sqrt(length * G)
    np.testing.assert_allclose(r["sigma_star"], by_hand, rtol=1e-9, atol=1e-15)


def test_a_winch_run_of_the_headless_runner_analyses_against_its_reference(tmp_path):
    """The runner on the scene above with a `winch:` key (1 m/s commanded, reached at
    2 m/s² by 0.5 s): L(t) is the drum's, 2 → 2 + 0.25 + 0.5 = 2.75 m at 1 s, taken from
    /tether/boundary; the reference takes the recorded drum and converges, and ε* is small.
    (This revision's Simulation keeps the element count of a scene without tracking: the
    run with a changing count is the one above, through the model API.)"""
    from vbvfe_ros.runner import run_scenario
    from vbvfe_ros.scenario import parse_scenario
    d = dict(REAL_WINCH_SCENE, duration=1.0,
             winch={"speed": 1.0, "max_acceleration": 2.0})
    rec = tmp_path / "runner_winch.mcap"
    assert run_scenario(parse_scenario(d), rec)["status"] == "ok"
    r = analyse_recording(rec)
    t, s = r["t"], r["summary"]
    length = np.where(t < 0.5, 2.0 + t ** 2, 2.25 + (t - 0.5))
    np.testing.assert_allclose(r["length_out"], length, rtol=0, atol=1e-12)
    assert s["winch"] and s["length_out_end"] == pytest.approx(2.75, abs=1e-12)
    assert s["reference_converged"] and 0 < s["eps_star_max"] < 0.01


def test_a_generalized_alpha_reference_agrees_with_the_rk4_one(winch_run):
    """The winch run's reference by generalized-α (the default 'other' for an RK4 recording)
    converges and gives ε* within 0.01 % of L, as the RK4 reference does."""
    s = analyse_recording(winch_run, reference_integrator_choice="other")["summary"]
    assert s["reference_integrator"] == "generalized-alpha"
    assert s["reference_converged"] and s["eps_star_max"] < 0.01


def test_a_recording_of_padded_samples_is_refused_in_one_line(tmp_path, capsys):
    """Samples of several node counts written with their NaN padding (not cut to each
    sample's own nodes) are not a truncated recording: a one-line error that says so."""
    path = tmp_path / "padded.mcap"
    scenario = load_scenario(WINCH_SCENE)
    rec = McapRecorder(path)
    rec.add_metadata("scenario", {"yaml": json.dumps(scenario.to_dict()), "source": "test"})
    for i, n in enumerate((3, 2)):                 # 3 elements, then 2 padded to 4 nodes
        positions = np.full((1, 4, 3), np.nan)
        positions[0, :n + 1] = np.column_stack((np.zeros(n + 1), np.zeros(n + 1),
                                                -np.linspace(0.0, 10.0, n + 1)))
        tension = np.full((1, 3), np.nan)
        tension[0, :n] = 1.0
        boundary = np.array([[10.0, 0.0, 0.0, 0.0, 1e-5, 0.0, 10.0, 0.0]])
        # the messages go out with all 4 nodes (sample_messages cuts to the bodies' count: it
        # is told 3 elements), the second sample's last one NaN, and /tether/bodies says n:
        # a writer that did not cut its padding
        one = Samples(np.array([0.1 * i]), positions, np.tile([0.0, 0.0, -1.0], (1, 4, 1)),
                      tension, np.array([[0.0, 0.0, 1.0]]), boundary, np.array([[3, 0]]))
        for topic, type_name, data in sample_messages(one, 0, np.zeros(3)):
            if topic == "/tether/bodies":
                data = cdr.float64_multiarray([n, 0], label=["N_A", "N_B"])
            rec.write(topic, type_name, data, int(round(0.1 * i * 1e9)))
    rec.close()
    assert analyze([str(path), "--out", str(tmp_path / "a"), "--no-reference"]) == 2
    err = capsys.readouterr().err.strip()
    assert "the last 1 NaN" in err and "padding" in err and "\n" not in err
