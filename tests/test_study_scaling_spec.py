"""Scaling specs: parsing, one-line errors naming file/line/key, and the commands."""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from uniplan.cli.main import app
from uniplan.errors import SpecError
from uniplan.study.scaling_spec import load_scaling_spec, parse_scaling_spec, spec_kind

GOOD = """kind = "scaling"
name = "tiny"
sources = ["pi"]
trials = 3
cover = true

[[families]]
family = "box2"
sizes = [3, 4, 5]
"""


def test_parse_good_spec_and_kind(tmp_path):
    spec = parse_scaling_spec(GOOD)
    assert spec.name == "tiny" and spec.families[0].sizes == (3, 4, 5)
    assert spec.families[0].trials == 3 and spec.cover and spec.sources == ("pi",)
    path = tmp_path / "s.toml"
    path.write_text(GOOD)
    assert spec_kind(path) == "scaling" and load_scaling_spec(path) == spec
    other = tmp_path / "o.toml"
    other.write_text('name = "x"\n')
    assert spec_kind(other) == "trials"
    js = tmp_path / "s.json"
    js.write_text(
        json.dumps(
            {
                "kind": "scaling",
                "name": "j",
                "sources": ["e"],
                "families": [{"family": "maze", "sizes": [2, 3, 4]}],
            }
        )
    )
    assert load_scaling_spec(js).families[0].family == "maze"


@pytest.mark.parametrize(
    ("change", "pattern"),
    [
        (("trials = 3", "trails = 3"), r"line 4: key 'trails': unknown key"),
        (('family = "box2"', 'family = "torus"'), r"line 8: key 'families\[0\].family'"),
        (("sizes = [3, 4, 5]", "sizes = [3, 3, 4]"), r"line 9: .*at least 3 distinct"),
        (("sizes = [3, 4, 5]", 'sizes = [3, "4", 5]'), r"line 9: key 'families\[0\].sizes'"),
        (("cover = true", "cover = 1"), r"line 5: key 'cover': expected a boolean"),
        (('sources = ["pi"]', 'sources = ["nope"]'), r"line 3: key 'sources'"),
    ],
)
def test_bad_keys_are_one_line_errors(change, pattern):
    with pytest.raises(SpecError, match=pattern) as info:
        parse_scaling_spec(GOOD.replace(*change), origin="s.toml")
    assert "\n" not in str(info.value) and str(info.value).startswith("s.toml, line")


def test_cli_spec_runs_and_study_run_dispatches(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text(GOOD)
    out = tmp_path / "out"
    res = CliRunner().invoke(app, ["scaling", "--spec", str(path), "--out", str(out), "--json"])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    fam = data["results"][0]
    assert fam["n_states"] == [9, 16, 25] and set(fam["cover_mean"]) == {"pi"}
    assert all(b["matthews_lower"] <= b["matthews_upper"] for b in fam["cover_bounds"])
    assert (out / "scaling_box2.png").read_bytes()[:4] == b"\x89PNG"
    assert "cover: pi" in (out / "tiny.md").read_text()
    res2 = CliRunner().invoke(app, ["study", "run", str(path), "--out", str(tmp_path / "o2"),
                                    "--json", "--no-progress"])  # fmt: skip
    assert res2.exit_code == 0, res2.output
    assert json.loads(res2.stdout)["results"][0]["cover_mean"] == fam["cover_mean"]
    res3 = CliRunner().invoke(app, ["study", "validate", str(path), "--json"])
    assert res3.exit_code == 0 and json.loads(res3.stdout)["kind"] == "scaling"


def test_cli_bad_spec_exit_2(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text(GOOD.replace("trials = 3", "trials = 0"))
    res = CliRunner().invoke(app, ["study", "run", str(path)])
    assert res.exit_code == 2 and "key 'trials'" in res.stderr and "Traceback" not in res.output
    res = CliRunner().invoke(app, ["study", "run", str(path.with_name("s.toml")), "--db", "x"])
    assert res.exit_code == 2


def test_study_run_out_only_for_scaling_specs(tmp_path):
    path = tmp_path / "t.toml"
    path.write_text('name = "t"\nsources = ["pi"]\n[[worlds]]\nspec = "grid:3x3"\n')
    res = CliRunner().invoke(app, ["study", "run", str(path), "--out", str(tmp_path / "o")])
    assert res.exit_code == 2 and "--out" in res.stderr
