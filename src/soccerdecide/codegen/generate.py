"""`generate(model_file, lang)`: the C99 / C++ source of a model file's decide(x), per model kind."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from soccerdecide import __version__
from soccerdecide.codegen.emit import Program, c_double, c_float, identifier, render_c, render_cpp
from soccerdecide.errors import SoccerdecideError

LANGS = ("c", "cpp")
F32 = np.float32


def _class_names(doc: dict[str, Any], classes: np.ndarray) -> list[str]:
    """The printable name of each class index, as the decision engine maps classes to label names."""
    labels = [str(x) for x in doc["label_names"]]
    if classes.dtype.kind in "iu" and len(labels) > int(classes.max(initial=0)) >= 0:
        return [labels[int(c)] for c in classes]
    return [str(c) for c in classes]


# -- C4.5 tree ----------------------------------------------------------------------------------------
def _c45(doc: dict[str, Any], source: str) -> Program:
    from soccerdecide.learn.c45.export import model_from_document

    model = model_from_document(doc, source)
    flat = model._flat  # the tree predict uses (pruned unless prune=False)
    m, C = flat.kind.shape[0], flat.n_classes
    F = flat.children.shape[1]
    W = flat.value_branch.shape[1]
    max_code = W - 2
    p = Program("c45", len(model.attributes_), _class_names(doc, np.asarray(model.classes_)),
                [a.name for a in model.attributes_])
    p.notes.append(f"C4.5 tree of {m} nodes (the {'pruned' if model.prune else 'unpruned'} tree); NaN = unknown, "
                   "routed down every branch with fractional weights as predict() does.")
    p.table("signed char", "{P}kind", (str(int(k)) for k in flat.kind))
    p.table("int", "{P}attr", (str(int(a)) for a in flat.attribute))
    p.table("double", "{P}cut", (c_double(v) for v in flat.cut))
    p.table("float", "{P}items", (c_float(float(F32(v))) for v in flat.items))
    p.table("float", "{P}dist", (c_float(float(F32(v))) for v in flat.class_dist.reshape(-1)))
    p.table("int", "{P}leaf", (str(int(c)) for c in flat.leaf_class))
    p.table("int", "{P}nforks", (str(int(c)) for c in flat.n_forks))
    p.table("int", "{P}child", (str(int(c)) for c in flat.children.reshape(-1)))
    p.table("int", "{P}vbranch", (str(int(c)) for c in flat.value_branch.reshape(-1)))
    encode = []
    for j, a in enumerate(model.attributes_):
        if not a.is_discrete:
            encode.append(f"    z[{j}] = x[{j}];\n")
            continue
        raw = model.category_values_[j]
        numeric = all(isinstance(v, (int, float, np.number)) and not isinstance(v, bool) for v in raw)
        if numeric:
            p.table("double", f"{{P}}values{j}", (c_double(float(v)) for v in raw))
            p.notes.append(f"x[{j}] ({a.name}) is one of the {len(raw)} values in {{P}}values{j}; others are unknown.")
            encode.append(f"    z[{j}] = 0.0;\n    for (k = 0; k < {len(raw)}; k++)\n"
                          f"        if (x[{j}] == {{P}}values{j}[k]) {{ z[{j}] = (double) (k + 1); break; }}\n")
        else:
            p.notes.append(f"x[{j}] ({a.name}) is the index 0..{len(raw) - 1} of its value among: "
                           + ", ".join(str(v) for v in raw) + "; others are unknown.")
            encode.append(f"    z[{j}] = (x[{j}] >= 0.0 && x[{j}] < {len(raw)}.0 && x[{j}] == (double) (int) x[{j}])"
                          f" ? x[{j}] + 1.0 : 0.0;\n")
    p.helpers.append(f"""static void {{P}}classify(int n, float w, const double *z, float *sum)
{{
    int k = {{P}}kind[n], b = -1, q, c;
    double v;
    if (k == 0) {{
        float it = {{P}}items[n];
        if (it > 0.0f) {{
            for (c = 0; c < {C}; c++) {{
                float d = {{P}}dist[n * {C} + c];
                if (d != 0.0f) sum[c] = sum[c] + (w * d) / it;
            }}
        }} else {{
            sum[{{P}}leaf[n]] = sum[{{P}}leaf[n]] + w;
        }}
        return;
    }}
    v = z[{{P}}attr[n]];
    if (v == v) {{
        if (k == 2) {{
            b = v <= {{P}}cut[n] ? 0 : 1;
        }} else {{
            int code = (int) v;
            if (code >= 0 && code <= {max_code}) b = {{P}}vbranch[n * {W} + code];
        }}
    }}
    if (b >= 0) {{
        {{P}}classify({{P}}child[n * {F} + b], w, z, sum);
    }} else {{
        float it = {{P}}items[n];
        for (q = 0; q < {{P}}nforks[n]; q++) {{
            int ch = {{P}}child[n * {F} + q];
            {{P}}classify(ch, (w * {{P}}items[ch]) / it, z, sum);
        }}
    }}
}}
""")
    p.body = (f"    double z[{max(1, len(model.attributes_))}];\n    float sum[{C}];\n    int k, c, best = 0;\n"
              + "    (void) k;\n" + "".join(encode)
              + f"    for (c = 0; c < {C}; c++) sum[c] = 0.0f;\n"
              + "    {P}classify(0, 1.0f, z, sum);\n"
              + f"    for (c = 1; c < {C}; c++) if (sum[c] > sum[best]) best = c;\n    return best;\n")
    return p


# -- FRBCS rule base ----------------------------------------------------------------------------------------
def _frbcs(doc: dict[str, Any], source: str) -> Program:
    from soccerdecide.learn.fuzzy.export import from_document

    clf = from_document(doc, source)
    cr = clf.compiled_
    C = len(clf.classes_)
    n = int(clf.n_features_in_)
    names = [str(f) for f in doc["feature_names"]]
    p = Program("frbcs", n, _class_names(doc, np.asarray(clf.classes_)), names)
    R, L = cr.cond.shape
    U = cr.feat.shape[0]
    p.notes.append(f"Fuzzy rule base of {R} rules ({cr.reasoning.replace('_', ' ')}); rejected patterns give "
                   f"class {clf.fallback_code_}, as predict() does. NaN inputs are not supported (predict refuses them).")
    attrs, pos, lo, inv = cr._attrs, cr._pos, cr._lo, cr._inv
    A = max(1, attrs.shape[0])
    p.table("int", "{P}attrs", (str(int(a)) for a in attrs))
    p.table("int", "{P}pos", (str(int(a)) for a in pos))
    p.table("double", "{P}lo", (c_double(v) for v in lo))
    p.table("double", "{P}inv", (c_double(v) for v in inv))
    p.table("float", "{P}peak", (c_float(float(v)) for v in cr.peak))
    p.table("float", "{P}slope", (c_float(float(v)) for v in cr.slope))
    p.table("int", "{P}cond", (str(int(v)) for v in cr.cond.reshape(-1)))
    p.table("double", "{P}w", (c_double(v) for v in cr.weights))
    p.table("int", "{P}starts", (str(int(v)) for v in cr.starts))
    p.table("int", "{P}ends", (str(int(v)) for v in cr._ends))
    p.table("int", "{P}present", (str(int(v)) for v in cr.present))
    combine = "acc += s;" if cr.reasoning == "weighted_vote" else "if (s > acc) acc = s;"
    p.body = f"""    float zs[{A}], mu[{U + 1}];
    double vals[{C}], best;
    int a, k, g, j, q, c, bc = 0, tie = 0;
    for (a = 0; a < {attrs.shape[0]}; a++) {{
        double z = (x[{{P}}attrs[a]] - {{P}}lo[a]) * {{P}}inv[a];
        if (z < 0.0) z = 0.0; else if (z > 1.0) z = 1.0;
        zs[a] = (float) z;
    }}
    for (k = 0; k < {U}; k++) {{
        float t = zs[{{P}}pos[k]] - {{P}}peak[k];
        t = (t < 0.0f ? -t : t) * {{P}}slope[k];
        t = 1.0f - t;
        mu[k] = t > 0.0f ? t : 0.0f;
    }}
    mu[{U}] = 1.0f;
    for (c = 0; c < {C}; c++) vals[c] = 0.0;
    for (g = 0; g < {cr.present.shape[0]}; g++) {{
        double acc = 0.0;
        for (j = {{P}}starts[g]; j < {{P}}ends[g]; j++) {{
            float u = mu[{{P}}cond[j * {L}]];
            double s;
            for (q = 1; q < {L}; q++) u = u * mu[{{P}}cond[j * {L} + q]];
            s = (double) u * {{P}}w[j];
            {combine}
        }}
        vals[{{P}}present[g]] = acc;
    }}
    best = vals[0];
    for (c = 1; c < {C}; c++) {{
        if (vals[c] > best) {{ best = vals[c]; bc = c; tie = 0; }}
        else if (vals[c] == best) tie = 1;
    }}
    if (best <= 0.0 || tie) return {int(clf.fallback_code_)};
    return bc;
