"""Every public function and class documents itself, numpydoc style (issue "One house").

In the manner of python-control's docstring test: a public function (module level,
or a public method of a public class) has a docstring; a function that takes
arguments has a Parameters section naming each of them; one that returns something
has a Returns (or Yields) section; a public class has a docstring. Private names
(``_x``) and dunder methods are exempt; so are the click commands (their docstrings
are the ``--help`` text) and pydantic's generated members.
"""

import importlib
import inspect
import pkgutil
import typing

import click
import pytest
from numpydoc.docscrape import FunctionDoc

import asymdyn

SKIP_PARAMS = {"self", "cls"}


def public_modules():
    for info in pkgutil.walk_packages(asymdyn.__path__, "asymdyn."):
        if not info.name.rsplit(".", 1)[-1].startswith("_") or info.ispkg:
            yield importlib.import_module(info.name)


def public_objects():
    for mod in public_modules():
        for name, obj in vars(mod).items():
            if name.startswith("_") or getattr(obj, "__module__", None) != mod.__name__:
                continue
            if isinstance(obj, click.Command):
                continue
            if inspect.isclass(obj):
                yield f"{mod.__name__}.{name}", obj
                for mname, member in vars(obj).items():
                    if mname.startswith("_") or mname.startswith("model_"):
                        continue
                    func = member.fget if isinstance(member, property) else getattr(member, "__func__", member)
                    inherited = any(
                        mname in vars(base) and inspect.getdoc(getattr(base, mname)) for base in obj.__mro__[1:]
                    )
                    if inspect.isfunction(func) and not inherited:  # an override keeps its base's contract
                        yield f"{mod.__name__}.{name}:{mname}", member
            elif inspect.isfunction(obj):
                yield f"{mod.__name__}.{name}", obj


def problems(qualname, obj) -> list[str]:
    if inspect.isclass(obj):  # its own docstring, not one inherited from a base
        return [] if (vars(obj).get("__doc__") or "").strip() else [f"{qualname}: no docstring"]
    is_property = isinstance(obj, property)
    func = obj.fget if is_property else getattr(obj, "__func__", obj)
    doc = inspect.getdoc(func)
    if not doc:
        return [f"{qualname}: no docstring"]
    if is_property or doc.count("\n") == 0 and ":" in qualname:
        return []  # a property, or a one-line method doc: its summary says what it gives
    parsed = FunctionDoc(func, config={})
    out = []
    sig = inspect.signature(func)
    names = [
        p
        for p in sig.parameters
        if p not in SKIP_PARAMS
        and sig.parameters[p].kind not in (inspect.Parameter.VAR_POSITIONAL, inspect.Parameter.VAR_KEYWORD)
    ]
    documented = {n.strip() for p in parsed["Parameters"] for n in p.name.split(",")}
    missing = [n for n in names if n not in documented]
    if missing:
        out.append(f"{qualname}: Parameters does not name {missing}")
    try:
        hints = typing.get_type_hints(func) if func.__annotations__ else {}
    except NameError:  # a type named for type checkers only (TYPE_CHECKING, kept off the import path)
        raw = func.__annotations__.get("return", inspect.Signature.empty)
        hints = {"return": None if raw == "None" else raw}
    returns = hints.get("return", inspect.Signature.empty)
    if returns not in (None, type(None)) and not (parsed["Returns"] or parsed["Yields"]):
        if not (returns is inspect.Signature.empty and "return" not in inspect.getsource(func).split('"""')[-1]):
            out.append(f"{qualname}: no Returns section")
    return out


def test_every_public_function_and_class_has_a_numpydoc_docstring():
    found = [msg for q, obj in public_objects() for msg in problems(q, obj)]
    assert found == [], "\n".join(found)


def test_the_checker_sees_a_missing_section():
    def bare(x, y):
        """Adds.

        Parameters
        ----------
        x : float
        """
        return x + y

    assert problems("m.bare", bare) == ["m.bare: Parameters does not name ['y']", "m.bare: no Returns section"]


@pytest.mark.parametrize("name", asymdyn.__all__)
def test_top_level_names_exist(name):
    assert hasattr(asymdyn, name)
