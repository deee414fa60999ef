"""lt3b/__init__.pyi against the compiled module: every public name, class, method, property and
argument (its name, whether it is keyword-only, its default) of the one is in the other.

The module's side is read from pybind11's docstring signatures ("name(a: T, *, b: U = 1) -> R"),
the stub's with ast. Types are compared where pybind11 names a plain one (a scalar or one of the
module's classes); numpy arrays, unions and callables are the stub's to spell (npt.NDArray,
ArrayLike, Optional). A default written in the stub must equal the module's; `...` stands for any.
"""

import ast
import re
import types

import pytest

import lt3b
from conftest import SOURCE_DIR

STUB = SOURCE_DIR / "python" / "lt3b" / "__init__.pyi"
# The dunders that change how a class is called or measured: a stub must declare them.
PROTOCOL_DUNDERS = {"__init__", "__len__", "__call__", "__getitem__", "__iter__"}
PLAIN_TYPES = {"float", "int", "str", "bool", "None"}


def split_top_level(text, separator=","):
    """text split at separator outside brackets and quotes."""
    parts, depth, quote, start = [], 0, None, 0
    for i, ch in enumerate(text):
        if quote:
            if ch == quote:
                quote = None
        elif ch in "'\"":
            quote = ch
        elif ch in "([{":
            depth += 1
        elif ch in ")]}":
            depth -= 1
        elif ch == separator and depth == 0:
            parts.append(text[start:i].strip())
            start = i + 1
    if text[start:].strip():
        parts.append(text[start:].strip())
    return parts


class Parameter:
    def __init__(self, name, keyword_only, has_default, default, annotation):
        self.name, self.keyword_only = name, keyword_only
        self.has_default, self.default, self.annotation = has_default, default, annotation

    def describe(self):
        return (self.name, "keyword" if self.keyword_only else "positional",
                "default" if self.has_default else "required")


class Signature:
    def __init__(self, parameters, returns):
        self.parameters, self.returns = parameters, returns


def literal(text):
    """A default's value, or Ellipsis where it is no literal (numpy arrays, objects)."""
    try:
        return ast.literal_eval(text)
    except (ValueError, SyntaxError):
        return Ellipsis


def plain_type(text):
    """The plain type pybind11 or the stub names (float, str, a module class), else None."""
    if text is None:
        return None
    name = text.strip().removeprefix("lt3b._lt3b.")
    if name in PLAIN_TYPES or (re.fullmatch(r"[A-Z]\w*", name) and hasattr(lt3b._lt3b, name)):
        return name
    return None


def runtime_signatures(function, name):
    """The signatures of a pybind11 function, from its docstring's first line or its overloads."""
    doc = function.__doc__ or ""
    lines = [line for line in doc.splitlines() if line.strip()]
    pattern = re.compile(r"^(?:\d+\. )?" + re.escape(name) + r"\((.*)\) -> (.*)$")
    signatures = [pattern.match(line) for line in lines]
    signatures = [s for s in signatures if s]
    if not (len(lines) > 1 and lines[1] == "Overloaded function."):
        signatures = signatures[:1]
    out = []
    for match in signatures:
        parameters, keyword_only = [], False
        for part in split_top_level(match.group(1)):
            if part == "*":
                keyword_only = True
                continue
            head, _, default = part.partition(" = ")
            pname, _, annotation = head.partition(": ")
            parameters.append(Parameter(pname, keyword_only, bool(default),
                                        literal(default) if default else None, annotation))
        out.append(Signature(parameters, match.group(2)))
    return out


def stub_signature(node):
    a = node.args
    positional = a.posonlyargs + a.args
    defaults = [None] * (len(positional) - len(a.defaults)) + list(a.defaults)
    parameters = []
    for arg, default in zip(positional, defaults):
        parameters.append(Parameter(arg.arg, False, default is not None,
                                    None if default is None else literal(ast.unparse(default)),
                                    ast.unparse(arg.annotation) if arg.annotation else None))
    for arg, default in zip(a.kwonlyargs, a.kw_defaults):
        parameters.append(Parameter(arg.arg, True, default is not None,
                                    None if default is None else literal(ast.unparse(default)),
                                    ast.unparse(arg.annotation) if arg.annotation else None))
    return Signature(parameters, ast.unparse(node.returns) if node.returns else None)


def decorators(node):
    return {ast.unparse(d) for d in node.decorator_list}


def compare_signatures(where, runtime, stub, errors, skip_self):
    """Mismatches between the module's signatures and the stub's, overload by overload."""
    if len(runtime) != len(stub):
        errors.append(f"{where}: {len(runtime)} signatures in the module, {len(stub)} in the stub")
        return
    for k, (r, s) in enumerate(zip(runtime, stub)):
        label = where if len(runtime) == 1 else f"{where} (overload {k + 1})"
        r_params = r.parameters[1:] if skip_self else r.parameters
        s_params = s.parameters[1:] if skip_self else s.parameters
        r_shape = [p.describe() for p in r_params]
        s_shape = [p.describe() for p in s_params]
        if r_shape != s_shape:
            errors.append(f"{label}: arguments {r_shape} in the module, {s_shape} in the stub")
            continue
        for rp, sp in zip(r_params, s_params):
            if sp.has_default and sp.default is not Ellipsis and sp.default != rp.default:
                errors.append(f"{label}: {rp.name} defaults to {rp.default!r} in the module, "
                              f"{sp.default!r} in the stub")
            r_type = plain_type(rp.annotation)
            # pybind11 names a pointer argument that defaults to None by its class alone.
            allowed = {r_type}
            if rp.has_default and rp.default is None:
                allowed.add(f"Optional[{r_type}]")
            if r_type and (sp.annotation or "").strip() not in allowed:
                errors.append(f"{label}: {rp.name} is {r_type} in the module, "
                              f"{sp.annotation} in the stub")
        r_type = plain_type(r.returns)
        if r_type and r_type != (s.returns or "").strip():
            errors.append(f"{label}: returns {r_type} in the module, {s.returns} in the stub")


