"""The replay draws the contact surfaces of a real run (pinneck.apps.viz.contacts)."""

from __future__ import annotations

import copy
from pathlib import Path

import numpy as np
import pytest

from pinneck.io.tomlfile import read_toml
from pinneck.physics.scenario import scenario_from_dict

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def test_replay_draws_and_moves_the_head_restraint(tmp_path: Path) -> None:
    pytest.importorskip("meshcat")
    from pinneck.apps.viz.replay import write_replay_html
    from pinneck.apps.viz.static import decode_commands

    path = EXAMPLES / "rear_16kmh_head_restraint.toml"
    data = copy.deepcopy(read_toml(path, source="scenario", key="file"))
    data["integration"]["t_end"] = 0.1
    res = scenario_from_dict(data, source=str(path), base=EXAMPLES).run()
    folder = res.save(tmp_path / "run")
    page = write_replay_html(folder, folder / "replay.html", follow="none")
    commands = decode_commands(page.read_text())
    drawn = [c for c in commands if c["type"] == "set_object"
             and "contact_head_restraint" in c["path"]]
    assert len(drawn) == 1
    array = drawn[0]["object"]["geometries"][0]["data"]["attributes"]["position"]["array"]
    verts = np.frombuffer(array.data, dtype=np.float32).reshape(-1, 3)  # msgpack Float32Array
    np.testing.assert_allclose(verts.max(axis=0) - verts.min(axis=0), [0.10, 0.26, 0.20],
                               rtol=1e-3)  # the example's size
    (animation,) = [c for c in commands if c["type"] == "set_animation"]
    clips = [a for a in animation["animations"] if "contact_head_restraint" in a["path"]]
    (clip,) = clips
    tracks = {t["name"]: t for t in clip["clip"]["tracks"]}
    keys = tracks[".position"]["keys"]
    x = [k["value"][0] for k in keys]
    # the restraint rides on the sled: 10 g for 45 ms then down, 0.1 s: it travels forward
    np.testing.assert_allclose(x[-1] - x[0], res["head_restraint.surface_pos.x"][-1]
                               - res["head_restraint.surface_pos.x"][0], rtol=1e-4)
