"""`soccerdecide export MODEL --lang c|cpp -o FILE`: a model file as C99 source or a header-only C++ class."""

from __future__ import annotations

import argparse


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "export", help="write a model file (tree, rule base, MLP) as dependency-free C99 or a header-only C++ class",
        description="Writes MODEL as source code for a C or C++ agent: --lang c gives a C99 file defining "
                    "int soccerdecide_decide(const double *x), soccerdecide_classes[] and soccerdecide_n_features; "
                    "--lang cpp a header-only class soccerdecide::NAME with static decide(x). decide(x) returns "
                    "the class index predict() returns for x in the model's feature order.")
    p.add_argument("model", metavar="MODEL", help="a model file (soccerdecide train ..., c45 -o, STEM.tree)")
    p.add_argument("--lang", choices=("c", "cpp"), default="c", help="c (C99 source) or cpp (header-only C++ class)")
    p.add_argument("-o", "--out", required=True, metavar="FILE", help="the source file to write (.c or .hpp)")
    p.add_argument("--prefix", default="soccerdecide", metavar="NAME",
                   help="C symbol prefix (default soccerdecide: soccerdecide_decide, ...)")
    p.add_argument("--name", default=None, metavar="CLASS",
                   help="C++ class name (default: from the output file name)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from soccerdecide.codegen import generate_file

    out = generate_file(args.model, args.out, args.lang, name=args.name, prefix=args.prefix)
    print(f"wrote {out} ({'C99' if args.lang == 'c' else 'header-only C++'}; decide(x) -> class index)")
    return 0
