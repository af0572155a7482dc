"""The layering of docs/architecture.md, checked on the code (so the picture stays true)."""

from __future__ import annotations

import ast
import itertools
import pathlib
import re

import pytest

SRC = pathlib.Path(__file__).resolve().parents[1] / "src" / "uniplan"

# The rows of the layer picture in docs/architecture.md, bottom first.
LAYERS = (
    ("errors", "limits", "checks", "_repr"),
    ("digits",),
    ("worlds", "plans"),
    ("problem", "loading"),
    ("engine",),
    ("continuous",),
    ("analysis",),
    ("figures",),
    ("study", "bridges"),
    ("cli",),
)
# (row, place in the row): a package may import those below it and those left of it in its row
RANK = {name: (i, j) for i, row in enumerate(LAYERS) for j, name in enumerate(row)}
TOP = {"__init__", "__main__"}


def _package(path: pathlib.Path) -> str:
    parts = path.relative_to(SRC).with_suffix("").parts
    return parts[0]


def _targets(nodes):
    """``(line, "uniplan.X...")`` of every import statement among ``nodes``."""
    for node in nodes:
        names = []
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names = [node.module]
        elif isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        for name in names:
            if name.startswith("uniplan."):
                yield node.lineno, name


def _module_level_targets(path: pathlib.Path):
    return _targets(ast.parse(path.read_text(encoding="utf-8")).body)


def _all_targets(path: pathlib.Path):
    """Every ``uniplan.X`` an import statement of the module names (function-local too)."""
    return _targets(ast.walk(ast.parse(path.read_text(encoding="utf-8"))))


def _sources():
    return sorted(p for p in SRC.rglob("*.py"))


def test_every_package_has_a_layer():
    packages = {_package(p) for p in _sources()} - TOP
    assert packages <= set(RANK), f"add {sorted(packages - set(RANK))} to the layer picture"


@pytest.mark.parametrize("path", _sources(), ids=lambda p: str(p.relative_to(SRC)))
def test_module_level_imports_go_down(path):
    own = _package(path)
    if own in TOP:
        return
    for line, name in _module_level_targets(path):
        target = name.split(".")[1]
        if target == own:
            continue
        assert RANK[target] < RANK[own], (
            f"{path.relative_to(SRC)}:{line} imports {name} at module level, but "
            f"{target} is not below {own} in docs/architecture.md"
        )


def test_no_cross_package_private_imports():
    pattern = re.compile(r"^\s*(?:from|import)\s+uniplan\.(\w+)\.(_\w+)", re.M)
    offenders = []
    for path in _sources():
        own = _package(path)
        for match in pattern.finditer(path.read_text(encoding="utf-8")):
            if match.group(1) != own:
                where = path.relative_to(SRC)
                offenders.append(f"{where}: uniplan.{match.group(1)}.{match.group(2)}")
    assert not offenders, offenders


def test_consumers_never_test_the_world_kind():
    kind_tests = re.compile(
        r"is_planar|DISCRETE_KINDS|isinstance\([^)]*(ContinuousWorld|ContinuousProblem|GridWorld)"
        r"|(world|problem)[\w.]*\.family|(world|problem), \"family\""
    )
    names = ("cli/run_cmd.py", "cli/world_cmd.py", "study/tasks.py", "study/reproduce.py",
             "study/execute.py", "study/ompl_section.py", "study/_spec_check.py",
             "study/spec.py")  # fmt: skip
    consumers = [SRC / name for name in names]
    for path in consumers:
        text = path.read_text(encoding="utf-8")
        assert not kind_tests.search(text), f"{path.relative_to(SRC)} tests the world kind"


def test_the_picture_lists_the_same_layers():
    doc = (SRC.parents[1] / "docs" / "architecture.md").read_text(encoding="utf-8")
    block = doc.split("## Layers", 1)[1].split("```text", 1)[1].split("```", 1)[0]
    drawn = []
    for line in block.strip().splitlines():
        names = []
        for word in line.split():
            if word not in RANK:
                break
            names.append(word)
        drawn.append(tuple(names))
    drawn = drawn[::-1]
    assert tuple(drawn) == LAYERS


def test_one_progress_bar_module():
    """The library reports progress through callbacks; only cli/_progress.py draws bars."""
    drawing = re.compile(r"rich\.progress|\bProgress\(|\btqdm\b")
    home = SRC / "cli" / "_progress.py"
    offenders = [
        str(path.relative_to(SRC))
        for path in _sources()
        if path != home and drawing.search(path.read_text(encoding="utf-8"))
    ]
    assert not offenders, f"progress bars drawn outside cli/_progress.py: {offenders}"


def _package_graph() -> dict[str, dict[str, str]]:
    """Package -> imported package -> the first place (``path:line``) that imports it."""
    graph: dict[str, dict[str, str]] = {}
    for path in _sources():
        own = _package(path)
        for line, name in _all_targets(path):
            target = name.split(".")[1]
            if target != own:
                graph.setdefault(own, {}).setdefault(target, f"{path.relative_to(SRC)}:{line}")
    return graph


