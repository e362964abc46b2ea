"""Every number of every case schema has a physical range with its reason; messages stay one short line."""

import types
import typing
from typing import Annotated

import pytest
from pydantic import BaseModel, ValidationError

from exu_synchro.cases import SCHEMAS, CaseError, parse_case
from exu_synchro.cases.base import MAX_ECHO, CaseModel, echo, one_line
from exu_synchro.cases.limits import Range, bounded, limits_of


def _unbounded(annotation, metadata, path):
    """Paths of the numbers below ``annotation`` that carry no :class:`Range`."""
    if any(isinstance(item, Range) for item in metadata):
        return
    origin = typing.get_origin(annotation)
    if origin is Annotated:
        yield from _unbounded(typing.get_args(annotation)[0], annotation.__metadata__, path)
    elif isinstance(annotation, type) and issubclass(annotation, BaseModel):
        for name, info in annotation.model_fields.items():
            yield from _unbounded(info.annotation, info.metadata, f"{path}.{name}" if path else name)
    elif annotation in (int, float):
        yield path
    elif origin in (list, typing.Union, types.UnionType):
        for argument in typing.get_args(annotation):
            yield from _unbounded(argument, (), path)


@pytest.mark.parametrize("kind", sorted(SCHEMAS))
def test_every_number_of_every_schema_has_a_range_with_a_reason(kind):
    assert list(_unbounded(SCHEMAS[kind], (), "")) == []


def test_the_walk_finds_a_number_without_a_range():
    class Loose(CaseModel):
        bounded_value: bounded(0.0, 1.0, "", "a ratio")
        loose: float
        loose_items: list[int]

    assert list(_unbounded(Loose, (), "")) == ["loose", "loose_items"]


def test_a_range_prints_its_ends_and_unit_and_refuses_outside():
    limits = Range(0.0, 1.0, "", "a fraction of the pitch", high_open=True)
    assert str(limits) == "[0, 1)"
    assert str(Range(1.0, 500.0, "GPa", "why")) == "[1, 500] GPa"
    assert limits.contains(0.0) and limits.contains(0.999) and not limits.contains(1.0)
    assert not Range(0.0, 1.0, "", "why", low_open=True).contains(0.0)
    with pytest.raises(ValueError, match=r"must be within \[0, 1\): a fraction of the pitch"):
        limits(1.0)
    assert limits_of(bounded(1.0, 2.0, "mm", "why")) == Range(1.0, 2.0, "mm", "why")
    assert limits_of(float) is None


def test_a_bounded_number_is_strict_and_finite():
    class Section(CaseModel):
        length_mm: bounded(1.0, 50.0, "mm", "a length")
        count: bounded(1, 10, "", "a count", integer=True)

    assert Section(length_mm=2, count=3).length_mm == 2.0  # an integer is a number
    for bad in ({"length_mm": True}, {"length_mm": "2"}, {"length_mm": float("nan")}, {"length_mm": float("inf")}):
        with pytest.raises(ValidationError):
            Section(**{"count": 3, **bad})
    for bad in (True, 3.0, "3"):
        with pytest.raises(ValidationError):
            Section(length_mm=2.0, count=bad)


def test_an_echo_is_one_short_line():
    assert echo("two\nlines") == "'two\\nlines'"
    assert echo(0.00021) == "0.00021"
    long = echo("x" * 10_000_000)
    assert len(long) <= MAX_ECHO and "..." in long
    assert len(echo(list(range(100_000)))) <= MAX_ECHO
    assert one_line("a\x1b[31mb\u202ec", 80) == "a\\x1b[31mb\\u202ec"


def test_a_case_error_is_one_line_per_problem_whatever_it_is_given():
    error = CaseError("dir/\nfile.toml", [("cone.bad\nkey", "reason\rwith\x00controls"), ("x" * 500, "y" * 5000)])
    lines = str(error).splitlines()
    assert len(lines) == 2
    assert lines[0] == "dir/\\nfile.toml: cone.bad\\nkey: reason\\rwith\\x00controls"
    assert all(len(line) < 500 for line in lines)
    assert error.problems[0] == ("cone.bad\\nkey", "reason\\rwith\\x00controls")


def test_parse_case_refuses_data_that_is_not_a_table():
    with pytest.raises(CaseError, match=r"<case>: \(top level\): a case must be a table of keys"):
        parse_case([1.0, 2.0])
