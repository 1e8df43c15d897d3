"""The ``python -m fdes_theory step MODEL.json [--json] [--exact]`` command.

A handful of cases run the command in a subprocess exactly as a user would
(``sys.executable -m fdes_theory``); everything else calls
:func:`fdes_theory.cli.main` in-process, which is the same code without the
interpreter start-up. Every bad model or bad command line must give exit
status 2, nothing on stdout, and exactly one stderr line naming the field (or
the file), never a traceback.
"""

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from fdes_theory.cli import main
from fdes_theory.textbook import EXAMPLE1

ROOT = Path(__file__).resolve().parents[1]

# Examples 1–3 of the thesis (§4.3.1, Fig. 4.2).
S0, EV, D = EXAMPLE1.state.tolist(), EXAMPLE1.events.tolist(), EXAMPLE1.degrees.tolist()
L, W = EXAMPLE1.L.tolist(), EXAMPLE1.W.tolist()
EXAMPLE2_EVENT_STATES = [[0.504, 0.144, 0.04], [0.08, 0.168, 0.04], [0.08, 0.14, 0.056]]
KEYS = {"next_state", "event_next_states", "observability", "controllability"}


def model(**change):
    """The Examples 1–3 model with fields changed; a value of ``...`` removes the field."""
    d = {"state": S0, "events": EV, "observability_degrees": D, "L": L, "W": W}
    d.update(change)
    return {k: v for k, v in d.items() if v is not ...}


def text(**change):
    """The model as a user would write it; NaN and ±inf become JSON's NaN/Infinity."""
    return json.dumps(model(**change))


def write(tmp_path, content, name="model.json"):
    path = tmp_path / name
    if isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content, encoding="utf-8")
    return path


def spawn(*args, cwd):
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(
        [str(ROOT), *filter(None, [os.environ.get("PYTHONPATH")])]), PYTHONIOENCODING="utf-8")
    r = subprocess.run([sys.executable, "-m", "fdes_theory", *map(str, args)], cwd=cwd,
                       env=env, capture_output=True, encoding="utf-8", timeout=120)
    return r.returncode, r.stdout, r.stderr


def call(argv, capsys):
    try:
        code = main([str(a) for a in argv])
    except SystemExit as exc:  # argparse exits on a bad command line
        code = exc.code
    out, err = capsys.readouterr()
    return code, out, err


def assert_one_error_line(code, out, err, pattern):
    assert code == 2
    assert out == ""
    assert "Traceback" not in err
    assert err.endswith("\n") and err.count("\n") == 1, f"expected one stderr line, got {err!r}"
    assert re.search(pattern, err), f"{pattern!r} not in {err!r}"


# --- good models ---------------------------------------------------------------------------

def test_examples_1_to_3_json(tmp_path):
    code, out, err = spawn("step", write(tmp_path, text()), "--json", cwd=tmp_path)
    assert (code, err) == (0, "")
    doc = json.loads(out)
    assert set(doc) == KEYS
    assert doc["next_state"] == pytest.approx([0.504, 0.168, 0.056])  # eq. 4.8, 4.5
    assert [s for row in doc["event_next_states"] for s in row] == pytest.approx(
        [s for row in EXAMPLE2_EVENT_STATES for s in row])
    assert doc["observability"] == pytest.approx(244 / 275)  # eq. 4.9: 0.887273
    assert doc["controllability"] == pytest.approx(0.8992)  # eq. 4.10, Example 3


def test_examples_1_to_3_json_exact(tmp_path):
    code, out, err = spawn("step", write(tmp_path, text()), "--json", "--exact", cwd=tmp_path)
    assert (code, err) == (0, "")
    doc = json.loads(out)
    assert doc["next_state"] == ["63/125", "21/125", "7/125"]
    assert doc["event_next_states"] == [["63/125", "18/125", "1/25"], ["2/25", "21/125", "1/25"],
                                        ["2/25", "7/50", "7/125"]]
    assert doc["observability"] == "244/275"
    assert doc["controllability"] == "562/625"  # 0.8992


def test_example_1_without_degrees(tmp_path):
    code, out, err = spawn("step", write(tmp_path, text(observability_degrees=...)), "--json",
                           cwd=tmp_path)
    assert (code, err) == (0, "")
    doc = json.loads(out)
    assert doc["next_state"] == pytest.approx([0.63, 0.21, 0.07])  # eq. 4.4, 4.5
    assert [s for row in doc["event_next_states"] for s in row] == pytest.approx(
        [0.63, 0.18, 0, 0, 0.21, 0, 0, 0.04, 0.07])


