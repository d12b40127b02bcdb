"""Every public module, class, function and method of zmpq has a docstring."""

from __future__ import annotations

import importlib
import inspect
import pkgutil
from types import ModuleType

import zmpq


def public_modules() -> list[ModuleType]:
    names = [info.name for info in pkgutil.walk_packages(zmpq.__path__, "zmpq.")]
    return [zmpq] + [importlib.import_module(name) for name in names if "__main__" not in name]


def undocumented() -> list[str]:
    missing = []
    for module in public_modules():
        if not inspect.getdoc(module):
            missing.append(module.__name__)
        for name, member in vars(module).items():
            if name.startswith("_") or getattr(member, "__module__", None) != module.__name__:
                continue
            if not (inspect.isclass(member) or inspect.isfunction(member)):
                continue
            if not inspect.getdoc(member):
                missing.append(f"{module.__name__}.{name}")
            if inspect.isclass(member):
                for attribute, value in vars(member).items():
                    if attribute.startswith("_") or not (
                        inspect.isfunction(value) or isinstance(value, property)
                    ):
                        continue
                    if not inspect.getdoc(value):
                        missing.append(f"{module.__name__}.{name}.{attribute}")
    return missing


def test_every_public_object_has_a_docstring() -> None:
    assert undocumented() == []
