"""Moved to `soccerdecide.sexp` (one S-expression module for both servers); the names stay importable here."""

from __future__ import annotations

from soccerdecide.sexp import Quoted, Sexp, SexpError, parse

__all__ = ["Quoted", "Sexp", "SexpError", "parse"]
