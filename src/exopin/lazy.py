"""Lazy public names of a package: ``name -> module`` loaded on first use (PEP 562).

``import exopin`` (and a folder's ``__init__``) then costs nothing until a name is used::

    __getattr__, __dir__ = lazy.exports(__name__, {"load_model": "exopin.leg.model"}, globals())
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping
from typing import Any


def exports(package: str, public: Mapping[str, str], namespace: dict[str, Any]
            ) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """``__getattr__`` and ``__dir__`` of ``package`` serving ``public`` (name -> module).

    A name is imported from its module on first access and then kept in ``namespace``
    (the package's ``globals()``), so later accesses are plain attribute look-ups.
    """

    def __getattr__(name: str) -> Any:
        module = public.get(name)
        if module is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(module), name)
        namespace[name] = value
        return value

    def __dir__() -> list[str]:
        return sorted(set(namespace) | set(public))

    return __getattr__, __dir__
