# SPDX-License-Identifier: MIT
"""The Python module against the CLI: the same run gives the same numbers, bit for bit.

Run from ctest (python/CMakeLists.txt: one ctest test python_<name> per test_<name>) with
PYTHONPATH=<build>/python, CMGLAB_BINARY and CMGLAB_SOURCE_DIR set, under Debian's
/usr/bin/python3. Every temporary file is in a directory of its own (ctest runs these in
parallel).
"""
import csv
import json
import math
import os
import struct
import subprocess
import sys
import tempfile
import threading

import numpy as np
import pytest

import cmglab

BINARY = os.environ["CMGLAB_BINARY"]
SOURCE = os.environ["CMGLAB_SOURCE_DIR"]
SINGLE_LOOP = os.path.join(SOURCE, "resources/sequences/ecp750/single-loop.json")
RECOVERY = os.path.join(SOURCE, "resources/sequences/gyrobike/recovery.json")


def cli(*args, home=None):
    env = dict(os.environ)
    if home:
        env["XDG_DATA_HOME"] = home
    return subprocess.run([BINARY, *args], capture_output=True, text=True, env=env)


def cli_error(*args):
    """The one-line message `cmglab ARGS` exits 2 with, without its "cmglab: " prefix."""
    p = cli(*args)
    assert p.returncode == 2, (args, p.returncode, p.stderr)
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("cmglab: "), p.stderr
    return lines[0][len("cmglab: "):]


def read_frames_bin(run_dir):
    """frames.bin (docs/run-format.md, format 2) read without the module: (frames, width) array."""
    with open(os.path.join(run_dir, "frames.bin"), "rb") as f:
        data = f.read()
    assert data[:8] == b"CMGFRMS1"
    version, width = struct.unpack_from("<II", data, 8)
    assert version == 2, version
    blocks, pos = [], 64
    while pos + 16 <= len(data):
        magic, frames = struct.unpack_from("<II", data, pos)
        assert magic == 0x42474D43, (pos, magic)
        n = frames * width * 8
        blocks.append(np.frombuffer(data, dtype="<f8", count=frames * width, offset=pos + 16))
        pos += 16 + n
    assert pos == len(data), "torn tail in a finished run"
    return np.concatenate(blocks).reshape(-1, width)


def c_g(value, digits):
    """printf("%.<digits>g") as the CSV export writes it (Python's 'g' rounds the same way)."""
    if math.isnan(value):
        return "nan" if math.copysign(1.0, value) > 0 else "-nan"
    return format(value, f".{digits}g")


def assert_same_bits(a, b, what):
    """Equal as IEEE-754 bit patterns (NaN payloads and the sign of zero included)."""
    a, b = np.ascontiguousarray(a, dtype="<f8"), np.ascontiguousarray(b, dtype="<f8")
    assert a.shape == b.shape, (what, a.shape, b.shape)
    differ = np.nonzero(a.view("<u8") != b.view("<u8"))[0]
    assert differ.size == 0, "%s: %d values differ, first at %d: %r != %r" % (
        what, differ.size, differ[0], a[differ[0]], b[differ[0]])


# Wall-clock measurements of the control thread (core/runtime/control_loop.cpp): they differ
# between two runs of the same case, so only a comparison within one run covers them.
WALL_CLOCK = {"loop.jitter", "loop.compute"}


