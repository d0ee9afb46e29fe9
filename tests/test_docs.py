"""The documentation covers the package: every module in the API pages, every tutorial in
the gallery.

The Sphinx build itself (warnings as errors) runs in scripts/test.sh; these checks are the ones the
build cannot make: a module nobody listed is simply absent from the site, not a warning.
"""

from __future__ import annotations

import ast
import importlib.util
import pkgutil
import re
from pathlib import Path

import pytest

import toolbox

ROOT = Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"
#: modules that are not documented, and why
NOT_DOCUMENTED = {
    "toolbox.__main__": "runs the console script when imported (python -m toolbox)",
}
AUTOMODULE = re.compile(r"^\.\. automodule:: +(\S+)\s*$", re.MULTILINE)


def package_modules() -> set[str]:
    """Every module and subpackage of ``toolbox``, found on disk by pkgutil (none imported)."""

    def walk(path: Path, prefix: str) -> set[str]:
        names = set()
        for info in pkgutil.iter_modules([str(path)], prefix):
            names.add(info.name)
            if info.ispkg:
                names |= walk(path / info.name.rsplit(".", 1)[-1], info.name + ".")
        return names

    found = {"toolbox"} | walk(Path(toolbox.__file__).parent, "toolbox.")
    return {m for m in found if not is_private(m)} - set(NOT_DOCUMENTED)


def is_private(name: str) -> bool:
    """An internal module (a name component starting with ``_``): not in the reference."""
    return any(part.startswith("_") for part in name.split(".")[1:])


def documented_modules() -> dict[str, Path]:
    """Module name -> API page, for every ``.. automodule::`` in docs/api/."""
    found: dict[str, Path] = {}
    for page in sorted((DOCS / "api").glob("*.rst")):
        for name in AUTOMODULE.findall(page.read_text()):
            found[name] = page
    return found


def test_every_module_is_in_the_api_reference() -> None:
    missing = sorted(package_modules() - set(documented_modules()))
    assert not missing, (
        "modules missing from the API reference (run '.venv/bin/python docs/api/update_pages.py', "
        "or add '.. automodule:: NAME' to its subpackage's page in docs/api/): "
        + ", ".join(missing)
    )


def test_no_internal_module_in_the_api_reference() -> None:
    private = sorted(m for m in documented_modules() if is_private(m))
    assert not private, f"docs/api/ documents internal modules: {private}"


def test_the_reference_starts_with_what_users_call_first() -> None:
    """learn, Skill, Demonstration, the DMPs and the robot come first, on the "Start here" page."""
    index = (DOCS / "api" / "index.rst").read_text()
    toc = re.findall(r"^   (\w+)\s*$", index.split(".. toctree::")[1], re.MULTILINE)
    assert toc[:3] == ["start", "learning", "skill"], toc
    start = (DOCS / "api" / "start.rst").read_text()
    order = [start.index(f"{name}\n") for name in (
        "toolbox.learning.learn.learn", "toolbox.skill.skill.Skill",
        "toolbox.demonstration.demonstration.Demonstration", "toolbox.dmp.discrete.DiscreteDMP",
        "toolbox.robot.model.Robot",
    )]  # fmt: skip
    assert order == sorted(order)


def test_api_reference_lists_no_stale_module() -> None:
    stale = sorted(set(documented_modules()) - package_modules())
    assert not stale, f"docs/api/ documents modules that do not exist: {stale}"


def test_every_api_page_is_in_the_toctree() -> None:
    index = (DOCS / "api" / "index.rst").read_text()
    pages = {p.stem for p in (DOCS / "api").glob("*.rst")} - {"index"}
    listed = set(re.findall(r"^   (\w+)\s*$", index, re.MULTILINE))
    assert pages <= listed, (
        f"API pages not in docs/api/index.rst's toctree: {sorted(pages - listed)}"
    )


def _gallery_conf() -> dict:
    """``sphinx_gallery_conf`` of docs/conf.py, read without running the file."""
    tree = ast.parse((DOCS / "conf.py").read_text())
    for node in tree.body:
        if isinstance(node, ast.Assign) and any(
            isinstance(t, ast.Name) and t.id == "sphinx_gallery_conf" for t in node.targets
        ):
            return ast.literal_eval(node.value)
    raise AssertionError("docs/conf.py sets no sphinx_gallery_conf")


