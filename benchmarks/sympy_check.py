#!/usr/bin/python3
"""The symbolic check of the paper in SymPy: the peer baseline of `dualpeg verify`.

The same steps as verify/src/checker.cpp: reads the same derivations/*.toml,
builds the same model rows from lib's contact sites (dumped by
`symbolic_check --sites`, nothing hard-coded), and per step does the same
substitution / linear solve (GiNaC lsolve -> sympy.linsolve) / normalisation
(GiNaC normal -> sympy.cancel) as the C++ checker. Only the human-readable text
(notes, pretty forms, LaTeX) is left out, which makes SymPy's time a little
shorter than the same work would be (the ratio is conservative).

  sympy_check.py DERIVATIONS_DIR SITES.json [--verdicts CPP_VERDICTS.json]

prints {"load_s", "check_s", "steps", "same_verdicts"}: the time in-process
around reading + parsing the files and around the check only (interpreter
start-up and `import sympy` excluded), one cold run. With --verdicts every
step's verdict (holds, follows, corrected_holds, inheritance) must equal the
C++ checker's; the script fails otherwise.
"""
import glob
import json
import random
import re
import sys
import time
import tomllib

import sympy
from sympy import Rational, Symbol, cancel, diff, expand, fraction, linsolve
from sympy.parsing.sympy_parser import convert_xor, parse_expr, standard_transformations

# ---- symbols (verify/src/symbols.cpp) -------------------------------------------------
NAMES = ("mu l r r1 r2 d Sp Sh k q lambda Fx Fz M X Y A B alpha beta gamma zeta m c "
         "f1 f2 f3 f4 r_a r_b r_c r_d r_e r_f").split()
S = {n: Symbol(n) for n in NAMES}
mu, l, r, r1, r2, d, Sp = (S[n] for n in ("mu", "l", "r", "r1", "r2", "d", "Sp"))
k, q, lam, Fx, Fz, M, X = (S[n] for n in ("k", "q", "lambda", "Fx", "Fz", "M", "X"))
A, B = S["A"], S["B"]
F = [S[f"f{i}"] for i in range(1, 5)]
ARMS = [S[f"r_{c}"] for c in "abcdef"]
# `lambda` is a Python keyword: parsed under another name.
TABLE = {("lambda_" if n == "lambda" else n): s for n, s in S.items()}
TRANSFORMS = standard_transformations + (convert_xor,)


class InputError(Exception):
    pass


def parse(text):
    return parse_expr(re.sub(r"\blambda\b", "lambda_", text), local_dict=TABLE,
                      transformations=TRANSFORMS)


def split_top(s, sep):
    out, depth = [""], 0
    for ch in s:
        depth += ch in "([{"
        depth -= ch in ")]}"
        if ch == sep and depth == 0:
            out.append("")
        else:
            out[-1] += ch
    return out


class Eq:
    def __init__(self, lhs, rhs):
        self.lhs, self.rhs = lhs, rhs

    def last(self):
        return self.rhs[-1]


def parse_equations(text):
    eqs = []
    for chain in split_top(text, ","):
        parts = split_top(chain, "=")
        eqs.append(Eq(parse(parts[0]), [parse(p) for p in parts[1:]] or [sympy.Integer(0)]))
    return eqs


def is_zero(e):  # is_identically_zero: normal(expand(e)) == 0
    return cancel(expand(e)) == 0


# ---- derivation files (verify/src/derivation.cpp) ---------------------------------
class Step:
    pass


def read_step(t, section):
    s = Step()
    s.section, s.id, s.kind = section, t["id"], t["kind"]
    s.unparsed = t.get("unparsed", False)
    s.rests_on = t.get("rests_on", [])
    s.text = t.get("text", "")
    s.printed_text = t.get("reading" if s.unparsed else "printed", "")
    s.printed = parse_equations(s.printed_text) if s.kind not in ("claim", "convention") else []
    s.others = [parse_equations(o) for o in t.get("other_readings", [])]
    s.row, s.convention, s.arms = t.get("row", ""), t.get("convention", ""), t.get("arms", "")
    s.solve_for = [parse(n) for n in t.get("solve_for", [])]
    s.closed_form = t.get("closed_form", False)
    s.meaning, s.sign = t.get("meaning", ""), t.get("sign", 1)
    s.of = parse(t["of"]) if "of" in t else None
    s.other = parse(t["other"]) if "other" in t else None
    s.at = parse(t["at"]) if "at" in t else None
    s.minus_tilt = t.get("tilt", "+") == "-"
    s.claim = t.get("claim", "")
    s.on = t.get("on", [])
    s.sections = [t["section"]] if s.claim == "apex" else t.get("sections", [])
    s.fans = t.get("fans", [])
    s.points = [(parse(a), parse(b)) for a, b in t.get("points", [])]
    s.moment_sign = {"ccw": 1, "cw": -1}.get(t.get("moment", ""), 0)
    return s