def test_readable_output_shows_the_next_state(tmp_path):
    code, out, err = spawn("step", write(tmp_path, text()), cwd=tmp_path)
    assert (code, err) == (0, "")
    assert "[0.504, 0.168, 0.056]" in out.splitlines()[0]
    assert "0.887273" in out and "0.8992" in out


def test_readable_output_exact(tmp_path, capsys):
    code, out, err = call(["step", write(tmp_path, text()), "--exact"], capsys)
    assert (code, err) == (0, "")
    assert "[63/125, 21/125, 7/125]" in out.splitlines()[0]
    assert "244/275" in out


def test_without_L_and_W(tmp_path, capsys):
    path = write(tmp_path, text(L=..., W=...))
    code, out, err = call(["step", path, "--json"], capsys)
    assert (code, err) == (0, "")
    doc = json.loads(out)
    assert doc["observability"] is None and doc["controllability"] is None
    code, out, _ = call(["step", path], capsys)
    assert code == 0 and "no L given" in out and "no W given" in out


def test_null_optional_fields_mean_absent(tmp_path, capsys):
    path = write(tmp_path, text(observability_degrees=None, L=None, W=None))
    code, out, err = call(["step", path, "--json", "--exact"], capsys)
    assert (code, err) == (0, "")
    doc = json.loads(out)
    assert doc["next_state"] == ["63/100", "21/100", "7/100"]
    assert doc["observability"] is None and doc["controllability"] is None


def test_all_zero_state(tmp_path, capsys):
    path = write(tmp_path, text(state=[0, 0, 0]))
    code, out, err = call(["step", path, "--json"], capsys)
    assert (code, err) == (0, "")
    doc = json.loads(out)
    assert doc["next_state"] == [0, 0, 0]
    assert doc["observability"] == 1 and doc["controllability"] == 1  # documented conventions


def test_one_state_one_event(tmp_path, capsys):
    path = write(tmp_path, json.dumps({"state": [0.5], "events": [[[0.8]]],
                                       "observability_degrees": [1], "L": [[0]], "W": [[1]]}))
    code, out, err = call(["step", path, "--json", "--exact"], capsys)
    assert (code, err) == (0, "")
    assert json.loads(out) == {"next_state": ["2/5"], "event_next_states": [["2/5"]],
                               "observability": "1", "controllability": "4/5"}


def test_help_exits_zero(capsys):
    code, out, _ = call(["step", "--help"], capsys)
    assert code == 0 and "MODEL.json" in out


# --- bad input: exit 2, nothing on stdout, one stderr line naming the field -----------------
#
# One table for bad models and bad command lines. ``content`` is written to model.json
# (MISSING: no file, DIRECTORY: a directory of that name); MODEL in ``argv`` is its path.

MISSING, DIRECTORY = object(), object()
MODEL = object()
NAN, INF = float("nan"), float("inf")
STEP, EXACT = ("step", MODEL), ("step", MODEL, "--exact")


def events_1(m):
    """Example 1's events with events[1] replaced by ``m``."""
    return [EV[0], m, EV[2]]


def bad(id_, content, pattern, argv=STEP):
    return pytest.param(content, argv, pattern, id=id_)


