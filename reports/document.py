"""The report as a renderer-neutral document: sections of text, tables and figures.

:func:`reports.build.report_sections` builds one list of :class:`Section` from a
:class:`reports.build.Report`; the HTML (:func:`reports.build.render_html`) and the PDF
(:mod:`reports.pdf`) both render that list, so the two cannot drift apart in content.
Table cells are already text (numbers formatted once, by :func:`cell_text`), so a renderer
decides layout only.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any, Union

from matplotlib.figure import Figure

__all__ = ["Bullets", "FigureBlock", "Section", "TableBlock", "Text", "VERDICTS", "cell_text", "table_block"]

# The verdict strings of validation.claims.Claim.verdict(); renderers colour cells holding them.
VERDICTS = ("pass", "FAIL", "not evaluated")


def cell_text(value: Any) -> str:
    """A table cell as text: ``-`` for None and NaN, floats to 6 significant digits, else ``str``."""
    if value is None or (isinstance(value, float) and value != value):
        return "-"
    if isinstance(value, float):
        return f"{value:.6g}"
    return str(value)


@dataclass(frozen=True)
class Text:
    """A paragraph of plain text (renderers escape it)."""

    text: str


@dataclass(frozen=True)
class Bullets:
    """An unordered list of plain-text items."""

    items: tuple[str, ...]


@dataclass(frozen=True)
class TableBlock:
    """A table: header and rows of text cells, with an optional title (a sub-heading) and caption.

    Every row has as many cells as the header.
    """

    header: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]
    title: str = ""
    caption: str = ""

    def __post_init__(self) -> None:
        for row in self.rows:
            if len(row) != len(self.header):
                raise ValueError(f"row of {len(row)} cells under a header of {len(self.header)}: {row!r}")


@dataclass(frozen=True)
class FigureBlock:
    """A matplotlib figure with its title and caption, to be shown together."""

    title: str
    figure: Figure
    caption: str = ""


Block = Union[Text, Bullets, TableBlock, FigureBlock]


@dataclass
class Section:
    """A top-level section of the report: a title and its blocks, in order."""

    title: str
    blocks: list[Block] = field(default_factory=list)


def table_block(header: Sequence[Any], rows: Iterable[Sequence[Any]], title: str = "", caption: str = "") -> TableBlock:
    """A :class:`TableBlock` from any header and rows (e.g. a DataFrame's ``itertuples``), cells through :func:`cell_text`."""
    return TableBlock(tuple(str(h) for h in header), tuple(tuple(cell_text(v) for v in row) for row in rows),
                      title, caption)