def test_every_tutorial_script_is_an_executed_gallery_page() -> None:
    """sphinx-gallery runs every script of docs/tutorials/ and gives each a page with a title."""
    conf = _gallery_conf()
    assert conf["examples_dirs"] == "tutorials" and conf["gallery_dirs"] == "gallery"
    assert conf["abort_on_example_error"] is True
    tutorials = DOCS / "tutorials"
    assert (tutorials / "GALLERY_HEADER.rst").is_file()
    problems = []
    for script in sorted(tutorials.glob("*.py")):
        if not re.match(conf["filename_pattern"], script.name):
            problems.append(f"{script.name} is not executed (filename_pattern)")
        doc = ast.get_docstring(ast.parse(script.read_text())) or ""
        lines = doc.splitlines()
        if len(lines) < 2 or not re.fullmatch(r"=+", lines[1]) or len(lines[1]) < len(lines[0]):
            problems.append(f"{script.name}: the docstring must start with a title underlined =")
    assert not problems, problems
    spec = importlib.util.spec_from_file_location("order", DOCS / "_ext" / "tutorial_order.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    assert sorted(module.ORDER) == sorted(p.name for p in tutorials.glob("*.py"))


def test_tutorial_cells_are_explained() -> None:
    """Every ``# %%`` cell but the setup starts with prose (sphinx-gallery's text block)."""
    problems = []
    for script in sorted((DOCS / "tutorials").glob("*.py")):
        lines = script.read_text().splitlines()
        for i, line in enumerate(lines):
            if line.startswith("# %%") and line.strip() != "# %% setup":
                if i + 1 >= len(lines) or not lines[i + 1].startswith("# "):
                    problems.append(f"{script.name}: {line.strip()!r} has no text")
    assert not problems, problems


def test_index_shows_the_readme_commands() -> None:
    readme = (ROOT / "README.md").read_text()
    section = readme.split("## Two commands", 1)[-1].split("\n## ", 1)[0]
    blocks = re.findall(r"```bash\n(.*?)```", section, re.S)
    commands = [line.strip() for block in blocks for line in block.splitlines() if line.strip()]
    assert len(commands) == 2, f"README.md's 'Two commands' section has {commands}"
    index = (DOCS / "index.rst").read_text()
    missing = [c for c in commands if c not in index]
    assert not missing, f"README commands missing from docs/index.rst: {missing}"


def test_benchmark_pages_have_titles() -> None:
    pages = sorted((DOCS / "benchmarks").glob("*.rst"))
    assert pages, "docs/benchmarks/ has no page: the glob toctree would match nothing"
    untitled = []
    for page in pages:
        lines = [line for line in page.read_text().splitlines() if line.strip()]
        ok = len(lines) >= 2 and re.fullmatch(r"([=\-~^\"#*+])\1+", lines[1].strip())
        if not ok or len(lines[1].strip()) < len(lines[0].strip()):
            untitled.append(page.name)
    assert not untitled, f"benchmark pages without a title (a line underlined with =): {untitled}"
    assert ":glob:" in (DOCS / "benchmarks.rst").read_text()


def _init_params(path: Path, cls: str) -> set[str]:
    """Parameter names of ``cls.__init__`` in a source file, read without importing it."""
    tree = ast.parse(path.read_text())
    for node in ast.walk(tree):
        if isinstance(node, ast.ClassDef) and node.name == cls:
            for item in node.body:
                if isinstance(item, ast.FunctionDef) and item.name == "__init__":
                    args = item.args
                    return {a.arg for a in [*args.args, *args.kwonlyargs]}
    raise AssertionError(f"no {cls}.__init__ in {path}")


def _source_dir(package: str) -> Path:
    spec = importlib.util.find_spec(package)
    if spec is None or not spec.submodule_search_locations:
        pytest.skip(f"{package} is not installed (it comes with the 'bench' extra)")
    return Path(next(iter(spec.submodule_search_locations)))


@pytest.mark.parametrize(
    ("package", "file", "cls", "params"),
    [
        ("movement_primitives", "dmp/_dmp.py", "DMP", {"alpha_y", "beta_y", "n_weights_per_dim"}),
        ("movement_primitives", "dmp/_dmp.py", "DMP", {"execution_time"}),
        ("movement_primitives", "dmp/_forcing_term.py", "ForcingTerm", {"alpha_z"}),
        ("pydmps", "dmp.py", "DMPs", {"ay", "by", "n_bfs", "y0", "goal", "w"}),
        ("pydmps", "cs.py", "CanonicalSystem", {"ax"}),
    ],
)
def test_notation_names_of_other_packages_exist(
    package: str, file: str, cls: str, params: set[str]
) -> None:
    """The notation page maps our symbols to these parameter names: they must still be there."""
    found = _init_params(_source_dir(package) / file, cls)
    assert params <= found, f"{package} {cls}.__init__ lacks {sorted(params - found)}: fix notation"
    notation = (DOCS / "notation.rst").read_text()
    missing = [p for p in params if f"``{p}``" not in notation]
    assert not missing, f"notation.rst does not mention {missing}"


def test_movement_primitives_canonical_alpha_z_is_fixed() -> None:
    """notation.rst: its canonical ``alpha_z`` is -ln(0.01), set in ``DMP``, not an argument."""
    source = (_source_dir("movement_primitives") / "dmp" / "_dmp.py").read_text()
    assert "alpha_z = canonical_system_alpha(0.01," in source
    assert "alpha_z" not in _init_params(
        _source_dir("movement_primitives") / "dmp" / "_dmp.py", "DMP"
    )
    assert r"-\ln 0.01 \approx 4.61" in (DOCS / "notation.rst").read_text()


def test_every_public_name_is_in_the_api_index() -> None:
    """The table of ``tb.<name>`` on docs/api/index.rst lists exactly the lazy exports."""
    listed = set(
        re.findall(r":(?:class|func):`tb\.(\w+) <", (DOCS / "api" / "index.rst").read_text())
    )
    exported = set(toolbox._EXPORTS)
    assert listed == exported, (
        f"run '.venv/bin/python docs/api/update_pages.py': missing {sorted(exported - listed)}, "
        f"stale {sorted(listed - exported)}"
    )