BAD = [
    bad("bad-json", '{"state": [0.4, 0.7, 0.2], "events": [', r"model\.json: not valid JSON"),
    bad("empty-file", "", r"model\.json: not valid JSON"),
    bad("not-an-object", json.dumps(S0), r"^error: model: expected a JSON object"),
    bad("null", "null", r"^error: model: expected a JSON object"),
    bad("missing-state", text(state=...), r"^error: state: missing required field"),
    bad("missing-events", text(events=...), r"^error: events: missing required field"),
    bad("unknown-field", text(Lmatrix=L), r"^error: Lmatrix: unknown field"),
    bad("state-2d", text(state=[S0]), r"^error: state: expected 1 dimensions"),
    bad("state-null", text(state=None), r"^error: state: expected an array"),
    bad("events-object", text(events={"alpha1": EV[0]}),
        r"^error: events: expected a non-empty list"),
    bad("events[1]-wrong-shape", text(events=events_1([[0, 1], [1, 0]])),
        r"^error: events\[1\]: expected a 3×3"),
    bad("events[1]-ragged", text(events=events_1([[0, 0.3, 0], [0, 0.3], [0, 0.3, 0]])),
        r"^error: events\[1\]: expected a rectangular array"),
    bad("events[1]-value-1.5", text(events=events_1([[0, 1.5, 0]] * 3)),
        r"^error: events\[1\]: expected values in \[0, 1\], got 1.5"),
    bad("state-NaN", text(state=[0.4, NAN, 0.2]), r"^error: state: expected a finite value"),
    bad("W-minus-Infinity", text(W=[[0, 0, -INF], W[1], W[2]]),
        r"^error: W: expected a finite value"),
    bad("L-Infinity", text(L=[[0, INF, 0.85], L[1], L[2]]), r"^error: L: expected a finite value"),
    bad("degrees-string-value", text(observability_degrees=["0.8", 0.8, 0.8]),
        r"^error: observability_degrees: expected numbers"),
    bad("state-boolean", text(state=[0.4, True, 0.2]), r"^error: state: expected numbers"),
    bad("degrees-count-mismatch", text(observability_degrees=[0.8, 0.8]),
        r"^error: observability_degrees: expected one degree per event \(3\), got 2"),
    bad("L-wrong-size", text(L=[[0, 0.35], [0.35, 0]]), r"^error: L: expected a 3×3 matrix"),
    bad("W-not-square", text(W=W[:2]), r"^error: W: expected a 3×3 matrix"),
    bad("state-huge-integer", text(state=[0.4, 0.7, 0.2]).replace("0.7", "1" * 400),
        r"^error: state: expected values in \[0, 1\]"),
    bad("state-nested-40-deep",
        json.dumps({"state": json.loads("[" * 40 + "0.5" + "]" * 40), "events": EV}),
        r"^error: state: expected 1 dimensions"),
    bad("json-nested-too-deeply", '{"state": ' + "[" * 100_000 + "]" * 100_000 + "}",
        r"model\.json: .*nested too deeply"),
    bad("exact-events[2]-NaN", text(events=[EV[0], EV[1], [[0, NAN, 0]] * 3]),
        r"^error: events\[2\]: expected a finite value", EXACT),
    bad("exact-L-minus-Infinity", text(L=[[0, -INF, 0.85], L[1], L[2]]),
        r"^error: L: expected a finite value", EXACT),
    bad("exact-state-1.5", text(state=[0.4, 1.5, 0.2]),
        r"^error: state: expected values in \[0, 1\], got 1.5", (*EXACT, "--json")),
    bad("not-utf-8", b'{"state": [0.4, 0.7, 0.2], "events": []}\xff',
        r"model\.json: cannot read the file"),
    bad("nonexistent-file", MISSING, r"model\.json: no such file"),
    bad("directory", DIRECTORY, r"model\.json: cannot read the file"),
    # bad command lines (model.json itself is valid)
    bad("no-subcommand", text(), r"required: command", ()),
    bad("unknown-subcommand", text(), r"invalid choice: 'frob'", ("frob", MODEL)),
    bad("step-without-model", text(), r"required: model", ("step",)),
    bad("unknown-flag", text(), r"unrecognized arguments: --frob", (*STEP, "--frob")),
    bad("flag-before-subcommand", text(), r"required: command", ("--json",)),
    bad("two-models", text(), r"unrecognized arguments: .*model\.json", (*STEP, MODEL)),
]

# The rows that also run in a subprocess (each spawn costs an interpreter start-up).
SPAWNED = {"bad-json", "state-NaN", "W-minus-Infinity", "state-huge-integer",
           "json-nested-too-deeply", "exact-events[2]-NaN", "nonexistent-file", "directory",
           "no-subcommand", "unknown-subcommand", "unknown-flag"}


def command_line(tmp_path, content, argv):
    path = tmp_path / "model.json"
    if content is DIRECTORY:
        path.mkdir()
    elif content is not MISSING:
        write(tmp_path, content)
    return [path if a is MODEL else a for a in argv]


@pytest.mark.parametrize("content, argv, pattern", BAD)
def test_bad_input(tmp_path, capsys, content, argv, pattern):
    code, out, err = call(command_line(tmp_path, content, argv), capsys)
    assert_one_error_line(code, out, err, pattern)


@pytest.mark.parametrize("content, argv, pattern", [p for p in BAD if p.id in SPAWNED])
def test_bad_input_as_a_user_runs_it(tmp_path, content, argv, pattern):
    code, out, err = spawn(*command_line(tmp_path, content, argv), cwd=tmp_path)
    assert_one_error_line(code, out, err, pattern)


