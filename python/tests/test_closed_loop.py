"""Scenes, traces, slices and frames from Python: the same numbers and pixels as the command."""
import csv
import json
import os
import subprocess
import sys
import threading

import numpy as np
import pytest

import egompc
from conftest import SOURCE, egompc_cli


def test_a_scene_run_from_python_is_the_trace_egompc_run_writes(scenes, tmp_path):
    scene = egompc.load_scene(os.path.join(scenes, "fig2_500ms.json"))
    t = egompc.run(scene)
    r = egompc_cli("run", os.path.join(scenes, "fig2_500ms.json"), "--out", str(tmp_path))
    assert r.returncode == 0, r.stderr
    t.save(str(tmp_path / "again.jsonl"))
    assert (tmp_path / "trace.jsonl").read_bytes() == (tmp_path / "again.jsonl").read_bytes()
    assert json.loads(t.to_json())["summary"] == t.summary  # the whole trace as one JSON document
    assert t.summary["status"] == "goal_reached"
    assert t.path.shape[1] == 3 and t.states.shape == (len(t.steps), 3)
    assert t.problem["controls"][0]["name"] == "omega"


def test_scene_from_dict_solver_override_and_errors(scenes):
    import json
    d = json.load(open(os.path.join(scenes, "fig2_500ms.json")))
    d["stop"] = {"max_steps": 3}
    t = egompc.run(egompc.scene_from_dict(d), seed=2, solver={"type": "ego", "mode": "ml"})
    assert len(t.steps) == 3 and t.scene["seed"] == 2 and t.scene["solver"]["mode"] == "ml"
    d["horizon"]["delat"] = 0.5
    with pytest.raises(egompc.InputError, match="horizon.delat.*delta"):
        egompc.scene_from_dict(d)


def test_slices_are_the_numbers_export_grids_writes(scenes, tmp_path):
    r = egompc_cli("run", os.path.join(scenes, "fig8.json"), "--out", str(tmp_path))
    assert r.returncode == 0, r.stderr
    trace_file = str(tmp_path / "trace.jsonl")
    r = egompc_cli("render", trace_file, "--step", "4", "--resolution", "16", "--export-grids", "--out",
                   str(tmp_path / "render"))
    assert r.returncode == 0, r.stderr
    csvs = sorted(p for p in os.listdir(tmp_path / "render") if p.endswith(".csv"))
    assert csvs, os.listdir(tmp_path / "render")
    rows = list(csv.DictReader(open(tmp_path / "render" / csvs[0])))
    t = egompc.load_trace(trace_file)
    g = t.slice(4, resolution=16, truth=False)  # the dashboard layout exports no true cost
    assert len(rows) == 16 * 16
    for k, row in enumerate(rows):
        i, j = divmod(k, 16)
        assert float(row["u0"]) == g["xs"][j] and float(row["u1"]) == g["ys"][i]
        for key in ("mean", "sd", "ei"):
            assert float(row[key]) == g[key][i, j], (key, i, j)
        assert row["truth"] == "" and g["truth"].size == 0
    # The model of any iteration, rebuilt from the trace, interpolates its design.
    m = t.model_at(4, 3)
    mean, sd = m.predict(m.X)
    assert np.allclose(mean, m.y, rtol=1e-6, atol=1e-6)


def test_a_zoomed_slice_and_frame_are_the_ones_render_zoom_writes(scenes, tmp_path):
    import matplotlib.image
    d = json.load(open(os.path.join(scenes, "fig8.json")))
    d["solver"] = {"type": "ego", "mode": "ml", "warm_start": True, "ego": {"warm_design_region": 0.25}}
    d["stop"] = {"max_steps": 2}
    t = egompc.run(egompc.scene_from_dict(d))
    t.save(str(tmp_path / "t.jsonl"))
    r = egompc_cli("render", str(tmp_path / "t.jsonl"), "--step", "1", "--resolution", "12", "--zoom",
                   "--export-grids", "--size", "640x400", "--out", str(tmp_path / "z"))
    assert r.returncode == 0, r.stderr
    g, whole = t.slice(1, resolution=12, zoom=True), t.slice(1, resolution=12)
    assert g["zoomed"] and not whole["zoomed"]
    assert whole["xs"][0] == -1 and whole["xs"][-1] == 1
    assert -1 <= g["xs"][0] < g["xs"][-1] <= 1 and g["xs"][-1] - g["xs"][0] < 1.5
    pts = g["points"]
    assert (pts[:, 0] >= g["xs"][0]).all() and (pts[:, 0] <= g["xs"][-1]).all()
    csvs = sorted(p for p in os.listdir(tmp_path / "z") if p.endswith(".csv"))
    rows = list(csv.DictReader(open(tmp_path / "z" / csvs[0])))
    for k, row in enumerate(rows):
        i, j = divmod(k, 12)
        assert float(row["u0"]) == g["xs"][j] and float(row["u1"]) == g["ys"][i]
        assert float(row["mean"]) == g["mean"][i, j]
    png = matplotlib.image.imread(str(tmp_path / "z" / "frame_00000.png"))
    rgb = t.render(step=1, width=640, height=400, resolution=12, zoom=True)
    assert np.array_equal((png[:, :, :3] * 255).round().astype(np.uint8), rgb)
    assert not np.array_equal(rgb, t.render(step=1, width=640, height=400, resolution=12))


def test_a_frame_is_the_png_egompc_render_writes(scenes, tmp_path):
    import matplotlib.image
    t = egompc.run(egompc.scene_from_dict({**__import__("json").load(open(os.path.join(scenes, "fig8.json"))),
                                           "stop": {"max_steps": 4}}))
    t.save(str(tmp_path / "t.json"))
    rgb = t.render(step=2, width=640, height=400)
    assert rgb.shape == (400, 640, 3) and rgb.dtype == np.uint8
    r = egompc_cli("render", str(tmp_path / "t.json"), "--step", "2", "--size", "640x400", "--out", str(tmp_path / "f"))
    assert r.returncode == 0, r.stderr
    png = matplotlib.image.imread(str(tmp_path / "f" / "frame_00000.png"))
    assert np.array_equal((png[:, :, :3] * 255).round().astype(np.uint8), rgb)
    t.render_png(str(tmp_path / "mine.png"), step=2, width=640, height=400)
    assert b"tEXtSoftware" in (tmp_path / "mine.png").read_bytes()


def test_the_gil_is_released_during_a_built_in_closed_loop(scenes):
    scene = egompc.load_scene(os.path.join(scenes, "table1_7x500.json"))
    done, ticks = threading.Event(), [0]
    def work():
        egompc.run(scene, solver={"type": "ego", "mode": "paper"})
        done.set()
    th = threading.Thread(target=work)
    th.start()
    while not done.is_set():
        ticks[0] += 1
        done.wait(0.001)
    th.join()
    assert ticks[0] > 20, "the main thread ran while the loop ran in C++"


def test_the_baselines_run_from_python_on_egos_budget(scenes):
    scene = egompc.load_scene(os.path.join(scenes, "zone_wall_gap.json"))
    for solver in ("mppi", "cem", "gradient", "subplex"):
        t = egompc.run(scene, solver={"type": solver, "warm_start": True})
        assert t.scene["solver"]["type"] == solver
        budget = 10 * 3 + 10
        assert t.summary["evaluations"] <= budget * len(t.steps)
        assert t.summary["status"] in ("goal_reached", "zone_entered")
    with pytest.raises(egompc.InputError, match="solver.mppi.temperature"):
        egompc.run(scene, solver={"type": "mppi", "mppi": {"temperature": -1}})