def test_no_import_cycle_between_packages():
    """No package imports (at module level or inside a function) a package that imports it
    back, directly or through others: upward references go through "module:name" tables
    (registries, loaders, routers), so e.g. worlds and problem no longer import each other."""
    graph = _package_graph()
    state: dict[str, int] = {}  # 1: on the current path, 2: done

    def visit(node: str, path: list[str]) -> None:
        state[node] = 1
        for target in sorted(graph.get(node, {})):
            if state.get(target) == 1:
                cycle = [*path[path.index(target) :], target]
                hops = [f"{a} -> {b} ({graph[a][b]})" for a, b in itertools.pairwise(cycle)]
                raise AssertionError("import cycle between packages: " + "; ".join(hops))
            if state.get(target) is None:
                visit(target, [*path, target])
        state[node] = 2

    for package in sorted(graph):
        if state.get(package) is None:
            visit(package, [package])


# ------------------------------------------------------------------ docs/architecture.md
DOC = SRC.parents[1] / "docs" / "architecture.md"


def _doc_section(title: str) -> str:
    text = DOC.read_text(encoding="utf-8")
    return text.split(f"## {title}", 1)[1].split("\n## ", 1)[0]


def _resolve(dotted: str):
    """The module or attribute ``uniplan.a.b.c`` names (ImportError/AttributeError if none)."""
    import importlib

    parts = dotted.split(".")
    for cut in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:cut]))
        except ImportError:
            continue
        for name in parts[cut:]:
            obj = getattr(obj, name)
        return obj
    raise ImportError(dotted)


GONE = {"uniplan.planar", "uniplan.spatial"}
"""The engines folded into uniplan.continuous (issue 21): the page says so."""


def test_every_name_and_path_the_architecture_page_gives_exists():
    text = DOC.read_text(encoding="utf-8")
    names = set(re.findall(r"`(uniplan(?:\.\w+)+)", text)) - GONE - {"uniplan.X._y"}
    missing = []
    for name in sorted(names):
        try:
            _resolve(name)
        except (ImportError, AttributeError):
            missing.append(name)
    paths = set(re.findall(r"`(uniplan/[\w/]+\.py)`", text))
    missing += [p for p in sorted(paths) if not (SRC.parent / p).is_file()]
    assert not missing, f"docs/architecture.md names what does not exist: {missing}"


RECIPE_TABLES = {  # the tables a contributor must touch, each named by a recipe
    "How to add a world kind": {
        ("uniplan/loading.py", "SPEC_KINDS"),
        ("uniplan/loading.py", "FILE_SUFFIXES"),
        ("uniplan/loading.py", "DOCUMENT_KINDS"),
        ("uniplan/worlds/spec.py", "DISCRETE_KINDS"),
        ("uniplan/figures/dispatch.py", "WORLD_FIGURES"),
        ("uniplan/figures/dispatch.py", "RUN_FIGURES"),
    },
    "How to add a plan kind": {
        ("uniplan/plans/registry.py", "PLAN_CLASSES"),
        ("uniplan/engine/discrete.py", "EXECUTORS"),
        ("uniplan/continuous/runner.py", "PLAN_KINDS"),
        ("uniplan/continuous/run.py", "WALKS"),
    },
}


@pytest.mark.parametrize("section", sorted(RECIPE_TABLES))
def test_the_recipes_name_every_table_and_each_exists(section):
    text = _doc_section(section)
    named = {
        (path, table) for table, path in re.findall(r"`(\w+)`\s+in\s+`(uniplan/[\w/]+\.py)`", text)
    }
    assert RECIPE_TABLES[section] <= named, f"{section} omits {RECIPE_TABLES[section] - named}"
    for path, table in sorted(named):
        module = "uniplan." + path.removeprefix("uniplan/").removesuffix(".py").replace("/", ".")
        value = getattr(_resolve(module), table)
        assert isinstance(value, dict | tuple) and value, f"{module}.{table} is no table"


def test_the_runner_list_is_every_runner_and_each_keeps_the_protocol():
    text = _doc_section("One interface for every kind of world")
    listed = set(re.findall(r"^\| `(uniplan\.[\w.]+)` \|", text, re.M))
    named = set()
    for path in _sources():
        named |= set(re.findall(r'^\s+runner = "(uniplan\.[\w.]+)"', path.read_text(), re.M))
    assert listed == named, f"runner list {sorted(listed)} != problem runners {sorted(named)}"
    for name in sorted(named):
        runner = _resolve(name)
        for attribute in ("PLAN_KINDS", "DEFAULT_PLAN", "COALESCE", "run", "trials"):
            assert hasattr(runner, attribute), f"{name} has no {attribute}"
        row = next(line for line in text.splitlines() if line.startswith(f"| `{name}` |"))
        for kind in runner.PLAN_KINDS:
            assert f"`{kind}`" in row, f"the runner list omits {kind} of {name}"


def test_the_cli_table_lists_every_command_module():
    from uniplan.cli.main import _COMMAND_MODULES

    listed = set(
        re.findall(r"^\| `(\w+_cmd)` \|", _doc_section("Errors and the CLI boundary"), re.M)
    )
    assert listed == set(_COMMAND_MODULES)


def test_no_module_names_the_removed_engines():
    """uniplan.planar and uniplan.spatial were folded into uniplan.continuous (issue 21)."""
    # (a checkout that predates the fold may keep their __pycache__ folders: no sources)
    assert not [*(SRC / "planar").glob("*.py"), *(SRC / "spatial").glob("*.py")]
    pattern = re.compile(r"uniplan[./](planar|spatial)\b")
    tests = SRC.parents[1] / "tests"
    offenders = [
        str(path)
        for path in [*_sources(), *tests.glob("*.py")]
        if path.name != "test_architecture.py" and pattern.search(path.read_text(encoding="utf-8"))
    ]
    assert not offenders, offenders
