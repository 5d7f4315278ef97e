"""The replay legend's account of the load colours: which joints have which limits, and which
joints are drawn grey for want of a tolerance (on the main job)."""

from __future__ import annotations

import re

from pinneck.analysis.injury.tolerances import parse_tolerances
from pinneck.apps.viz.controls import joint_label, load_key
from pinneck.apps.viz.loads import run_loads
from pinneck.apps.viz.results import load_run

DRAWN = ["0:c1_head", "0:c2_c1", "0:c3_c2", "0:c7_c6", "0:torso_c7", "0:head"]


def test_joint_labels_name_the_levels():
    assert joint_label("c1_head") == "C0-C1"
    assert joint_label("c7_c6") == "C6-C7"
    assert joint_label("torso_c7") == "C7-T1"


def test_bundled_table_colours_every_drawn_joint(main_job):
    loads = run_loads(load_run(main_job.folder))
    shown, folded = load_key(loads, DRAWN)
    assert not any("no tolerance" in line for line in shown)
    # the largest load ratio of the main job (0.40 with run 22's set, 0.39 with run 21's) and where
    assert re.match(r"<p>peak 0\.\d+: condyles C0-C1", shown[0]), shown[0]
    assert "limits of force_z, force_x, moment_y at C0-C1" in folded
    assert "limits of force_z at C1-C2, C2-C3, C3-C4, C4-C5, C5-C6, C6-C7, C7-T1" in folded
    assert "pinneck/data/tolerances/default.toml" in folded


def test_joints_without_a_tolerance_are_named_grey(main_job):
    table = parse_tolerances({"c1_head": {"moment_y": {"flexion": 190.0, "source": "test"}}},
                             source="mine.toml")
    loads = run_loads(load_run(main_job.folder), table)
    assert set(loads.ratios) == {"c1_head"}
    shown, folded = load_key(loads, DRAWN)
    assert "<p>grey, no tolerance: C1-C2, C2-C3, C6-C7, C7-T1</p>" in shown
    assert "limits of moment_y at C0-C1" in folded and "mine.toml" in folded