# --- attention (Chapter 7) -----------------------------------------------------------------

ATTENTION_KEYS = {"attended", "weight", "Oa", "Ca", "pan_deg", "tilt_deg"}


def test_attention_json_has_one_entry_per_decision_cycle(capsys):
    code, out, err = call(["attention", "--experiment", "1", "--seed", "0", "--json"], capsys)
    assert code == 0 and err == ""
    cycles = json.loads(out)["cycles"]
    assert len(cycles) == 30 and all(set(c) == ATTENTION_KEYS for c in cycles)
    assert isinstance(cycles[0]["attended"], int)
    again = call(["attention", "--experiment", "1", "--seed", "0", "--json"], capsys)[1]
    assert again == out


def test_attention_frames_and_the_directory_guard(tmp_path, capsys):
    d = tmp_path / "frames"
    code, out, _ = call(["attention", "--experiment", "1", "--seed", "1", "--frames", d], capsys)
    assert code == 0 and out.splitlines()[0].startswith("cycle")
    assert sorted(p.name for p in d.glob("*.png"))[:2] == ["frame_000.png", "frame_001.png"]
    assert len(list(d.glob("*.png"))) == 30
    # our own directory can be written again
    assert call(["attention", "--experiment", "1", "--seed", "1", "--frames", d], capsys)[0] == 0
    (d / "notes.txt").write_text("mine")
    code, out, err = call(["attention", "--experiment", "1", "--frames", d], capsys)
    assert_one_error_line(code, out, err, r"--frames: .* did not write \(notes\.txt\).*--force")
    assert call(["attention", "--experiment", "1", "--frames", d, "--force"], capsys)[0] == 0
    assert (d / "notes.txt").read_text() == "mine"


@pytest.mark.parametrize(("argv", "pattern"), [
    (["attention", "--experiment", "4"], r"argument --experiment: invalid choice: 4"),
    (["attention"], r"required: --experiment"),
    (["attention", "--experiment", "1", "--seed", "-1"], r"--seed: expected a whole number"),
])
def test_attention_bad_arguments(argv, pattern, capsys):
    assert_one_error_line(*call(argv, capsys), pattern)


def test_attention_frames_must_be_a_directory(tmp_path, capsys):
    f = tmp_path / "file.png"
    f.write_bytes(b"x")
    code, out, err = call(["attention", "--experiment", "1", "--frames", f], capsys)
    assert_one_error_line(code, out, err, r"--frames: .* is not a directory")


def test_attention_as_a_user_runs_it_gives_the_same_numbers(tmp_path, capsys):
    code, out, err = spawn("attention", "--experiment", "1", "--seed", "3", "--json",
                           cwd=tmp_path)
    assert code == 0 and err == ""
    inproc = call(["attention", "--experiment", "1", "--seed", "3", "--json"], capsys)[1]
    assert json.loads(out) == json.loads(inproc)
# --- Chapter 6: pull and reproduce table-6.2 ------------------------------------------------

def test_pull_command_prints_metrics_and_refuses_to_overwrite(tmp_path, capsys):
    argv = ["pull", "--case", 3, "--method", "sequencing", "--seed", 2, "--time-limit", 15,
            "--json"]
    code, out, err = call(argv, capsys)
    assert code == 0 and err == ""
    doc = json.loads(out)
    assert doc["case"] == "III" and doc["method"] == "sequencing" and doc["seed"] == 2
    assert {"anchoring_success", "collisions", "goal_reached"} <= set(doc)
    assert call(argv, capsys)[1] == out                         # same seed, same numbers
    plot = tmp_path / "pull.png"
    plot.write_text("keep me")
    code, out, err = call(["pull", "--case", 1, "--method", "fdes", "--plot", plot,
                           "--time-limit", 2], capsys)
    assert_one_error_line(code, out, err, "exists")
    assert plot.read_text() == "keep me"


@pytest.mark.parametrize("argv,pattern", [
    (["pull", "--case", 4, "--method", "fdes"], "case"),
    (["pull", "--case", 1, "--method", "magic"], "method"),
    (["pull", "--case", 1, "--method", "fdes", "--seed", -1], "seed"),
    (["pull", "--case", 1, "--method", "fdes", "--time-limit", 0], "time-limit"),
    (["nav", "--chapter", 5, "--case", 1, "--coordinator", "fdes", "--time-limit", -1],
     "time-limit"),
    (["reproduce", "table-6.2", "--trials", 0, "--json"], "trials"),
])
def test_pull_bad_arguments(argv, pattern, capsys):
    assert_one_error_line(*call(argv, capsys), pattern)


