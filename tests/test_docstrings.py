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

Not enforced: the types in the Parameters section (PR04; the types live in
the signatures, ``autodoc_typehints: signature``), See Also (SA01), the
extended summary (ES01) and the mood of the summary (SS05). The answers of
the exercises (``bikelib.exercises.<part>``) are not API: one line says what
each computes, with its unit and a doctest that gives nothing away, so they
need no Returns or Examples section.
"""

import importlib
import inspect
import pkgutil

import pytest
from numpydoc.validate import validate

import bikelib

ENFORCED = {"GL08", "PR01", "PR02", "PR07", "RT01", "RT03", "YD01", "EX01"}
ANSWER_MODULES = {
    f"bikelib.exercises.{part}" for part in ("modelling", "stability", "control", "nonlinear", "balance")
}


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


@pytest.mark.parametrize("name", public_objects())
def test_docstring_is_complete(name):
    enforced = ENFORCED - {"RT01", "EX01"} if name.rsplit(".", 1)[0] in ANSWER_MODULES else ENFORCED
    errors = [f"{code}: {message}" for code, message in validate(name)["errors"] if code in enforced]
    assert not errors, f"{name}:\n" + "\n".join(errors)
