"""The README says what the code has: every profile shape of the registry, every module
in the Layout section, and no module that is gone."""

import re
from pathlib import Path

import asymdyn
from asymdyn.vehicle.track.profiles import SHAPES

ROOT = Path(__file__).parents[2]
README = (ROOT / "README.md").read_text(encoding="utf-8")


def test_readme_lists_every_profile_shape():
    missing = [name for name in SHAPES if f"`{name}`" not in README]
    assert missing == []


def test_layout_names_every_module_and_only_existing_ones():
    layout = README[README.index("## Layout") :]
    named = set(re.findall(r"^(asymdyn/\S+)", layout, flags=re.M))
    package = Path(asymdyn.__file__).parent
    modules = {
        f"asymdyn/{p.relative_to(package).as_posix()}"
        for p in package.rglob("*.py")
        if p.name != "__init__.py" and p.parent == package or p.parent.parent == package and p.name != "__init__.py"
    }
    folders = {n for n in named if n.endswith("/")}
    covered = {m for m in modules if m in named or any(m.startswith(f) for f in folders)}
    assert sorted(modules - covered) == []
    assert sorted(n for n in named if not (ROOT / n).exists()) == []
