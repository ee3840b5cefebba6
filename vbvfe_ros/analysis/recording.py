"""A recording as the analysis reads it: its scenario, and the tether's samples as arrays.

With a winch the element count changes with the length out, so the messages of one recording
differ in length from sample to sample.  The samples are therefore padded to the largest node
count with NaN, and each sample keeps its own counts: (N_A, N_B) from /tether/bodies, and the
number of nodes its /tether/nodes message holds.  Every step that follows slices sample i to
its own nodes (``n_nodes[i]``) and elements (``n_nodes[i] - 1``)."""
import json
import warnings
from collections import defaultdict

import numpy as np
from mcap_ros2.decoder import DecoderFactory

from ..io.reader import _FAST, TETHER_TOPICS, _iter_raw, _label_list, mcap_file, read_metadata
from ..model import Samples
from ..scenario import parse_scenario
from .pilot import sample_bodies

#: the columns of /tether/boundary in the model's order (older recordings: the first six; a
#: recording without labels is read by this order)
BOUNDARY_COLUMNS = Samples.BOUNDARY_LABELS


def padded_tether_arrays(path):
    """The tether topics of a recording, one row per sample (the distinct log times of any of
    them), each row padded with NaN to the topic's longest message; a topic without a message
    at a sample's time is all NaN there.

    :returns: dict with ``t`` (n,) s, ``nodes`` (n, n_max, 3), ``tension`` (n, n_max − 1 or
        the longest), ``top_force`` (n, 3), ``boundary`` (n, width), ``bodies`` (n, 2),
        ``n_nodes`` and ``n_tension`` (n,) int: the length of each sample's own message (−1
        where there is none), ``boundary_labels``."""
    key_of = {topic: key for key, topic in TETHER_TOPICS.items()}
    rows = defaultdict(dict)                       # log time -> key -> row
    factory, decoders = DecoderFactory(), {}
    labels = None
    for channel, schema, message in _iter_raw(path, set(key_of)):
        key = key_of[channel.topic]
        expected, fast, slow = _FAST[key]
        if schema is None or schema.name != expected:
            raise ValueError(f"{channel.topic}: expected {expected}, found "
                             f"{schema.name if schema else 'no schema'}")
        row = fast(message.data) if channel.message_encoding == "cdr" else None
        if row is None:
            decoder = decoders.get(channel.id)
            if decoder is None:
                decoder = decoders[channel.id] = factory.decoder_for(channel.message_encoding,
                                                                     schema)
            msg = decoder(message.data)
            row = slow(msg)
            if key == "boundary" and labels is None:
                dims = msg.layout.dim
                labels = dims[0].label.split(",") if dims and dims[0].label else []
        elif key == "boundary" and labels is None:
            labels = _label_list(message.data)
        rows[message.log_time][key] = np.asarray(row, dtype=float)
    times = sorted(rows)
    n = len(times)

    def padded(key, default_width):
        lengths = np.array([len(rows[t][key]) if key in rows[t] else -1 for t in times],
                           dtype=np.int64)
        width = max(int(lengths.max()) if n else -1, default_width)
        out = np.full((n, width), np.nan)
        for i, t in enumerate(times):
            if key in rows[t]:
                out[i, :lengths[i]] = rows[t][key]
        return out, lengths

    nodes, node_values = padded("nodes", 0)
    tension, n_tension = padded("tension", 0)
    log_ns = np.asarray(times, dtype=np.int64)
    return {
        "t": log_ns.astype(float) * 1e-9, "log_time_ns": log_ns,
        "nodes": nodes.reshape(n, -1, 3),
        "n_nodes": np.where(node_values >= 0, node_values // 3, -1),
        "tension": tension, "n_tension": n_tension,
        "top_force": padded("top_force", 3)[0],
        "boundary": padded("boundary", 6)[0],
        "bodies": padded("bodies", 2)[0],
        "boundary_labels": labels or [],
    }


def boundary_column(boundary, labels, name):
    """Column `name` of /tether/boundary (by the recording's labels, else by the contract's
    order), or None if the recording has no such column (an older recording) or it is NaN."""
    names = labels if labels else BOUNDARY_COLUMNS
    if name not in names:
        return None
    k = list(names).index(name)
    if k >= boundary.shape[1] or not np.all(np.isfinite(boundary[:, k])):
        return None
    return boundary[:, k]


def read_recording(path):
    """The scenario and the complete samples of a recording (a truncated one: up to its last
    whole sample, with a warning), as arrays; `complete` says whether every sample was.

    Besides the topics' arrays (padded: :func:`padded_tether_arrays`): ``counts`` (N_A, N_B)
    of each sample (:func:`pilot.sample_bodies`), ``n_nodes`` (n,), ``length_out`` L(t) (m,
    the column "length_out", else L_A + L_B), ``payout_speed`` (m/s, the column
    "payout_speed", else 0: the drum of an older recording is locked) and ``winch`` (whether
    the drum ran: the length out changed or the payout was not 0)."""
    path = mcap_file(path)                      # a node's rosbag2 directory: its .mcap
    meta = read_metadata(path)
    if "scenario" not in meta:
        raise ValueError(f"{path}: no scenario metadata record; not a vbvfe_ros recording")
    scenario = parse_scenario(json.loads(meta["scenario"]["yaml"]), source=str(path))
    arr = padded_tether_arrays(path)
    t = np.asarray(arr["t"], dtype=float)
    if arr["tension"].shape[1] == 0:
        raise ValueError(f"{path}: no tension messages; not a vbvfe_ros tether recording")
    n_nodes = arr["n_nodes"]
    own = np.where(np.all(np.isfinite(arr["bodies"]), axis=1),
                   np.nan_to_num(arr["bodies"]).sum(axis=1) + 1, -1).astype(np.int64)
    for i in np.nonzero((own > 0) & (n_nodes > own))[0]:
        if np.all(np.isnan(arr["nodes"][i, own[i]:n_nodes[i]])):
            raise ValueError(f"{path}: /tether/nodes at t = {t[i]:.6g} s holds {n_nodes[i]} "
                             f"nodes, the last {n_nodes[i] - own[i]} NaN, for the "
                             f"{own[i] - 1} elements of /tether/bodies: samples recorded "
                             "with their padding (each sample is its own n_nodes_of nodes)")
    # a sample is whole with every tether topic (a node's bag may cut between them), each of
    # its own length: one tension per element
    complete = (n_nodes >= 2) & (arr["n_tension"] == n_nodes - 1)
    for key in ("top_force", "boundary"):
        complete &= np.all(np.isfinite(arr[key]), axis=1)
    for i in np.nonzero(complete)[0]:
        complete[i] = np.all(np.isfinite(arr["nodes"][i, :n_nodes[i]]))
    if not complete.all():
        warnings.warn(f"{path}: the last {np.sum(~complete)} sample(s) are incomplete "
                      "(a truncated recording); analysing up to the last whole sample")
    keep = np.nonzero(complete)[0]
    keep = keep[:np.argmax(np.diff(np.r_[keep, -1]) != 1) + 1] if len(keep) else keep
    if len(keep) == 0:
        raise ValueError(f"{path}: no complete sample to analyse")
    n_nodes = n_nodes[keep]
    width = int(n_nodes.max())
    bodies = arr["bodies"][keep]
    counts = sample_bodies(bodies, scenario.method.elements)
    for i, (n_a, n_b) in enumerate(counts):
        if n_a + n_b + 1 != n_nodes[i]:
            raise ValueError(f"{path}: /tether/bodies says {n_a} + {n_b} elements at "
                             f"t = {t[keep][i]:.6g} s but /tether/nodes holds {n_nodes[i]} "
                             "nodes")
    boundary, labels = arr["boundary"][keep], arr["boundary_labels"]
    length = boundary_column(boundary, labels, "length_out")
    if length is None:                           # before the winch: L_A + L_B
        length = boundary_column(boundary, labels, "L_A") + boundary_column(boundary, labels,
                                                                            "L_B")
    payout = boundary_column(boundary, labels, "payout_speed")
    # a recording from before the winch has a locked drum (its L_A + L_B may differ by a
    # rounding from sample to sample: that is not a payout)
    winch = payout is not None and bool(np.ptp(length) > 0.0 or np.any(payout != 0.0))
    if payout is None:
        payout = np.zeros(len(keep))
    if not np.all(length > 0.0):
        raise ValueError(f"{path}: /tether/boundary's length_out is not positive in a sample")
    return {"path": path, "scenario": scenario, "t": t[keep],
            "nodes": arr["nodes"][keep, :width], "n_nodes": n_nodes,
            "tension": arr["tension"][keep, :width - 1], "top_force": arr["top_force"][keep],
            "boundary": boundary, "boundary_labels": labels,
            "counts": counts, "length_out": length, "payout_speed": payout,
            "winch": winch,
            "complete": bool(complete.all())}
