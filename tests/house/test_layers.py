"""Data flows one way (issue 20): the package's import graph has no circle, and every
import points down the stages -- function-level imports and ``TYPE_CHECKING`` blocks
counted, since a circle closed inside a function is a circle all the same.

The house (errors, units, io, validation, budget, defaults, resources, compiled, parallel, records, lazy,
rigid/) imports only the house. The vehicle half imports the house and its own earlier
stages: description (model, files, parameters, presets, geometry) <- track/ <- the
assembled system (assemble, outputs, lagrange) <- safety/ <- analysis/ <- search/ <-
job, export/. The carrier half imports the house and itself. Vehicle and carrier never
import each other; only cli/ imports report/; nothing imports cli/.
"""

import ast
from pathlib import Path

import asymdyn

PACKAGE = Path(asymdyn.__file__).parent

HOUSE = {
    "errors",
    "units",
    "io",
    "validation",
    "budget",
    "defaults",
    "resources",
    "compiled",
    "parallel",
    "records",
    "lazy",
    "rigid",
}
VEHICLE_STAGES = [
    {"model", "files", "parameters", "presets", "geometry"},
    {"track"},
    {"assemble", "outputs", "lagrange"},
    {"safety"},
    {"analysis"},
    {"search"},
    {"job", "export"},
]


def module_name(path: Path) -> str:
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def is_module(name: str) -> bool:
    base = PACKAGE.parent / name.replace(".", "/")
    return base.with_suffix(".py").exists() or (base / "__init__.py").exists()


def imports_of(path: Path) -> set[str]:
    """Every asymdyn module a file imports, at any depth of its code."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names if a.name.startswith("asymdyn")}
        elif isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("asymdyn"):
            for a in node.names:
                sub = f"{node.module}.{a.name}"
                found.add(sub if is_module(sub) else node.module)
    return found


def graph() -> dict[str, set[str]]:
    g = {module_name(p): imports_of(p) for p in sorted(PACKAGE.rglob("*.py"))}
    for name, deps in g.items():
        deps.discard(name)
    return g


def layer(name: str) -> tuple[str, int]:
    """(half, stage) of a module: ("house", 0), ("vehicle", 1..8), ("carrier", 1..2), ..."""
    parts = name.split(".")[1:]
    if not parts:
        return ("top", 0)
    head = parts[0]
    if head in HOUSE:
        return ("house", 0)
    if head == "vehicle":
        if len(parts) == 1:
            return ("vehicle", len(VEHICLE_STAGES) + 1)  # the API re-exports every stage
        return ("vehicle", next(i + 1 for i, s in enumerate(VEHICLE_STAGES) if parts[1] in s))
    if head == "carrier":
        return ("carrier", 2 if len(parts) == 1 else 1)
    return (head, 0)  # report, cli


def allowed(importer: str, imported: str) -> bool:
    (h1, s1), (h2, s2) = layer(importer), layer(imported)
    if h2 == "cli":
        return h1 == "cli"
    if h2 == "report":
        return h1 in {"cli", "report"}
    if h1 == "house":
        return h2 == "house"
    if h1 in {"vehicle", "carrier"}:
        return h2 == "house" or (h2 == h1 and s2 <= s1)
    return h1 in {"top", "report", "cli"}


def cycles(g: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components with more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in g.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(g):
        if v not in index:
            visit(v)
    return out


def test_no_import_circle():
    assert cycles(graph()) == []


def test_every_import_points_down_the_stages():
    wrong = sorted(f"{a} -> {b}" for a, deps in graph().items() for b in deps if not allowed(a, b))
    assert wrong == []


def test_the_checks_find_a_circle_and_an_upward_import():
    g = {"asymdyn.vehicle.safety.criteria": {"asymdyn.vehicle.analysis.twist"}}
    g["asymdyn.vehicle.analysis.twist"] = {"asymdyn.vehicle.safety.criteria"}
    assert cycles(g) == [sorted(g)]
    assert not allowed("asymdyn.vehicle.safety.criteria", "asymdyn.vehicle.analysis.twist")
    assert not allowed("asymdyn.vehicle.job", "asymdyn.report.page")
    assert not allowed("asymdyn.carrier.job", "asymdyn.vehicle.model")
    assert not allowed("asymdyn.report.page", "asymdyn.cli")
    assert allowed("asymdyn.cli.vehicle", "asymdyn.report.page")
    assert allowed("asymdyn.vehicle.search.asymmetry", "asymdyn.vehicle.analysis.batch")


def test_a_function_level_import_counts(tmp_path):
    f = tmp_path / "m.py"
    f.write_text("def f():\n    from asymdyn.vehicle.analysis import twist\n    import asymdyn.parallel\n")
    assert imports_of(f) == {"asymdyn.vehicle.analysis.twist", "asymdyn.parallel"}


def test_the_command_line_stays_thin():
    """No file of cli/ over 600 lines (issue 20): library logic lives in the library."""
    long = {p.name: n for p in (PACKAGE / "cli").glob("*.py") if (n := len(p.read_text().splitlines())) > 600}
    assert long == {}