class SectionFile:
    def __init__(self, path, contact_sections):
        with open(path, "rb") as fh:
            root = tomllib.load(fh)
        self.path, self.section, self.pegs = path, root["section"], root["pegs"]
        # the manifest (paper.toml) gives the section a contact set
        self.has_mode = self.section in contact_sections
        self.steps = [read_step(t, self.section) for t in root["step"]]


def load_derivations(directory):
    """The section files of a derivation folder; paper.toml is its manifest."""
    with open(directory + "/paper.toml", "rb") as fh:
        manifest = tomllib.load(fh)
    contact_sections = {sec["id"] for sec in manifest.get("section", [])}
    files = [SectionFile(p, contact_sections) for p in glob.glob(directory + "/*.toml")
             if not p.endswith("/paper.toml")]
    return sorted(files, key=lambda f: f.section)


# ---- the contact model (verify/src/model.cpp, sites from lib) ----------------------
class Contact:
    pass


def exact(v):
    return Rational(round(2 * v), 2)


def symbolic_contacts(sites, section, tilt, pegs):
    out = []
    for i, c in enumerate(sites[section][tilt]):
        R1, R2 = (r, r) if pegs == "equal" else (r1, r2)
        pos = lambda f: exact(f["Sp"]) * Sp + exact(f["r1"]) * R1 + exact(f["r2"]) * R2 + exact(f["l"]) * l
        ct = Contact()
        ct.name, ct.x, ct.z, ct.n = c["name"], pos(c["x"]), pos(c["z"]), exact(c["n"])
        ct.tied_to = c["tied_to"]
        ct.ratio = {"k": k, "q": q}.get(c["ratio"], sympy.Integer(1))
        ct.force = F[i]
        out.append(ct)
    return out


def model_rows(cs, sign):
    x, z, mom = Fx, Fz, M
    for c in cs:
        x += c.n * c.force
        z += -mu * c.force
        mom += sign * (c.z * c.n + mu * c.x) * c.force
    return {"x": x, "z": z, "moment": mom}


def lsolve(eqs, unknowns):
    try:
        sol = linsolve(eqs, unknowns)
    except Exception as e:  # nonlinear in the unknowns
        raise InputError(str(e))
    if not sol:
        return None
    return dict(zip(unknowns, next(iter(sol))))


class Line:
    vertical = False

    def moment(self, normaliser):
        return normaliser * (self.m * Fx + self.c * Fz)


def sliding_line(cs, normaliser):
    ties = {c.force: c.ratio * cs[c.tied_to].force for c in cs if c.tied_to >= 0}
    bases = [c.force for c in cs if c.tied_to < 0]
    rows = model_rows(cs, 1)
    x, z, mrow = (rows[n].xreplace(ties) for n in ("x", "z", "moment"))
    L = Line()
    if len(bases) == 1:
        f = lsolve([z], [bases[0]])[bases[0]]
        L.vertical = True
        L.x = cancel(lsolve([x], [Fx])[Fx].xreplace({bases[0]: f}) / Fz)
        return L
    sol = lsolve([x, z], bases)
    Mv = lsolve([mrow.xreplace(sol)], [M])[M]
    Y = cancel(Mv.xreplace({Fx: X * Fz}) / (normaliser * Fz))
    L.m = cancel(diff(Y, X))
    L.c = cancel(Y.xreplace({X: 0}))
    return L


def rules(pegs):
    m = {lam: l / (2 * r * mu), d: 2 * r}
    m.update({r1: r, r2: r} if pegs == "equal" else {r: (r1 + r2) / 2})
    return m