def assert_matches_csv(signals, csv_path, skip=()):
    """Every column of a --record / runs export CSV is the text of the module's array."""
    with open(csv_path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    assert header[0] == "t"
    for c, name in enumerate(header):
        column = signals[name]
        assert isinstance(column, np.ndarray) and column.dtype == np.float64, name
        assert len(column) == len(body), name
        if name in skip:
            continue
        # The CSV writes t with 17 significant digits (exact) and signals with 10.
        digits = 17 if name == "t" else 10
        texts = [c_g(v, digits) for v in column.tolist()]
        bad = [i for i, (x, row) in enumerate(zip(texts, body)) if x != row[c]]
        assert not bad, "%s: row %d: module %s, CSV %s" % (name, bad[0], texts[bad[0]],
                                                           body[bad[0]][c])
    return header, body


def only_run(runs):
    (name,) = os.listdir(runs)
    return os.path.join(runs, name)


def test_run_signals_equal_the_cli_record_csv_and_its_run_log_bit_for_bit():
    with tempfile.TemporaryDirectory() as tmp:
        # The same case run by the CLI and by the module: every deterministic column equal.
        record = os.path.join(tmp, "run.csv")
        runs = os.path.join(tmp, "runs")
        p = cli("run", "--rig", "gyrobike", "--sequence", RECOVERY, "--set", "controller.mode=lqr",
                "--record", record, "--runs-dir", runs)
        assert p.returncode == 0, p.stderr
        r = cmglab.run("gyrobike", sequence=RECOVERY, set={"controller.mode": "lqr"})
        header, body = assert_matches_csv(r.signals, record, skip=WALL_CLOCK)
        cli_frames = read_frames_bin(only_run(runs))
        # One run, the module's: the CLI's export of its log matches every column, timing too.
        mine = os.path.join(tmp, "mine")
        kept = cmglab.run("gyrobike", sequence=RECOVERY, set={"controller.mode": "lqr"},
                          runs_dir=mine)
        exported = os.path.join(tmp, "export.csv")
        p = cli("runs", "export", kept.run_dir, "--out", exported, "--no-sidecar")
        assert p.returncode == 0, p.stderr
        assert_matches_csv(kept.signals, exported)
        assert_same_bits(kept.frames, read_frames_bin(kept.run_dir), "frames of the kept run")
    assert len(body) == len(r.signals["t"]) > 1000
    assert set(r.signals) == set(header) | {"tick"}
    assert WALL_CLOCK <= set(header)
    # t has 17 digits in the CSV, so it reads back exactly: equal as doubles, not only as text.
    assert_same_bits(r.signals["t"], np.array([float(row[0]) for row in body]), "t")
    # The CLI's run log holds the doubles themselves: every deterministic column, every bit.
    for c, name in enumerate(["tick", "t"] + header[1:]):
        if name not in WALL_CLOCK:
            assert_same_bits(r.signals[name], cli_frames[:, c], name)
            assert_same_bits(kept.signals[name], r.signals[name], name)
    # The signals are views into the one frames array (no copy per signal or sample).
    assert np.shares_memory(r.signals["phi"], r.frames)
    assert r.signals["phi"].base is not None


def test_the_comparison_fails_when_one_value_differs_by_one_ulp():
    with tempfile.TemporaryDirectory() as tmp:
        r = cmglab.run("ecp750", sequence=SINGLE_LOOP, runs_dir=tmp)
        exported = os.path.join(tmp, "export.csv")
        p = cli("runs", "export", r.run_dir, "--out", exported, "--no-sidecar")
        assert p.returncode == 0, p.stderr
        assert_matches_csv(r.signals, exported)
        i = len(r.frames) // 2
        frames = r.frames.copy()
        frames[i, 3] = np.nextafter(frames[i, 3], np.inf)
        with pytest.raises(AssertionError, match="frames: 1 values differ, first at"):
            assert_same_bits(frames, r.frames, "frames")
        signals = dict(r.signals)
        signals["t"] = signals["t"].copy()
        signals["t"][i] = np.nextafter(signals["t"][i], np.inf)  # 17 digits: one ulp shows
        with pytest.raises(AssertionError, match="t: row %d" % i):
            assert_matches_csv(signals, exported)
        name = [s for s in r.signals if s not in ("t", "tick")][0]
        signals = dict(r.signals)
        signals[name] = signals[name] + 1e-6 * np.maximum(1.0, np.abs(signals[name]))
        with pytest.raises(AssertionError, match="%s: row 0" % name):
            assert_matches_csv(signals, exported)


def test_run_summary_is_the_dict_of_cli_summary():
    r = cmglab.run("ecp750", sequence=SINGLE_LOOP)
    p = cli("run", "--rig", "ecp750", "--sequence", SINGLE_LOOP, "--summary", "-")
    s = json.loads(p.stdout)
    assert r.status == s["status"] == "completed"
    assert r.exit_code == p.returncode == 0
    # Wall-clock timing differs between two runs; a run log adds its own keys.
    for key in set(s) - {"wall_time_s", "realtime_factor", "timing"}:
        assert r.summary[key] == s[key], key
    assert set(r.summary) - set(s) == {"telemetry", "recording"}
    assert r.checks == s["checks"] and len(r.checks) > 0
    assert r.run_dir is None
    # A preset's name works as for `cmglab run --sequence single-loop`.
    assert cmglab.run("ecp750", sequence="single-loop").summary["final"] == s["final"]


def test_params_is_the_dict_of_cli_params_json():
    p = cli("params", "--rig", "ecp750", "--json")
    assert p.returncode == 0, p.stderr
    assert cmglab.params("ecp750") == json.loads(p.stdout)
    p = cli("params", "--rig", "gyrobike", "--json", "--set", "plant.backlash_deg=2.5")
    listing = cmglab.params("gyrobike", set={"plant.backlash_deg": 2.5})
    assert listing == json.loads(p.stdout)
    assert {q["name"]: q["value"] for q in listing["parameters"]}["plant.backlash_deg"] == 2.5


def test_sweep_returns_the_columns_of_results_csv():
    kwargs = dict(sequence=RECOVERY, grid={"controller.mode": ["pd", "off"]}, seeds=2,
                  metrics={"phi_deg": "deg(abs(phi))"})
    t = cmglab.sweep("gyrobike", jobs=2, **kwargs)
    assert t["case"].dtype == np.int64 and list(t["case"]) == [0, 1, 2, 3]
    assert list(t["controller.mode"]) == ["pd", "pd", "off", "off"]
    assert t["seed"].dtype == np.int64
    assert t["status"][0] == "completed" and t["status"][3] != "completed"
    assert t["pass:upright at the end"].dtype == np.bool_
    assert t["metric:phi_deg"].dtype == np.float64
    with tempfile.TemporaryDirectory() as tmp:
        p = cli("sweep", "--rig", "gyrobike", "--sequence", RECOVERY, "--grid",
                "controller.mode=pd,off", "--seeds", "2", "--metric", "phi_deg=deg(abs(phi))",
                "--quiet", "--out", tmp)
        assert p.returncode == 1, p.stderr
        with open(os.path.join(tmp, "results.csv"), newline="") as f:
            reader = csv.DictReader(f)
            rows = list(reader)
            assert list(t.keys()) == reader.fieldnames  # same columns, same order
    assert len(rows) == 4
    for i, row in enumerate(rows):
        for name, text in row.items():
            v = t[name][i]
            if name.startswith("pass:"):
                assert bool(v) == (text == "true"), name
            elif isinstance(v, (float, np.floating)):
                # results.csv writes the shortest text that reads back exactly
                assert (math.isnan(v) and text == "") or float(text) == v, (name, text, v)
            else:
                assert str(v) == text, name


def test_open_run_reads_frames_events_and_parameters_of_a_cli_run():
    with tempfile.TemporaryDirectory() as tmp:
        runs = os.path.join(tmp, "runs")
        p = cli("run", "--rig", "ecp750", "--sequence", SINGLE_LOOP, "--runs-dir", runs)
        assert p.returncode == 0, p.stderr
        run_dir = os.path.join(runs, os.listdir(runs)[0])
        frames = read_frames_bin(run_dir)
        with open(os.path.join(run_dir, "events.jsonl")) as f:
            events = [json.loads(line) for line in f]
        with open(os.path.join(run_dir, "meta.json")) as f:
            meta = json.load(f)
        by_path = cmglab.open_run(run_dir)
        by_id = cmglab.open_run(meta["id"], runs_dir=runs)
        latest = cmglab.open_run("latest", runs_dir=runs)
        listed = cmglab.runs(runs_dir=runs)
        p = cli("runs", "list", "--json", "--runs-dir", runs)
        assert listed == json.loads(p.stdout)
        # A run the module keeps reads back as it came.
        kept = cmglab.run("ecp750", sequence=SINGLE_LOOP, runs_dir=os.path.join(tmp, "py"))
        assert os.path.isdir(kept.run_dir)
        assert_same_bits(cmglab.open_run(kept.run_dir).frames, kept.frames, "kept run")
    for run in (by_path, by_id, latest):
        assert run.id == meta["id"] and run.status == "completed" and run.problems == []
        assert run.meta == meta
        assert_same_bits(run.frames, frames, "frames")
        names = ["tick", "t"] + [s["name"] for s in meta["signals"]]
        for c, name in enumerate(names):
            assert_same_bits(run.signals[name], frames[:, c], name)
            assert np.shares_memory(run.signals[name], run.frames)
        assert run.events == events and len(events) > 0
        assert run.parameters == meta["parameters"] and "plant.JD" in run.parameters


def test_bad_rig_parameter_and_file_raise_input_error_with_the_cli_message():
    cases = [
        (lambda: cmglab.run("nosuchrig", sequence=SINGLE_LOOP),
         ["run", "--rig", "nosuchrig", "--sequence", SINGLE_LOOP]),
        (lambda: cmglab.run("ecp750", sequence=SINGLE_LOOP, set={"plant.nosuch": 1}),
         ["run", "--rig", "ecp750", "--sequence", SINGLE_LOOP, "--set", "plant.nosuch=1"]),
        (lambda: cmglab.run("ecp750", sequence=SINGLE_LOOP, set={"plant.JD": "heavy"}),
         ["run", "--rig", "ecp750", "--sequence", SINGLE_LOOP, "--set", "plant.JD=heavy"]),
        (lambda: cmglab.run("ecp750", sequence="/nonexistent/loop.json"),
         ["run", "--rig", "ecp750", "--sequence", "/nonexistent/loop.json"]),
        (lambda: cmglab.params("nosuchrig"), ["params", "--rig", "nosuchrig"]),
        (lambda: cmglab.sweep("gyrobike", sequence=RECOVERY, grid={"plant.backlash_deg": "1:2:0"}),
         ["sweep", "--rig", "gyrobike", "--sequence", RECOVERY, "--grid",
          "plant.backlash_deg=1:2:0", "--quiet", "--out", "/nonexistent/never-written"]),
        (lambda: cmglab.open_run("nosuchrun", runs_dir="/nonexistent/runs"),
         ["runs", "show", "nosuchrun", "--runs-dir", "/nonexistent/runs"]),
    ]
    for call, args in cases:
        with pytest.raises(cmglab.InputError) as e:
            call()
        assert isinstance(e.value, ValueError)
        assert str(e.value) == cli_error(*args), args


def test_the_gil_is_released_while_a_run_goes():
    ticks = [0]
    done = threading.Event()

    def count():
        while not done.is_set():
            ticks[0] += 1

    counter = threading.Thread(target=count)
    counter.start()
    try:
        before = ticks[0]
        r = cmglab.run("gyrobike", sequence=RECOVERY)
        during = ticks[0] - before
    finally:
        done.set()
        counter.join()
    assert r.status == "completed"
    # Holding the GIL through the run would leave the counting thread a few switch intervals.
    assert during > 10000, during


def test_ctrl_c_stops_a_run_and_raises_keyboard_interrupt():
    code = """
import os, signal, sys, threading, cmglab
runs = sys.argv[1]
threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
try:
    cmglab.run("ecp750", duration=1e6, runs_dir=runs)
    print("not interrupted")
except KeyboardInterrupt:
    run = cmglab.open_run("latest", runs_dir=runs)
    print("interrupted", run.status, run.signals["t"][-1] < 1e6)
"""
    with tempfile.TemporaryDirectory() as tmp:
        p = subprocess.run([sys.executable, "-c", code, tmp], capture_output=True, text=True,
                           timeout=120)
    assert p.returncode == 0, p.stderr
    assert p.stdout.split() == ["interrupted", "aborted", "True"], p.stdout


def test_import_works_from_the_build_tree_without_cmglab_resources():
    code = "import cmglab; r = cmglab.run('ecp750', sequence=%r); print(r.status)" % SINGLE_LOOP
    env = {k: v for k, v in os.environ.items() if k != "CMGLAB_RESOURCES"}
    with tempfile.TemporaryDirectory() as tmp:  # not the source or build directory
        p = subprocess.run([os.environ.get("CMGLAB_PYTHON", "/usr/bin/python3"), "-c", code],
                           capture_output=True, text=True, env=env, cwd=tmp)
        assert p.returncode == 0, p.stderr
        assert p.stdout.strip() == "completed"
        p = subprocess.run([os.environ.get("CMGLAB_PYTHON", "/usr/bin/python3"), "-c",
                            "import cmglab; print(cmglab.resource_dir(), cmglab.__file__)"],
                           capture_output=True, text=True, env=env, cwd=tmp)
    resources, module = p.stdout.split()
    assert resources == os.path.realpath(os.path.join(SOURCE, "resources"))
    assert os.path.dirname(module) == os.path.join(os.environ["CMGLAB_BUILD_DIR"], "python")
    assert cmglab.__version__
