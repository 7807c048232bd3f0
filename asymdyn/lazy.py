"""Public names of a package loaded on first use (PEP 562): importing one module of a
package, or the command line's parser, does not import every module the package names.
A package lists ``name -> defining module`` and takes its ``__getattr__`` and
``__dir__`` from :func:`exports`.
"""

from __future__ import annotations

import importlib
import sys
from collections.abc import Callable, Mapping
from typing import Any


def exports(package: str, sources: Mapping[str, str]) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """A package's ``__getattr__`` and ``__dir__`` for names defined in other modules.

    A name whose source is the package's own submodule of that name (``carrier`` ->
    ``asymdyn.carrier``) is that module. A name, once loaded, is kept in the package's
    namespace, so the lookup runs once.

    Parameters
    ----------
    package : str
        The package's ``__name__``.
    sources : mapping of str to str
        Public name -> the module that defines it.

    Returns
    -------
    getattr, dir : callables
        To assign to the package's ``__getattr__`` and ``__dir__``.

    Examples
    --------
    >>> getattr_, dir_ = exports("asymdyn", {"InputError": "asymdyn.errors"})
    >>> getattr_("InputError").__name__, "InputError" in dir_()
    ('InputError', True)
    """

    def __getattr__(name: str) -> Any:
        if name not in sources:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        source = sources[name]
        module = importlib.import_module(source)
        value = module if source == f"{package}.{name}" else getattr(module, name)
        setattr(sys.modules[package], name, value)
        return value

    def __dir__() -> list[str]:
        return sorted(set(vars(sys.modules[package])) | set(sources))

    return __getattr__, __dir__