RULES = {p: rules(p) for p in ("equal", "unequal")}


def in_model_terms(e, pegs):
    cur = e
    for _ in range(4):
        nxt = cur.xreplace(RULES[pegs])
        if nxt == cur:
            break
        cur = nxt
    return cancel(cur)


# ---- the checker (verify/src/checker.cpp) ------------------------------------------
def arm_chain(eq, row):
    """An arms chain in any order (r_b = r_d = Sp/2 - r, r_c = Sp/2 - r = r_d): the
    arms are the chain's symbols in the moment row, the value the last other element
    (verify/src/judge/section.cpp's arm_chain)."""
    is_arm = lambda e: e.is_Symbol and row.has(e)
    value = eq.last()
    for e in reversed(eq.rhs):
        if not is_arm(e):
            value = e
            break
    return [eq.lhs] + [e for e in eq.rhs if is_arm(e) and e != value], value


class Section:
    pass


class State:
    pass


def apply(e, m):
    cur = e
    for _ in range(10):
        nxt = cur.xreplace(m)
        if nxt == cur:
            return cur
        cur = nxt
    return cur


class Checker:
    def __init__(self, files, sites):
        self.files, self.sites = files, sites
        self.sections, self.states = {}, {}

    def run(self):
        for f in self.files:
            if f.has_mode:
                self.sections[f.section] = self.prepare(f)
        return [self.check_step(f, st) for f in self.files for st in f.steps]

    @staticmethod
    def find_step(f, sid):
        return next((s for s in f.steps if s.id == sid), None)

    def prepare(self, f):
        sec = Section()
        sec.file = f
        sec.plus = symbolic_contacts(self.sites, f.section, "+", f.pegs)
        sec.minus = symbolic_contacts(self.sites, f.section, "-", f.pegs)
        sec.line_plus, sec.line_minus = sliding_line(sec.plus, r), sliding_line(sec.minus, r)
        sec.arms, sec.physical_sign = {}, 0
        sec.moment_row = None
        for s in f.steps:
            if s.kind == "row" and s.row == "moment":
                sec.moment_row = s
        if sec.moment_row is None:
            return sec
        P = expand(sec.moment_row.printed[0].lhs - sec.moment_row.printed[0].rhs[0])
        if sec.moment_row.arms:
            for eq in self.find_step(f, sec.moment_row.arms).printed:
                for a in arm_chain(eq, P)[0]:
                    c = P.coeff(a, 1)
                    which = -1
                    for i, ct in enumerate(sec.plus):
                        if c.has(ct.force):
                            which = i
                    if which < 0 or c == 0:
                        continue
                    ct = sec.plus[which]
                    if c.has(mu):
                        sp = ct.x.coeff(Sp, 1)
                        sec.arms[a] = -ct.x if (sp.is_Number and sp < 0) else ct.x
                    else:
                        sec.arms[a] = -ct.z
        Pn = P.xreplace(sec.arms)
        cM = Pn.coeff(M, 1)
        if cM == 0:
            return sec
        Q = expand(cancel(Pn / cM))
        for sign in (1, -1):
            if all(is_zero(in_model_terms(cancel(sign * Q.coeff(ct.force, 1).xreplace({mu: 0}) / ct.n)
                                          - ct.z, f.pegs)) for ct in sec.plus):
                sec.physical_sign = sign
                break
        return sec

    def model_terms(self, e, f):
        sec = self.sections.get(f.section)
        return in_model_terms(e.xreplace(sec.arms) if sec else e, f.pegs)

    def zero(self, e, f):
        return is_zero(self.model_terms(e, f))

    # ---- premises
    def gather(self, st, corrected, keep=frozenset()):
        m, to_solve = {}, []
        for pid in st.rests_on:
            ps = self.states[pid]
            for eq in (ps.corrected if corrected else ps.printed):
                has_unknown = any(eq.lhs.has(u) or eq.last().has(u) for u in st.solve_for)
                if eq.lhs.is_Symbol and not has_unknown:
                    names, value = arm_chain(eq, sympy.Add(*[e for e in eq.rhs if e.is_Symbol]))
                    for n in names:
                        if n not in keep:
                            m[n] = value
                else:
                    to_solve.append(eq.lhs - eq.last())
        return m, to_solve

    def solved_map(self, st, premises, solve_for=None):
        m, to_solve = premises
        m = dict(m)
        if not to_solve:
            return m
        unknowns = (solve_for if solve_for is not None else st.solve_for) or [M]
        sol = lsolve([apply(e, m) for e in to_solve], unknowns)
        if sol is None:
            raise InputError(f"step {st.id}: premises do not determine {unknowns}")
        m.update(sol)
        return m

    # ---- one step
    def check_step(self, f, st):
        res = {"id": st.id, "holds": False, "follows": None, "corrected_holds": None,
               "inheritance": ""}
        state = State()
        state.printed = state.corrected = st.printed
        getattr(self, st.kind)(f, st, res, state)
        state.holds = res["holds"]
        if res["holds"]:
            state.corrected = st.printed
        failed = [p for p in st.rests_on if not self.states[p].holds]
        if failed or (not res["holds"] and st.kind not in ("row", "convention", "arms")):
            if not failed:
                res["inheritance"] = "new error"
            elif res["holds"]:
                res["inheritance"] = "recovers"
            elif (res["corrected_holds"] if st.kind == "claim" else res["follows"]) or False:
                res["inheritance"] = "inherits"
            else:
                res["inheritance"] = "new error"
        self.states[st.id] = state
        return res

    def row(self, f, st, res, state):
        sec = self.sections[f.section]
        P = st.printed[0].lhs - st.printed[0].rhs[0]
        stated = 1
        if st.row == "moment" and st.convention != "ccw":
            stated = self.find_step(f, st.convention).moment_sign

        def model_row(sign):
            return model_rows(sec.plus, sign)[st.row]

        def proportional(model):
            ratio = cancel(self.model_terms(P, f) / in_model_terms(model, f.pegs))
            return ratio.is_Number and ratio != 0

        model = model_row(stated)
        res["holds"] = proportional(model)
        if (not res["holds"] and st.row == "moment" and sec.physical_sign not in (0, stated)
                and proportional(model_row(sec.physical_sign))):
            res["holds"] = True
            model = model_row(sec.physical_sign)
        if not res["holds"]:
            state.corrected = [Eq(expand(model), [sympy.Integer(0)])]

    def convention(self, f, st, res, state):
        sec = self.sections[f.section]
        if sec.moment_row is None or sec.moment_row.convention != st.id:
            res["holds"] = False
            return
        res["holds"] = sec.physical_sign == st.moment_sign

    def arms(self, f, st, res, state):
        sec = self.sections[f.section]
        res["holds"] = True
        correct = []
        row = sec.moment_row.printed[0].lhs if sec.moment_row else sympy.Integer(0)
        for eq in st.printed:
            names, value = arm_chain(eq, row)
            for a in names:
                if a not in sec.arms:
                    res["holds"] = False
                    continue
                correct.append(Eq(a, [sec.arms[a]]))
                if not is_zero(in_model_terms(value - sec.arms[a], f.pegs)):
                    res["holds"] = False
        if not res["holds"]:
            state.corrected = correct

    def consequence(self, f, st, res, state):
        def residuals(corrected):
            m = self.solved_map(st, self.gather(st, corrected))
            return all(is_zero(self.model_terms(apply(eq.lhs - rv, m), f))
                       for eq in st.printed for rv in eq.rhs)

        holds = residuals(True)
        try:
            follows = residuals(False)
        except InputError:
            follows = False
        res["holds"], res["follows"] = holds, follows
        keep = set(ARMS)
        for name in (A, B, lam, d):
            if str(name) in st.printed_text:
                keep.add(name)
        shown = self.solved_map(st, self.gather(st, True, frozenset(keep)))
        correct = []
        for eq in st.printed:
            v = apply(eq.lhs, shown)
            if v == eq.lhs:
                v = eq.last()
            if not holds and v == eq.last():
                v = apply(eq.lhs, self.solved_map(st, self.gather(st, True)))
            correct.append(Eq(eq.lhs, [cancel(v)]))
        if not holds:
            state.corrected = correct
        if st.unparsed:  # the other readings are judged too (they only make the note)
            for other in st.others:
                m = self.solved_map(st, self.gather(st, True))
                for eq in other:
                    for rv in eq.rhs:
                        self.zero(apply(eq.lhs - rv, m), f)

    def premise_moment(self, st, corrected):
        m = self.solved_map(st, self.gather(st, corrected), solve_for=[M])
        return apply(M, m)

    def meaning_value(self, f, st, Mv):
        if st.meaning == "coefficient":
            u, v = Symbol("u"), Symbol("v")
            sol = lsolve([st.of - u, st.other - v], [Fx, Fz])
            Muv = expand(cancel(self.model_terms(Mv, f).xreplace(sol)))
            return st.sign * cancel(Muv.coeff(u, 1))
        Y = cancel(self.model_terms(Mv, f).xreplace({Fx: X * Fz}) / (r * Fz))
        y = in_model_terms(Y, f.pegs) if f.pegs == "unequal" else Y
        m, c = cancel(diff(y, X)), cancel(y.xreplace({X: 0}))
        if st.meaning == "value":
            return st.sign * cancel(m * st.at + c)
        if st.meaning == "intercept":
            return st.sign * c
        if st.meaning == "slope":
            return st.sign * m
        return st.sign * cancel(-c / m)  # x-crossing

    def definition(self, f, st, res, state):
        eq = st.printed[0]
        if st.meaning == "abbreviation":
            rng = random.Random(7)
            ok = True
            for _ in range(20):
                U = lambda: rng.uniform(0.1, 5.0)
                g_mu, g_l, g_r1, g_r2 = U() / 5, U(), U(), U()
                if f.pegs == "equal":
                    g_r2 = g_r1
                g_sp = g_r1 + g_r2 + U()
                g_r = (g_r1 + g_r2) / 2
                v = in_model_terms(eq.last(), f.pegs).xreplace(
                    {mu: g_mu, l: g_l, r: g_r, r1: g_r1, r2: g_r2, Sp: g_sp}).evalf()
                want = g_l / (2 * g_r * g_mu)
                ok = v.is_Number and abs(float(v) - want) <= 1e-12 * max(1.0, want)
                if not ok:
                    break
            res["holds"] = res["follows"] = ok
            return
        sec = self.sections[f.section]
        if st.meaning == "tie":
            tied = next((c for c in sec.plus if c.name == str(eq.lhs) and c.tied_to >= 0), None)
            if tied is None:
                res["holds"] = False
                return
            base = sec.plus[tied.tied_to]
            model = tied.ratio * base.force
            res["holds"] = is_zero(eq.last() - model) and tied.n == base.n
            res["follows"] = is_zero(eq.last() - model)
            if not res["holds"]:
                state.corrected = [Eq(eq.lhs, [model])]
            return
        line = sec.line_minus if st.minus_tilt else sec.line_plus
        correct = self.meaning_value(f, st, line.moment(r))
        printed_ok = True
        try:
            printed_m = self.premise_moment(st, False)
        except InputError:
            printed_ok, printed_m = False, sympy.Integer(0)
        if st.minus_tilt:
            printed_m = -printed_m.xreplace({Fx: -Fx})
        res["holds"] = self.zero(eq.last() - correct, f)
        res["follows"] = printed_ok and self.zero(eq.last() - self.meaning_value(f, st, printed_m), f)
        if not res["holds"]:
            state.corrected = [Eq(eq.lhs, [correct])]

    # ---- claims
    @staticmethod
    def proved_sign(e, pegs):
        gap = Symbol("s")
        x = in_model_terms(e, pegs)
        x = cancel(x.xreplace({Sp: (2 * r if pegs == "equal" else r1 + r2) + gap}))
        ones = {v: 1 for v in (mu, l, r, r1, r2, gap, k, q)}

        def poly_sign(p):
            sg = 0
            for t in sympy.Add.make_args(expand(p)):
                c = t.xreplace(ones).evalf()
                ts = (1 if c > 0 else -1 if c < 0 else 0) if c.is_Number else 0
                if ts == 0 or (sg != 0 and ts != sg):
                    return 0
                sg = ts
            return sg

        n, dd = fraction(x)
        return poly_sign(n) * poly_sign(dd)

    def claim(self, f, st, res, state):
        ok = True
        if st.claim in ("slope-depends", "shrinks", "cone"):
            for o in st.on:
                name, var = o.split(":")
                p = k if var == "k" else q
                sec = self.sections[name]
                pegs, L = sec.file.pegs, sec.line_plus
                if st.claim == "slope-depends":
                    ok = ok and not is_zero(in_model_terms(diff(L.m, p), pegs))
                elif st.claim == "shrinks":
                    area = 2 / mu * (sec.line_plus.c - sec.line_minus.c)
                    ok = ok and self.proved_sign(in_model_terms(diff(area, p), pegs), pegs) < 0
                else:
                    x0 = cancel(-diff(L.c, p) / diff(L.m, p))
                    apex = is_zero(in_model_terms(diff(x0, p), pegs))
                    ok = ok and apex
                    in_model_terms(L.m * x0 + L.c, pegs)  # the apex's Y (C++ shows it)
        elif st.claim == "constant-slope":
            for name in st.sections:
                sec = self.sections[name]
                L = sec.line_plus
                constant = not L.m.has(k) and not L.m.has(q)
                parallel = is_zero(in_model_terms(L.m - sec.line_minus.m, sec.file.pegs))
                ok = ok and constant and parallel
        elif st.claim == "homogeneous":
            t = Symbol("t")
            for name in st.sections:
                sec = self.sections[name]
                for L in (sec.line_plus, sec.line_minus):
                    R = Fx - L.x * Fz if L.vertical else M - L.moment(r)
                    Rt = R.xreplace({Fx: t * Fx, Fz: t * Fz, M: t * M})
                    ok = ok and is_zero(Rt - t * R)
        elif st.claim == "apex":
            sec = self.sections[st.sections[0]]
            pegs = sec.file.pegs
            apexes = []
            for L in (sec.line_plus, sec.line_minus):
                for fan in st.fans:
                    p = k if fan == "k" else q
                    x0 = cancel(-diff(L.c, p) / diff(L.m, p))
                    apexes.append((in_model_terms(x0, pegs), in_model_terms(L.m * x0 + L.c, pegs)))

            def judge(corrected):
                names = {}
                for pid in st.rests_on:
                    s = self.states[pid]
                    for eq in (s.corrected if corrected else s.printed):
                        if eq.lhs.is_Symbol:
                            names[eq.lhs] = eq.last()
                hit_all = True
                for px, py in st.points:
                    px = in_model_terms(px.xreplace(names), pegs)
                    py = in_model_terms(py.xreplace(names), pegs)
                    hit_all = hit_all and any(is_zero(px - ax) and is_zero(py - ay)
                                              for ax, ay in apexes)
                return hit_all

            ok = judge(False)
            res["corrected_holds"] = judge(True)
        res["holds"] = ok


