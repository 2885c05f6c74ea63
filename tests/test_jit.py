"""The JIT policy (jointride.jit): the switches, the parser's choice by block length, the lock."""

from __future__ import annotations

import sys
import threading

import pytest

from jointride import jit


@pytest.fixture
def auto(monkeypatch):
    """The automatic choice: no JOINTRIDE_JIT, the parser module not yet imported."""
    monkeypatch.delenv("JOINTRIDE_JIT", raising=False)
    monkeypatch.delitem(sys.modules, "jointride.io._fastparse", raising=False)


def test_the_parser_switch_by_length(auto) -> None:
    asked = []

    def cached() -> bool:
        asked.append(True)
        return True

    lo, hi = jit.PARSE_CACHED_MIN_BYTES, jit.PARSE_JIT_MIN_BYTES
    assert lo < hi
    assert not jit.use_compiled_parser(lo - 1, cached) and not asked  # no numba import
    assert jit.use_compiled_parser(lo, cached) and len(asked) == 1  # cached: yes
    assert not jit.use_compiled_parser(lo, lambda: False)  # not cached: the reference path
    assert jit.use_compiled_parser(hi, lambda: False)  # long enough to compile for


def test_the_environment_and_the_engines_force_the_choice(auto, monkeypatch) -> None:
    assert jit.jit_forced() is None
    with jit.compiled_engine():
        assert jit.jit_forced() is True and jit.use_compiled_parser(1, lambda: False)
    assert jit.jit_forced() is None
    monkeypatch.setenv("JOINTRIDE_JIT", "0")
    assert jit.jit_forced() is False and not jit.use_compiled_parser(1 << 40, lambda: True)
    with jit.compiled_engine():  # JOINTRIDE_JIT=0 wins over the batch's engine
        assert jit.jit_forced() is False
    with jit.force_compiled():  # ... but not over compiling ahead of use
        assert jit.jit_forced() is True
    assert jit.jit_forced() is False
    monkeypatch.setenv("JOINTRIDE_JIT", "1")
    assert jit.jit_forced() is True


def test_one_lock_for_every_parallel_kernel() -> None:
    from jointride.io import _fastparse
    from jointride.standards import _kernel

    assert isinstance(jit.PARALLEL_LOCK, type(threading.Lock()))
    assert _fastparse._PARALLEL is jit.PARALLEL_LOCK is _kernel.PARALLEL_LOCK


def test_the_jit_module_imports_nothing_of_the_package() -> None:
    import ast
    from pathlib import Path

    tree = ast.parse(Path(jit.__file__).read_text(encoding="utf-8"))
    relative = [n for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) and n.level]
    absolute = [a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names
                if a.name.startswith("jointride")]
    assert relative == [] and absolute == []
