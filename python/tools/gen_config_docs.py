"""Generate the configuration classes' field documentation from the Rust sources.

For every configuration class (WindConfig, TurbineConfig, ...) this reads the Rust struct (the
`///` doc line and type of each field), the checks in its `validate()` (`in_range`, `positive`,
...), the enum variants a field may take, and the defaults (from the built module), and writes

- ``python/src/config_docs/<Class>.txt``: the class docstring that ``help(windtrain.<Class>)``
  shows (compiled in by ``config_class!``);
- the generated block of ``python/windtrain/_windtrain.pyi``: one typed keyword per field in
  ``__new__`` and ``replace``, one typed attribute per field, so pyright and mypy flag a misspelt
  keyword or attribute.

    python python/tools/gen_config_docs.py          # rewrite both
    python python/tools/gen_config_docs.py --check  # exit 1 if either is stale (CI)
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "python/src/config_docs"
STUB = ROOT / "python/windtrain/_windtrain.pyi"
#: stubtest allowlist: the field attributes are served by `__getattr__` at run time, so stubtest
#: cannot see them; they are checked by tests/python/test_files_and_inputs.py instead.
ALLOW = ROOT / "python/tools/stubtest_allowlist.txt"
BEGIN = "# BEGIN generated configuration classes (python/tools/gen_config_docs.py)\n"
END = "# END generated configuration classes\n"

#: class name -> (Rust file, struct name, one-line summary)
CLASSES = {
    "Scenario": ("crates/windtrain-study/src/scenario.rs", "Scenario",
                 "A whole study: every stage's configuration, each a section (a dict)."),
    "WindConfig": ("crates/windtrain-wind/src/config.rs", "WindConfig",
                   "The turbulent wind field (section `wind`): spectrum, coherence, grid, mean flow."),
    "TurbineConfig": ("crates/windtrain-aero/src/config.rs", "TurbineConfig",
                      "Which rotor and how its aerodynamics run (section `turbine`)."),
    "AeroRunConfig": ("crates/windtrain-aero/src/config.rs", "AeroRunConfig",
                      "How a rotor run is stepped (section `aero`)."),
    "GearboxConfig": ("crates/windtrain-gear/src/config.rs", "GearboxConfig",
                      "The herringbone planetary stage (section `gearbox`), Table 2's values."),
    "GearSimConfig": ("crates/windtrain-gear/src/config.rs", "GearSimConfig",
                      "How the gear dynamics are integrated (section `gear_solver`)."),
    "ClimateConfig": ("crates/windtrain-campaign/src/climate.rs", "ClimateConfig",
                      "The wind climate of a campaign: IEC class, wind-speed distribution, bins."),
}

INT_TYPES = {"usize", "u64", "u32", "u16", "i64", "i32"}


def struct_fields(src: str, name: str) -> list[tuple[str, str, str]]:
    """(field, Rust type, doc) of `pub struct name { ... }`."""
    m = re.search(rf"pub struct {name} \{{\n(.*?)\n\}}", src, re.S)
    if not m:
        raise SystemExit(f"struct {name} not found")
    out, doc = [], []
    for line in m.group(1).splitlines():
        s = line.strip()
        if s.startswith("///"):
            doc.append(s[3:].strip())
        elif s.startswith("pub "):
            f = re.match(r"pub (\w+): (.+),$", s)
            if f:
                out.append((f.group(1), f.group(2), " ".join(doc)))
            doc = []
        elif not s.startswith("#"):
            doc = []
    return out


def ranges(src: str) -> dict[str, str]:
    """Allowed ranges from the `validate()` checks, by field name."""
    flat = re.sub(r"\s+", " ", src)
    out: dict[str, str] = {}
    for m in re.finditer(r'in_range\( ?"([\w.]+)", [^,]+, ([^,]+), ([^,]+), "([^"]*)" ?,? ?\)', flat):
        out.setdefault(m.group(1), f"[{m.group(2).strip()}, {m.group(3).strip()}] {m.group(4)}".strip())
    for m in re.finditer(r'in_range_usize\( ?"([\w.]+)", [^,]+, ([^,]+), ([^,)]+) ?,? ?\)', flat):
        out.setdefault(m.group(1), f"[{m.group(2).strip()}, {m.group(3).strip()}]")
    for m in re.finditer(r'positive\( ?"([\w.]+)", [^,]+, "([^"]*)"', flat):
        out.setdefault(m.group(1), f"(0, inf) {m.group(2)}".strip())
    for m in re.finditer(r'non_negative\( ?"([\w.]+)", [^,]+, "([^"]*)"', flat):
        out.setdefault(m.group(1), f"[0, inf) {m.group(2)}".strip())
    return out


def kebab(name: str) -> str:
    return re.sub(r"(?<!^)([A-Z])", r"-\1", name).lower()


def enum_values(sources: str, rust_type: str) -> str | None:
    """Allowed values of a serde enum (kebab-case names; `kind = ...` for tagged ones)."""
    m = re.search(rf"pub enum {rust_type} \{{\n(.*?)\n\}}", sources, re.S)
    if not m:
        return None
    body = m.group(1)
    names = re.findall(r"^    (\w+)\b(?: \{|,|\()", body, re.M)
    if not names:
        return None
    tagged = "{" in body
    # serde spells variants as written unless the enum says rename_all = "kebab-case".
    attrs = sources[max(0, m.start() - 300):m.start()].rsplit("\n}", 1)[-1]
    spell = kebab if 'rename_all = "kebab-case"' in attrs else (lambda n: n)
    renamed = dict(re.findall(r'#\[serde\(rename = "([^"]+)"\)\]\s*\n\s*(\w+)', body))
    renamed = {v: k for k, v in renamed.items()}
    vals = ", ".join(f'"{renamed.get(n, spell(n))}"' for n in names)
    return f"kind = one of {vals}" if tagged else f"one of {vals}"


def py_type(rust: str, default: object) -> tuple[str, str]:
    """(argument type, attribute type) in the stub."""
    if rust == "f64":
        return "_Float", "float"
    if rust in INT_TYPES:
        return "_Int", "int"
    if rust == "bool":
        return "_Bool", "bool"
    if rust == "String":
        return "str", "str"
    if rust.startswith("Vec<"):
        return "_Floats", "list[float]"
    if rust.startswith("Option<"):
        a, b = py_type(rust[7:-1], None)
        return f"{a} | None", f"{b} | None"
    if isinstance(default, str):
        return "str", "str"
    return "dict[str, Any]", "dict[str, Any]"


def py_literal(v: object) -> str:
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k!r}: {py_literal(x)}" for k, x in v.items()) + "}"
    return repr(v)


def unit_of(name: str) -> str:
    for suffix, unit in (("_n_per_m", "N/m"), ("_n_m_per_rad", "N m/rad"), ("_m_s", "m/s"),
                         ("_kg_m2", "kg m^2"), ("_kg_m3", "kg/m^3"), ("_n_m_s_per_rad", "N m s/rad"),
                         ("_n_m", "N m"), ("_rpm", "rpm"), ("_deg", "deg"), ("_rad", "rad"),
                         ("_hz", "Hz"), ("_kg", "kg"), ("_mib", "MiB"), ("_w", "W"), ("_m", "m"),
                         ("_s", "s")):
        if name.endswith(suffix):
            return unit
    return "-"


def main() -> int:
    import windtrain

    all_src = "\n".join(p.read_text() for p in ROOT.glob("crates/*/src/**/*.rs"))
    docs: dict[str, str] = {}
    stub_parts: list[str] = [BEGIN]
    allow: list[str] = ["# Generated by python/tools/gen_config_docs.py: config fields (served by __getattr__)."]
    for cls, (path, struct, summary) in CLASSES.items():
        src = (ROOT / path).read_text()
        fields = struct_fields(src, struct)
        rng = ranges(src)
        defaults = getattr(windtrain._windtrain, cls)().to_dict()
        lines = [f"{summary}", "",
                 f"{cls}(**fields): keyword-only, the paper's defaults for every field not given; a",
                 "section or tagged value may be a dict (merged onto its default). Also",
                 f"{cls}.from_dict(d), .from_toml(path), .to_dict(), .to_toml(), .replace(**fields).",
                 "", "Fields (unit; default; allowed):", ""]
        new_args, attrs = [], []
        for name, rust, doc in fields:
            d = defaults.get(name)
            allowed = rng.get(name) or enum_values(all_src, rust.removeprefix("Option<").rstrip(">"))
            meta = [f"unit {unit_of(name)}", f"default {py_literal(d)}"]
            if allowed:
                meta.append(f"allowed {allowed}")
            lines.append(f"{name}: {'; '.join(meta)}")
            lines.append(f"    {doc}")
            allow.append(f"windtrain._windtrain.{cls}.{name}")
            arg, attr = py_type(rust, d)
            new_args.append(f"        {name}: {arg} = ...,")
            attrs.append(f"    @property\n    def {name}(self) -> {attr}:\n        \"\"\"{doc} ({unit_of(name)})\"\"\"")
        if cls == "WindConfig":
            lines += ["", 'Shortcut: turbulence_class="A" (or "B", "C") for',
                      '    turbulence_level={"kind": "iec-class", "class": "A"}.']
            new_args.append("        turbulence_class: str = ...,")
        lines += ["", "numpy scalars and 1-D arrays are accepted wherever a number or a list is."]
        docs[cls] = "\n".join(lines) + "\n"
        args = "\n".join(new_args)
        stub_parts.append(f'''@final
class {cls}:
    """{summary} See help({cls}) for every field."""
    fields: ClassVar[list[str]]
    def __new__(
        cls,
        *,
{args}
    ) -> Self: ...
    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> Self: ...
    @classmethod
    def from_toml(cls, path: str | os.PathLike[str], *, overrides: list[str] | None = None) -> Self: ...
    @classmethod
    def from_toml_str(cls, text: str) -> Self: ...
    def to_dict(self) -> dict[str, Any]: ...
    def to_toml(self) -> str: ...
    def replace(
        self,
        *,
{args}
    ) -> Self: ...
    def __getitem__(self, path: str, /) -> Any: ...
    def __eq__(self, other: object, /) -> bool: ...
    def __hash__(self) -> int: ...
    def __copy__(self) -> Self: ...
    def __deepcopy__(self, memo: Any, /) -> Self: ...
    def __reduce__(self) -> tuple[Any, tuple[bytes]]: ...
    @staticmethod
    def _from_state(state: bytes) -> {cls}: ...
''' + "\n".join(attrs) + "\n\n")
    stub_parts.append(END)
    stub_text = STUB.read_text()
    a, b = stub_text.index(BEGIN), stub_text.index(END) + len(END)
    new_stub = stub_text[:a] + "".join(stub_parts) + stub_text[b:]
    check = "--check" in sys.argv
    stale = []
    for cls, text in docs.items():
        p = DOCS / f"{cls}.txt"
        if not p.exists() or p.read_text() != text:
            stale.append(str(p.relative_to(ROOT)))
            if not check:
                DOCS.mkdir(parents=True, exist_ok=True)
                p.write_text(text)
    allow_text = "\n".join(allow) + "\n"
    if not ALLOW.exists() or ALLOW.read_text() != allow_text:
        stale.append(str(ALLOW.relative_to(ROOT)))
        if not check:
            ALLOW.write_text(allow_text)
    if new_stub != stub_text:
        stale.append(str(STUB.relative_to(ROOT)))
        if not check:
            STUB.write_text(new_stub)
    if check and stale:
        print("stale (run python python/tools/gen_config_docs.py):", ", ".join(stale))
        return 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
