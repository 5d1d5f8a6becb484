"""Every public function and class of bikelib has a complete numpydoc docstring.

numpydoc's own validator (``numpydoc.validate``) checks each public object
(the names in each module's ``__all__``, and the public methods and
properties of its classes). The checks enforced are those of CONTRIBUTING.md:

- GL08: a docstring exists;
- PR01, PR02, PR07: every parameter is documented, with a description, and
  no unknown one is;
- RT01, RT03: what a function returns is documented (a Returns section);
- YD01: what a generator yields is documented;
- EX01: an Examples section (its doctests run in ``make check``).

Records (NamedTuples, dataclasses) and protocols are not checked for PR01
and PR02: their fields are documented instead, each exactly once, either by
its own docstring under the field (as autodoc shows it) or in the class's
Parameters or Attributes section.

Not enforced: the types in the Parameters section (PR04; the types live in
the signatures, ``autodoc_typehints: signature``), See Also (SA01), the
extended summary (ES01) and the mood of the summary (SS05). The key of the
exercises (``answers/``, outside the package) is not API and not checked here.
"""

import dataclasses
import importlib
import inspect
import pkgutil

import pytest
from numpydoc.docscrape import NumpyDocString
from numpydoc.validate import validate
from sphinx.pycode import ModuleAnalyzer

import bikelib

ENFORCED = {"GL08", "PR01", "PR02", "PR07", "RT01", "RT03", "YD01", "EX01"}


def public_objects() -> list[str]:
    """Qualified names of the public functions, classes, methods and properties of bikelib."""
    names = []
    for info in pkgutil.walk_packages(bikelib.__path__, "bikelib."):
        module = importlib.import_module(info.name)
        for name in getattr(module, "__all__", []):
            obj = getattr(module, name)
            if getattr(obj, "__module__", None) != module.__name__:
                continue  # re-exported, or data
            if inspect.isfunction(obj):
                names.append(f"{info.name}.{name}")
            elif inspect.isclass(obj):
                names.append(f"{info.name}.{name}")
                names += [
                    f"{info.name}.{name}.{member}"
                    for member, value in vars(obj).items()
                    if not member.startswith("_")
                    and (
                        inspect.isfunction(value) or isinstance(value, (classmethod, staticmethod, property))
                    )
                    and member not in getattr(obj, "_fields", ())  # a NamedTuple's fields are data
                ]
    return sorted(names)


def test_the_walk_finds_the_library():
    names = public_objects()
    assert len(names) > 150
    assert {"bikelib.model.eigenvalues", "bikelib.parameters.BenchmarkParameters.from_dict"} <= set(names)


def _object(name: str) -> object:
    """The object of a qualified name found by :func:`public_objects`."""
    module, _, rest = name.partition(".")
    while True:
        head, _, tail = rest.partition(".")
        try:
            obj = importlib.import_module(f"{module}.{head}")
        except ModuleNotFoundError:
            break
        module, rest = f"{module}.{head}", tail
    obj = importlib.import_module(module)
    for part in rest.split("."):
        obj = getattr(obj, part)
    return obj


def _is_record(obj: object) -> bool:
    return inspect.isclass(obj) and (
        hasattr(obj, "_fields") or dataclasses.is_dataclass(obj) or getattr(obj, "_is_protocol", False)
    )


def field_documentation(cls: type) -> dict[str, int]:
    """How many times each field of a record is documented: own docstring, Parameters, Attributes."""
    fields = cls._fields if hasattr(cls, "_fields") else [f.name for f in dataclasses.fields(cls)]
    own = ModuleAnalyzer.for_module(cls.__module__).find_attr_docs()
    doc = NumpyDocString(inspect.getdoc(cls) or "")
    listed = [n.strip() for item in doc["Parameters"] + doc["Attributes"] for n in item.name.split(",")]
    return {f: ((cls.__qualname__, f) in own) + listed.count(f) for f in fields}


RECORDS = [
    n for n in public_objects() if _is_record(_object(n)) and not getattr(_object(n), "_is_protocol", False)
]


def test_the_records_are_found():
    assert {"bikelib.stable_speeds.StableSpeedRange", "bikelib.nonlinear.simulation.Simulation"} <= set(
        RECORDS
    )


@pytest.mark.parametrize("name", RECORDS)
def test_every_field_of_a_record_is_documented_once(name):
    counts = field_documentation(_object(name))
    assert {f: n for f, n in counts.items() if n != 1} == {}, f"{name}: fields documented 0 or 2+ times"


@pytest.mark.parametrize("name", public_objects())
def test_docstring_is_complete(name):
    enforced = ENFORCED
    if _is_record(_object(name)):
        enforced = enforced - {"PR01", "PR02"}  # fields: see test_every_field_of_a_record_is_documented_once
    errors = [f"{code}: {message}" for code, message in validate(name)["errors"] if code in enforced]
    assert not errors, f"{name}:\n" + "\n".join(errors)