def stub_tree(text):
    """{name: ('class', {member: (kind, [Signature])}) or ('function', [Signature])}."""
    names = {}
    for node in ast.parse(text).body:
        if isinstance(node, ast.ClassDef):
            members = {}
            for item in node.body:
                if isinstance(item, ast.FunctionDef):
                    kinds = decorators(item)
                    kind = ("property" if "property" in kinds else
                            "staticmethod" if "staticmethod" in kinds else "method")
                    members.setdefault(item.name, (kind, []))[1].append(stub_signature(item))
            names[node.name] = ("class", members)
        elif isinstance(node, ast.FunctionDef):
            names.setdefault(node.name, ("function", []))[1].append(stub_signature(node))
    return names


def runtime_members(cls):
    members = {}
    for name, value in vars(cls).items():
        if name.startswith("_") and name not in PROTOCOL_DUNDERS:
            continue
        if isinstance(value, property):
            members[name] = ("property", value.fget)
        elif isinstance(value, staticmethod):
            members[name] = ("staticmethod", value.__func__)
        elif type(value).__name__ == "instancemethod":
            # pybind11's methods; the __init__ it gives a class without constructors (a
            # slot wrapper that refuses) is no part of the API.
            members[name] = ("method", value)
    return members


def mismatches(module, stub_text):
    errors = []
    stub = stub_tree(stub_text)
    public = {n: v for n, v in vars(module).items() if not n.startswith("_")}
    for name in sorted(set(public) - set(stub)):
        errors.append(f"{name}: in the module, not in the stub")
    for name in sorted(set(stub) - set(public)):
        errors.append(f"{name}: in the stub, not in the module")
    for name in sorted(set(public) & set(stub)):
        value, (kind, body) = public[name], stub[name]
        if isinstance(value, type):
            if kind != "class":
                errors.append(f"{name}: a class in the module, a {kind} in the stub")
                continue
            if issubclass(value, BaseException):
                continue
            runtime = runtime_members(value)
            for member in sorted(set(runtime) - set(body)):
                errors.append(f"{name}.{member}: in the module, not in the stub")
            for member in sorted(set(body) - set(runtime)):
                errors.append(f"{name}.{member}: in the stub, not in the module")
            for member in sorted(set(runtime) & set(body)):
                (r_kind, function), (s_kind, signatures) = runtime[member], body[member]
                where = f"{name}.{member}"
                if r_kind != s_kind:
                    errors.append(f"{where}: a {r_kind} in the module, a {s_kind} in the stub")
                    continue
                compare_signatures(where, runtime_signatures(function, "" if r_kind == "property"
                                                             else member),
                                   signatures, errors, skip_self=r_kind != "staticmethod")
        elif isinstance(value, types.BuiltinFunctionType) or callable(value):
            if kind != "function":
                errors.append(f"{name}: a function in the module, a {kind} in the stub")
                continue
            compare_signatures(name, runtime_signatures(value, name), body, errors,
                               skip_self=False)
    return errors


def test_stub_matches_the_module():
    assert mismatches(lt3b._lt3b, STUB.read_text()) == []


def test_every_binding_is_read_from_its_docstring():
    # The check is only as good as the signatures it reads: every function and method of the
    # module yields at least one.
    for name, value in vars(lt3b._lt3b).items():
        if name.startswith("_"):
            continue
        if isinstance(value, type):
            for member, (kind, function) in runtime_members(value).items():
                assert runtime_signatures(function, "" if kind == "property" else member), \
                    f"{name}.{member}"
        elif callable(value):
            assert runtime_signatures(value, name), name


# Each edit makes the stub wrong in one way; the check names it.
WRONG_STUBS = [
    ("*, refine: bool = True)", "*, refined: bool = True)", "guess: arguments"),
    ("def guess(case: Case, approx: ApproxResult, *, refine: bool = True)",
     "def guess(case: Case, approx: ApproxResult, refine: bool = True)", "guess: arguments"),
    ("def guess(case: Case, approx: ApproxResult, *, refine: bool = True)",
     "def guess(case: Case, approx: ApproxResult, *, refine: bool = False)",
     "guess: refine defaults to True in the module, False in the stub"),
    ("    def jacobi_constant(self, state: ArrayLike) -> float: ...\n", "",
     "Cr3bpSystem.jacobi_constant: in the module, not in the stub"),
    ("    def to_toml(self) -> str: ...", "    def to_toml(self) -> int: ...",
     "Case.to_toml: returns str in the module, int in the stub"),
    ("    def lu_km(self) -> float: ...", "    def lu_km(self) -> str: ...",
     "Units.lu_km: returns float in the module, str in the stub"),
    ("class AngleFit:", "class AngleFits:", "AngleFit: in the module, not in the stub"),
    ("    @staticmethod\n    def builtin_names", "    def builtin_names",
     "Case.builtin_names: a staticmethod in the module, a method in the stub"),
]


@pytest.mark.parametrize("old, new, expected", WRONG_STUBS)
def test_a_wrong_stub_fails(old, new, expected):
    text = STUB.read_text()
    assert old in text
    errors = mismatches(lt3b._lt3b, text.replace(old, new, 1))
    assert any(e.startswith(expected) for e in errors), errors
