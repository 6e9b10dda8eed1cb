"""The HTML report: one self-contained page from the sections of :func:`reports.build.report_sections`.

The page holds everything: figures inline as base64 PNG, the style in the head, no external
file or script.  Headings, claim rows and run rows carry the anchors of
:mod:`reports.document` as ids, and the links of table cells go to them, as in the PDF
(:mod:`reports.pdf`); verdict cells are coloured.
"""

from __future__ import annotations

import base64
import html
import io
from collections.abc import Sequence

from matplotlib.figure import Figure

from reports.document import Bullets, FigureBlock, Section, TableBlock, Text, cell_plain, figure_heading, outline


def _png(fig: Figure) -> str:
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=110)
    return base64.b64encode(buffer.getvalue()).decode("ascii")


def _html_cell(cell) -> str:
    """A table cell as HTML: text escaped, links as ``<a href="#anchor">``."""
    if isinstance(cell, str):
        return html.escape(cell)
    return "".join(html.escape(part) if isinstance(part, str)
                   else f'<a href="#{html.escape(part.anchor)}">{html.escape(part.text)}</a>' for part in cell.parts)


def _html_table(block: TableBlock) -> str:
    """The table as HTML: verdict cells coloured, each row with its anchor as id where the block gives one."""
    head = "".join(f"<th>{html.escape(h)}</th>" for h in block.header)
    body = []
    for number, row in enumerate(block.rows):
        cells = []
        for cell in row:
            css = {"pass": "pass", "FAIL": "fail", "not evaluated": "na"}.get(cell_plain(cell), "")
            cells.append(f'<td class="{css}">{_html_cell(cell)}</td>' if css else f"<td>{_html_cell(cell)}</td>")
        row_id = f' id="{html.escape(block.row_anchors[number])}"' if block.row_anchors else ""
        body.append(f"<tr{row_id}>" + "".join(cells) + "</tr>")
    return f"<table><thead><tr>{head}</tr></thead><tbody>{''.join(body)}</tbody></table>"


_STYLE = """
body { font-family: sans-serif; max-width: 70em; margin: 2em auto; color: #222; }
table { border-collapse: collapse; margin: 1em 0; font-size: 0.85em; }
th, td { border: 1px solid #bbb; padding: 0.25em 0.5em; text-align: left; vertical-align: top; }
th { background: #eee; } td.pass { background: #d8f0d8; } td.fail { background: #f6d0d0; }
td.na { background: #f0f0f0; color: #666; } img { max-width: 100%; }
tr:target { outline: 2px solid #1a4f8b; } nav ul { margin: 0.2em 0; } nav li { margin: 0.1em 0; }
"""


def _html_block(block, figure_number: int) -> list[str]:
    """The HTML of one block; ``figure_number`` is the number of the figure, if ``block`` is one."""
    if isinstance(block, Text):
        return [f"<p>{html.escape(block.text)}</p>"]
    if isinstance(block, Bullets):
        return ["<ul>" + "".join(f"<li>{html.escape(item)}</li>" for item in block.items) + "</ul>"]
    if isinstance(block, TableBlock):
        parts = [f'<h3 id="{html.escape(block.anchor)}">{html.escape(block.title)}</h3>'] if block.title else []
        if block.caption:
            parts.append(f"<p>{html.escape(block.caption)}</p>")
        return parts + [_html_table(block)]
    if isinstance(block, FigureBlock):
        heading = html.escape(figure_heading(figure_number, block.title))
        return [f'<figure id="{html.escape(block.anchor)}">'
                f"<img alt='{html.escape(block.title)}' src='data:image/png;base64,{_png(block.figure)}'>"
                f"<figcaption><b>{heading}</b>. {html.escape(block.caption)}</figcaption></figure>"]
    raise TypeError(f"not a report block: {block!r}")


def _html_contents(sections: Sequence[Section]) -> str:
    """The contents (:func:`reports.document.outline`) as nested lists of links, in a collapsible ``nav``."""
    parts, depth = ['<nav id="contents"><details open><summary><b>Contents</b></summary>'], -1
    for entry in outline(sections):
        if entry.level > depth:
            parts += ["<ul>"] * (entry.level - depth)
        else:
            parts += ["</li>" + "</ul></li>" * (depth - entry.level)]
        parts.append(f'<li><a href="#{html.escape(entry.anchor)}">{html.escape(entry.text)}</a>')
        depth = entry.level
    parts += ["</li></ul>" * (depth + 1), "</details></nav>"]
    return "".join(parts)


def render_html(sections: Sequence[Section], title: str, heading: str, summary: str) -> str:
    """The page: ``title`` in the head, ``heading`` and the line ``summary`` above the contents, then the sections.

    Figures are numbered through the page, as :func:`reports.document.outline` and the PDF number them.

    >>> from reports.document import Section, Text
    >>> page = render_html([Section("Claims", [Text("none <yet>")])], "a report", "A report", "0 runs")
    >>> page.startswith("<!DOCTYPE html>"), "<p>none &lt;yet&gt;</p>" in page, 'href="#' in page
    (True, True, True)
    """
    parts = [
        "<!DOCTYPE html><html><head><meta charset='utf-8'>",
        f"<title>{html.escape(title)}</title>",
        f"<style>{_STYLE}</style></head><body>",
        f"<h1>{html.escape(heading)}</h1>",
        f"<p>{html.escape(summary)}</p>",
        _html_contents(sections),
    ]
    figure_number = 0
    for section in sections:
        parts.append(f'<section id="{html.escape(section.anchor)}"><h2>{html.escape(section.title)}</h2>')
        for block in section.blocks:
            if isinstance(block, FigureBlock):
                figure_number += 1
            parts += _html_block(block, figure_number)
        parts.append("</section>")
    parts.append("</body></html>")
    return "\n".join(parts)