def main():
    directory, sites_path = sys.argv[1], sys.argv[2]
    with open(sites_path) as fh:
        sites = json.load(fh)
    t0 = time.perf_counter()
    files = load_derivations(directory)
    t1 = time.perf_counter()
    verdicts = Checker(files, sites).run()
    t2 = time.perf_counter()
    out = {"load_s": t1 - t0, "check_s": t2 - t1, "steps": len(verdicts),
           "sympy": sympy.__version__}
    if len(sys.argv) == 5 and sys.argv[3] == "--verdicts":
        with open(sys.argv[4]) as fh:
            cpp = json.load(fh)
        keys = ("holds", "follows", "corrected_holds", "inheritance")
        diff_ids = [v["id"] for v in verdicts
                    if v["id"] not in cpp or any(cpp[v["id"]][key] != v[key] for key in keys)]
        out["same_verdicts"] = len(verdicts) - len(diff_ids)
        out["hold"] = sum(v["holds"] for v in verdicts)
        if diff_ids or len(cpp) != len(verdicts):
            for i in diff_ids:
                mine = next(v for v in verdicts if v["id"] == i)
                print(f"differs: {i}: sympy {mine} c++ {cpp.get(i)}", file=sys.stderr)
            print(json.dumps(out))
            sys.exit(1)
    print(json.dumps(out))


if __name__ == "__main__":
    main()
