"""Models as source code: a model file becomes a dependency-free C99 file or a header-only C++ class.

RoboCup agents are written in C++ (librcsc, helios-base) and C; `soccerdecide export MODEL --lang c`
lets a learned tree, rule base or MLP leave Python. The generated `decide(x)` returns exactly the
class index `predict` returns (the model's `classes_` order) for a row `x` of doubles in the
model's feature order: the same tables, the same float/double arithmetic in the same order (the C
program must not contract multiply-adds: compile with `-std=c99`/`-std=c++17`, or
`-ffp-contract=off`). Written by hand because the arithmetic must be ours, operation by operation.
"""

from soccerdecide.codegen.generate import LANGS, generate, generate_file

__all__ = ["LANGS", "generate", "generate_file"]