def test_reproduce_table_6_2_json(capsys):
    code, out, err = call(["reproduce", "table-6.2", "--trials", 1, "--seed", 0,
                           "--time-limit", 10, "--json"], capsys)
    assert code == 0
    rows = json.loads(out)["rows"]
    assert [r["method"] for r in rows] == ["fdes", "sequencing"]
    for r in rows:
        assert {"method", "trials", "anchoring_success_rate", "collisions_total",
                "trials_with_collision", "trials_with_collision_ci",
                "goal_reached_rate"} <= set(r)
        assert r["trials"] == 1 and 0 <= r["anchoring_success_rate"] <= 1
    assert [r["carry"] for r in rows] == ["predicted", None]     # sequencing has no modulator
    code, out, _ = call(["reproduce", "table-6.2", "--trials", 1, "--time-limit", 5,
                         "--carry", "executed", "--json"], capsys)
    assert code == 0 and json.loads(out)["rows"][0]["carry"] == "executed"


def test_carry_option_of_pull_and_attention(capsys):
    docs = {}
    for carry in ("predicted", "executed"):
        code, out, _ = call(["pull", "--case", 3, "--method", "fdes", "--time-limit", 3,
                             "--carry", carry, "--json"], capsys)
        assert code == 0
        docs[carry] = json.loads(out)
    assert docs["predicted"]["carry"] == "predicted" and docs["executed"]["carry"] == "executed"
    code, out, _ = call(["attention", "--experiment", 2, "--carry", "executed", "--json"],
                        capsys)
    assert code == 0
    cycles = json.loads(out)["cycles"]
    assert [c["attended"] for c in cycles[:10]] == [cycles[0]["attended"]] * 10
    assert_one_error_line(*call(["pull", "--case", 1, "--method", "fdes", "--carry", "both"],
                                capsys), "carry")
    assert_one_error_line(*call(["reproduce", "table-5.1", "--trials", 1, "--carry",
                                 "executed"], capsys), "carry")


# --- §5.8: localize -------------------------------------------------------------------------

def test_localize_command_prints_a_summary_and_refuses_to_overwrite(tmp_path, capsys):
    argv = ["localize", "--mode", "localized", "--seed", 1, "--time-limit", 20, "--json"]
    code, out, err = call(argv, capsys)
    assert code == 0 and err == ""
    doc = json.loads(out)
    assert doc["mode"] == "localized" and doc["seed"] == 1
    assert doc["fixes"] == len(doc["fixes_at"]) >= 1      # 20 s covers more than 2 m
    assert {"reached", "collisions", "final_error_mm", "goal_miss_mm"} <= set(doc)
    assert call(argv, capsys)[1] == out                         # same seed, same numbers
    plot = tmp_path / "loc.png"
    plot.write_text("keep me")
    code, out, err = call(["localize", "--mode", "ideal", "--plot", plot, "--time-limit", 1],
                          capsys)
    assert_one_error_line(code, out, err, "exists")
    assert plot.read_text() == "keep me"


@pytest.mark.parametrize("argv,pattern", [
    (["localize", "--mode", "teleport"], "mode"),
    (["localize", "--mode", "ideal", "--seed", -1], "seed"),
    (["localize", "--mode", "ideal", "--time-limit", 0], "time-limit"),
])
def test_localize_bad_arguments(argv, pattern, capsys):
    assert_one_error_line(*call(argv, capsys), pattern)


def test_bench_reports_the_episode_against_its_physics_alone(monkeypatch, capsys):
    # timings: only their kind and their consistency are checked (FDES_QUICK: a 20 s episode)
    import json

    from fdes_theory.cli import main

    monkeypatch.setenv("FDES_QUICK", "1")
    assert main(["bench", "--json", "--quick"]) == 0
    doc = json.loads(capsys.readouterr().out)
    episode, physics = doc["episode_us_per_cycle"], doc["physics_us_per_cycle"]
    assert episode > physics > 0 and doc["sonar_us_per_cycle"] > 0
    # (the ratio is of the unrounded figures)
    assert abs(doc["episode_to_physics_ratio"] / (episode / physics) - 1) < 0.01