"""
    if R == 0:
        p.body = f"    (void) x;\n    return {int(clf.fallback_code_)};\n"
    return p


# -- MLP ----------------------------------------------------------------------------------------------
def _mlp(doc: dict[str, Any], source: str) -> Program:
    from soccerdecide.learn.baselines import MLPBaseline

    model = MLPBaseline.from_payload(doc["model"], source)
    n = model._mean.shape[0]
    p = Program("mlp", n, _class_names(doc, np.asarray(model.classes_)), [str(f) for f in doc["feature_names"]])
    p.notes.append("MLP (ReLU hidden layers) on standardised inputs; sums in a fixed order, so a row whose two best "
                   "scores differ by a few units in the last place may differ from predict(). NaN is not supported.")
    p.table("double", "{P}mean", (c_double(v) for v in model._mean))
    p.table("double", "{P}scale", (c_double(v) for v in model._scale))
    widths = [n] + [W.shape[1] for W, _ in model._layers]
    for i, (W, b) in enumerate(model._layers):
        p.table("double", f"{{P}}W{i}", (c_double(v) for v in W.reshape(-1)))
        p.table("double", f"{{P}}b{i}", (c_double(v) for v in b))
    if not model._layers:
        p.body = "    (void) x;\n    return 0;\n"
        return p
    top = max(widths)
    lines = [f"    double h[{top}], g[{top}];", "    int i, j, best = 0;",
             f"    for (i = 0; i < {n}; i++) h[i] = (x[i] - {{P}}mean[i]) / {{P}}scale[i];"]
    for k, (W, _) in enumerate(model._layers):
        rows, cols = W.shape
        relu = "        if (g[j] < 0.0) g[j] = 0.0;\n" if k < len(model._layers) - 1 else ""
        lines.append(f"    for (j = 0; j < {cols}; j++) {{\n        double acc = 0.0;\n"
                     f"        for (i = 0; i < {rows}; i++) acc += h[i] * {{P}}W{k}[i * {cols} + j];\n"
                     f"        g[j] = acc + {{P}}b{k}[j];\n{relu}    }}")
        lines.append(f"    for (j = 0; j < {cols}; j++) h[j] = g[j];")
    out_w = widths[-1]
    if out_w == 1:
        lines.append("    (void) best;\n    return h[0] > 0.0 ? 1 : 0;")
    else:
        lines.append(f"    for (j = 1; j < {out_w}; j++) if (h[j] > h[best]) best = j;\n    return best;")
    p.body = "\n".join(lines) + "\n"
    return p


KINDS = {"c45": _c45, "frbcs": _frbcs, "mlp": _mlp}


def generate(doc: dict[str, Any], lang: str, *, source: str = "model", name: str = "Model",
             prefix: str = "soccerdecide") -> str:
    """The source text for a validated model document (see `soccerdecide.modelfile`)."""
    if lang not in LANGS:
        raise SoccerdecideError(f"unknown language '{lang}' (choose one of {', '.join(LANGS)})")
    make = KINDS.get(doc["kind"])
    if make is None:
        raise SoccerdecideError(f"{source}: cannot export a '{doc['kind']}' model (exportable: {', '.join(KINDS)})")
    program = make(doc, source)
    src = Path(source).name
    if lang == "c":
        return render_c(program, identifier(prefix), src, __version__)
    return render_cpp(program, identifier(name), src, __version__)


def generate_file(model_path: str | Path, out_path: str | Path, lang: str, *, name: str | None = None,
                  prefix: str = "soccerdecide") -> Path:
    """Read a model file, write its source atomically to `out_path`; returns the path."""
    from soccerdecide.atomicio import atomic_write
    from soccerdecide.modelfile import read_model_file

    doc = read_model_file(model_path)
    out = Path(out_path)
    text = generate(doc, lang, source=str(model_path), name=name or identifier(out.stem), prefix=prefix)
    with atomic_write(out) as fh:
        fh.write(text)
    return out
