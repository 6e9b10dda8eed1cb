"""The PDF report, typeset with reportlab from the sections of :func:`reports.build.report_sections`.

Layout (A4 portrait): a title page with the verdicts at a glance (counts and the list of
claims), a table of contents, then one part per section; tables wrap every cell and
repeat their header row on each page; each figure is kept on one page with its heading
and caption; every page carries the report's name and its number in the footer, and the
sections are PDF bookmarks. Headings, claim rows and run rows are named destinations under
the anchors of :mod:`reports.document`, and the links of table cells go to them, as in
the HTML (reportlab refuses to write a link to a destination that does not exist).

Text is set in the 14 standard PDF fonts (Helvetica), which every viewer has, so no font
file is embedded and the text stays searchable and readable in uncompressed page
streams; those fonts cover the cp1252 characters only, so anything else is
transliterated (:func:`_plain`).
"""

from __future__ import annotations

import io
import unicodedata
from collections.abc import Sequence
from pathlib import Path
from xml.sax.saxutils import escape

from reportlab.lib import colors
from reportlab.lib.pagesizes import A4
from reportlab.lib.styles import ParagraphStyle
from reportlab.lib.units import mm
from reportlab.pdfbase.pdfmetrics import stringWidth
from reportlab.platypus import (
    BaseDocTemplate,
    Flowable,
    Frame,
    Image,
    KeepTogether,
    PageBreak,
    PageTemplate,
    Paragraph,
    Spacer,
    Table,
    TableStyle,
)
from reportlab.platypus.tableofcontents import TableOfContents

from reports.document import (
    VERDICTS,
    Bullets,
    Cell,
    FigureBlock,
    Inline,
    Link,
    Section,
    TableBlock,
    Text,
    cell_plain,
    figure_heading,
)

__all__ = ["FIGURE_DPI", "write_pdf"]

FIGURE_DPI = 160  # sharp in print and on screen; a figure page stays well under 1 MB
_MARGIN = 18 * mm
_FONT, _BOLD = "Helvetica", "Helvetica-Bold"
_VERDICT_COLOURS = {"pass": colors.HexColor("#d8f0d8"), "FAIL": colors.HexColor("#f6d0d0"),
                    "not evaluated": colors.HexColor("#ececec")}
_HEADER_COLOUR, _STRIPE_COLOUR, _RULE_COLOUR = colors.HexColor("#dde3ea"), colors.HexColor("#f6f7f9"), colors.HexColor("#b8bec6")
_LINK_COLOUR = "#1a4f8b"
# A column whose longest cell is longer than this is set as a full-width line under its
# row: in a column of its own it would make rows taller than a page (claim notes, errors).
_LONG_CELL_CHARS = 240
_CELL_PAD = 3  # points, each side
# A full-width line holds ~11 000 characters per page at 7 pt; longer texts (a traceback in
# a note) are set as several lines of at most this many, which a table may split between.
_DETAIL_CHUNK_CHARS = 3000


def _styles() -> dict[str, ParagraphStyle]:
    body = ParagraphStyle("body", fontName=_FONT, fontSize=9.5, leading=12.5, spaceAfter=5)
    return {
        "title": ParagraphStyle("title", parent=body, fontName=_BOLD, fontSize=22, leading=27, spaceAfter=6),
        "subtitle": ParagraphStyle("subtitle", parent=body, fontSize=13, leading=17, spaceAfter=14,
                                   textColor=colors.HexColor("#444444")),
        "h1": ParagraphStyle("h1", parent=body, fontName=_BOLD, fontSize=15, leading=19, spaceBefore=10,
                             spaceAfter=8, keepWithNext=1),
        "h2": ParagraphStyle("h2", parent=body, fontName=_BOLD, fontSize=11, leading=14, spaceBefore=9,
                             spaceAfter=4, keepWithNext=1),
        "body": body,
        "caption": ParagraphStyle("caption", parent=body, fontSize=8.5, leading=11, spaceBefore=3, spaceAfter=10,
                                  textColor=colors.HexColor("#333333")),
        "lead": ParagraphStyle("lead", parent=body, fontSize=8.5, leading=11, keepWithNext=1),
        "bullet": ParagraphStyle("bullet", parent=body, fontSize=8.5, leading=11, leftIndent=10, bulletIndent=0),
        "footer": ParagraphStyle("footer", parent=body, fontSize=7.5, textColor=colors.HexColor("#666666")),
    }


def _plain(text: str) -> str:
    """``text`` with every character outside cp1252 replaced by its ASCII decomposition, or '?'."""
    out = []
    for char in text:
        try:
            char.encode("cp1252")
        except UnicodeEncodeError:
            char = unicodedata.normalize("NFKD", char).encode("ascii", "ignore").decode("ascii") or "?"
        out.append(char)
    return "".join(out)


def _markup(text: str) -> str:
    """Plain text as Paragraph markup: transliterated, XML-escaped, line breaks kept."""
    return escape(_plain(text)).replace("\n", "<br/>")


def _link(text: str, anchor: str) -> str:
    """Paragraph markup of ``text`` linking to the destination ``anchor`` of this document."""
    return f'<a href="#{escape(anchor)}" color="{_LINK_COLOUR}">{_markup(text)}</a>'


def _cell_markup(cell: Cell) -> str:
    """A table cell as Paragraph markup: its text, its links as links."""
    if isinstance(cell, str):
        return _markup(cell)
    return "".join(_markup(part) if isinstance(part, str) else _link(part.text, part.anchor) for part in cell.parts)


def _destination(anchor: str) -> str:
    """Paragraph markup that makes ``anchor`` a named destination where it is drawn."""
    return f'<a name="{escape(anchor)}"/>'


class _Heading(Paragraph):
    """A heading that becomes a table-of-contents entry and a bookmark at ``level`` (0 or 1)."""

    def __init__(self, text: str, style: ParagraphStyle, level: int, key: str) -> None:
        super().__init__(_markup(text), style)
        self.toc_text, self.toc_level, self.toc_key = _plain(text), level, key


class _ReportDoc(BaseDocTemplate):
    """A4 portrait, one frame; headings report themselves to the TOC and the outline."""

    def __init__(self, target: io.BytesIO, footer: str, **kwargs) -> None:
        super().__init__(target, pagesize=A4, leftMargin=_MARGIN, rightMargin=_MARGIN, topMargin=_MARGIN,
                         bottomMargin=_MARGIN + 4 * mm, **kwargs)
        self._footer = _plain(footer)
        frame = Frame(self.leftMargin, self.bottomMargin, self.width, self.height, id="body",
                      leftPadding=0, rightPadding=0, topPadding=0, bottomPadding=0)
        self.addPageTemplates([PageTemplate("page", [frame], onPage=self._draw_footer)])

    def _draw_footer(self, canvas, doc) -> None:
        canvas.saveState()
        canvas.setFont(_FONT, 7.5)
        canvas.setFillColor(colors.HexColor("#666666"))
        y = _MARGIN - 2 * mm
        canvas.drawString(self.leftMargin, y, self._footer)
        canvas.drawRightString(self.leftMargin + self.width, y, f"page {doc.page}")
        canvas.setStrokeColor(_RULE_COLOUR)
        canvas.setLineWidth(0.4)
        canvas.line(self.leftMargin, y + 3.5 * mm, self.leftMargin + self.width, y + 3.5 * mm)
        canvas.restoreState()

    def afterFlowable(self, flowable: Flowable) -> None:
        if isinstance(flowable, _Heading):
            self.canv.bookmarkPage(flowable.toc_key)
            self.canv.addOutlineEntry(flowable.toc_text, flowable.toc_key, level=flowable.toc_level,
                                      closed=flowable.toc_level > 0)
            self.notify("TOCEntry", (flowable.toc_level, flowable.toc_text, self.page, flowable.toc_key))


# --- tables ---------------------------------------------------------------------------


def _measure(text: str, font: str, size: float) -> float:
    """Width (points) of ``text`` set in ``font`` at ``size``, with 1 pt slack: Paragraph wraps at the exact width."""
    return stringWidth(_plain(text), font, size) + 1.0


def _least_width(title: str, cells: Sequence[str], width: float, size: float) -> float:
    """The width (points) a column needs to hold its longest word whole, at most 0.22 ``width`` (longer words are split)."""
    longest_word = max([_measure(w, _BOLD, size) for w in title.split() or [""]]
                       + [_measure(w, _FONT, size) for c in cells for w in c.split() or [""]])
    return min(longest_word, 0.22 * width) + 2 * _CELL_PAD


def _column_widths(header: Sequence[str], rows: Sequence[Sequence[str]], width: float, size: float) -> list[float]:
    """Widths (points) summing to at most ``width``: each column's natural width when all fit,
    else its longest word plus a share of the rest in proportion to how much more it wants."""
    def measure(text: str, font: str) -> float:
        return _measure(text, font, size)

    natural, least, mean = [], [], []
    for column, title in enumerate(header):
        cells = [row[column] for row in rows]
        longest_line = max([measure(title, _BOLD)] + [measure(c, _FONT) for c in cells])
        natural.append(min(longest_line, 0.5 * width) + 2 * _CELL_PAD)
        least.append(_least_width(title, cells, width, size))
        mean.append(sum(measure(c, _FONT) for c in cells) / max(len(cells), 1) + 1.0)
    if sum(natural) <= width:
        return natural
    if sum(least) >= width:
        return [width * w / sum(least) for w in least]
    # Share the room left above the longest words in proportion to each column's mean text
    # width (the columns with the most text get the most room), none beyond its natural width.
    widths, spare = list(least), width - sum(least)
    open_ = [c for c in range(len(header)) if natural[c] - widths[c] > 0.5]
    while spare > 0.5 and open_:
        total = sum(mean[c] for c in open_)
        for c in open_:
            extra = min(spare * mean[c] / total, natural[c] - widths[c])
            widths[c] += extra
        spare = width - sum(widths)
        open_ = [c for c in open_ if natural[c] - widths[c] > 0.5]
    return widths


class _SpannedText(Flowable):
    """A paragraph wrapped at a fixed width, for a cell spanning the whole table row.

    reportlab sizes a spanned cell by the width of its first column, which would make a
    full-width line as tall as if it were set in that one column.
    """

    def __init__(self, paragraph: Paragraph, width: float) -> None:
        super().__init__()
        self.paragraph, self.span_width = paragraph, width

    def wrap(self, available_width: float, available_height: float) -> tuple[float, float]:
        _, height = self.paragraph.wrap(self.span_width, available_height)
        return available_width, height

    def draw(self) -> None:
        self.paragraph.drawOn(self.canv, 0, 0)


def _chunks(text: str, size: int) -> list[str]:
    """``text`` cut at spaces into pieces of at most ``size`` characters (a longer word is cut), nothing dropped."""
    pieces = []
    while len(text) > size:
        cut = text.rfind(" ", 0, size + 1)
        cut = size if cut <= 0 else cut
        pieces.append(text[:cut])
        text = text[cut:].lstrip(" ")
    return pieces + [text]


def _line_columns(header: Sequence[str], texts: Sequence[Sequence[str]], width: float, size: float) -> list[int]:
    """The columns to set as full-width lines under each row, in header order.

    Those with a cell over :data:`_LONG_CELL_CHARS` characters; then, while the longest
    words of the columns left do not fit side by side in ``width`` (they would be split)
    and more than two are left, the one with the most text. None when the long cells alone
    would leave fewer than two columns.
    """
    columns = range(len(header))
    lines = {c for c in columns if max((len(r[c]) for r in texts), default=0) > _LONG_CELL_CHARS}
    if len(header) - len(lines) < 2:
        return []
    while True:
        left = [c for c in columns if c not in lines]
        if len(left) <= 2 or sum(_least_width(header[c], [r[c] for r in texts], width, size) for c in left) <= width:
            return sorted(lines)
        lines.add(max(left, key=lambda c: sum(len(r[c]) for r in texts)))


def _table(block: TableBlock, width: float, styles: dict[str, ParagraphStyle]) -> Table:
    """A wrapped table: Paragraph cells, header repeated on every page, verdict cells coloured.

    The columns of :func:`_line_columns` become one full-width line under each row,
    labelled with the column name.
    """
    columns = len(block.header)
    size = 8.0 if columns <= 4 else 7.0
    cell = ParagraphStyle("cell", fontName=_FONT, fontSize=size, leading=size * 1.22)
    head = ParagraphStyle("head", parent=cell, fontName=_BOLD)
    texts = [[cell_plain(c) for c in row] for row in block.rows]  # what is measured and shown
    long_columns = _line_columns(block.header, texts, width, size)
    keep = [c for c in range(columns) if c not in long_columns]
    header = [block.header[c] for c in keep]
    rows = [[row[c] for c in keep] for row in texts]
    widths = _column_widths(header, rows, width, size)
    if long_columns:  # the full-width lines take the frame's width: stretch the columns to it
        widths = [w * width / sum(widths) for w in widths]

    data = [[Paragraph(_markup(h), head) for h in header]]
    style = [("GRID", (0, 0), (-1, -1), 0.35, _RULE_COLOUR), ("BACKGROUND", (0, 0), (-1, 0), _HEADER_COLOUR),
             ("VALIGN", (0, 0), (-1, -1), "TOP"),
             ("LEFTPADDING", (0, 0), (-1, -1), _CELL_PAD), ("RIGHTPADDING", (0, 0), (-1, -1), _CELL_PAD),
             ("TOPPADDING", (0, 0), (-1, -1), 1.5), ("BOTTOMPADDING", (0, 0), (-1, -1), 2)]
    for number, (full, row) in enumerate(zip(block.rows, rows)):
        first = len(data)
        markup = [_cell_markup(full[c]) for c in keep]
        if block.row_anchors:  # the row's destination, at its first cell
            markup[0] = _destination(block.row_anchors[number]) + markup[0]
        data.append([Paragraph(text, cell) for text in markup])
        for column, text in enumerate(row):
            if text in VERDICTS:
                style.append(("BACKGROUND", (column, first), (column, first), _VERDICT_COLOURS[text]))
        for c in long_columns:
            if cell_plain(full[c]) in ("", "-"):
                continue
            # a cell with links is set whole; plain text is cut into pieces a page can hold
            pieces = ([_cell_markup(full[c])] if not isinstance(full[c], str)
                      else [_markup(text) for text in _chunks(full[c], _DETAIL_CHUNK_CHARS)])
            for part, text in enumerate(pieces):
                label = f"<b>{_markup(block.header[c])}:</b> " if part == 0 else ""
                line = _SpannedText(Paragraph(label + text, cell), sum(widths) - 2 * _CELL_PAD)
                data.append([line] + [""] * (len(keep) - 1))
                style.append(("SPAN", (0, len(data) - 1), (-1, len(data) - 1)))
        if number % 2:  # stripes mark which detail line belongs to which row
            style.append(("BACKGROUND", (0, first), (-1, len(data) - 1), _STRIPE_COLOUR))
            for column, text in enumerate(row):  # the verdict colour wins over the stripe
                if text in VERDICTS:
                    style.append(("BACKGROUND", (column, first), (column, first), _VERDICT_COLOURS[text]))
    table = Table(data, colWidths=widths, repeatRows=1, hAlign="LEFT")
    table.setStyle(TableStyle(style))
    return table


# --- figures --------------------------------------------------------------------------


def _figure(block: FigureBlock, number: int, width: float, height: float,
            styles: dict[str, ParagraphStyle]) -> KeepTogether:
    """Heading, image and caption of one figure, kept on one page; the image fits ``width``
    and leaves a third of the page height for the heading and the caption."""
    buffer = io.BytesIO()
    block.figure.savefig(buffer, format="png", dpi=FIGURE_DPI)
    buffer.seek(0)
    fig_w, fig_h = block.figure.get_size_inches()
    scale = min(width / (fig_w * 72), (0.66 * height) / (fig_h * 72), 1.0)
    image = Image(buffer, width=fig_w * 72 * scale, height=fig_h * 72 * scale)
    image.hAlign = "CENTER"
    parts: list[Flowable] = [_Heading(figure_heading(number, block.title), styles["h2"], 1, block.anchor), image]
    if block.caption:
        parts.append(Paragraph(f"<b>Figure {number}.</b> {_markup(block.caption)}", styles["caption"]))
    return KeepTogether(parts)


# --- document -------------------------------------------------------------------------


def _title_page(title: str, subtitle: str, facts: Sequence[tuple[str, str]], claims: Sequence,
                claim_anchors: Sequence[str], width: float, styles: dict[str, ParagraphStyle]) -> list[Flowable]:
    story: list[Flowable] = [Spacer(1, 10 * mm), Paragraph(_markup(title), styles["title"]),
                             Paragraph(_markup(subtitle), styles["subtitle"])]
    if facts:
        story.append(_facts_table(facts))
    verdicts = [c.verdict() for c in claims]
    counts = TableBlock(tuple(VERDICTS) + ("claims",), ((*(str(verdicts.count(v)) for v in VERDICTS),
                                                         str(len(verdicts))),))
    story += [Spacer(1, 6 * mm), Paragraph("Verdicts at a glance", styles["h2"])]
    story.append(_counts_table(counts, styles))
    story += [Spacer(1, 4 * mm), Paragraph("Claims", styles["h2"])]
    if claims:
        if claim_anchors and len(claim_anchors) != len(claims):
            raise ValueError(f"{len(claim_anchors)} claim anchors for {len(claims)} claims")
        names = ([Inline((Link(c.name, name),)) for c, name in zip(claims, claim_anchors)] if claim_anchors
                 else [c.name for c in claims])
        listing = TableBlock(("#", "verdict", "claim"),
                             tuple((str(i), c.verdict(), name) for i, (c, name) in enumerate(zip(claims, names), start=1)))
        story.append(_table(listing, width, styles))
        story.append(Paragraph("Statements, measured values, references, tolerances and notes: section "
                               "Claims.", styles["caption"]))
    else:
        story.append(Paragraph("No claim was evaluated.", styles["body"]))
    return story


def _facts_table(facts: Sequence[tuple[str, str]]) -> Table:
    """(item, value) lines as a borderless two-column table, items in bold."""
    item = ParagraphStyle("item", fontName=_BOLD, fontSize=9, leading=11.5)
    value = ParagraphStyle("value", fontName=_FONT, fontSize=9, leading=11.5)
    table = Table([[Paragraph(_markup(k), item), Paragraph(_markup(v), value)] for k, v in facts],
                  colWidths=[32 * mm, 120 * mm], hAlign="LEFT")
    table.setStyle(TableStyle([("VALIGN", (0, 0), (-1, -1), "TOP"), ("LEFTPADDING", (0, 0), (-1, -1), 0),
                               ("TOPPADDING", (0, 0), (-1, -1), 1), ("BOTTOMPADDING", (0, 0), (-1, -1), 1)]))
    return table


def _counts_table(block: TableBlock, styles: dict[str, ParagraphStyle]) -> Table:
    """The verdict counts as large coloured cells under their verdicts."""
    number = ParagraphStyle("count", fontName=_BOLD, fontSize=16, leading=19, alignment=1)
    label = ParagraphStyle("label", fontName=_FONT, fontSize=8.5, leading=10, alignment=1)
    data = [[Paragraph(_markup(h), label) for h in block.header], [Paragraph(v, number) for v in block.rows[0]]]
    style = [("GRID", (0, 0), (-1, -1), 0.35, _RULE_COLOUR), ("VALIGN", (0, 0), (-1, -1), "MIDDLE"),
             ("TOPPADDING", (0, 1), (-1, 1), 5), ("BOTTOMPADDING", (0, 1), (-1, 1), 6)]
    for column, verdict in enumerate(block.header):
        if verdict in _VERDICT_COLOURS:
            style.append(("BACKGROUND", (column, 0), (column, -1), _VERDICT_COLOURS[verdict]))
    table = Table(data, colWidths=[32 * mm] * len(block.header), hAlign="LEFT")
    table.setStyle(TableStyle(style))
    return table


def _section_story(sections: Sequence[Section], width: float, height: float,
                   styles: dict[str, ParagraphStyle]) -> list[Flowable]:
    story: list[Flowable] = []
    figure_number = 0
    for s_index, section in enumerate(sections):
        if s_index and section.title in ("Figures", "Runs", "Provenance"):
            story.append(PageBreak())  # long parts start on a page of their own
        story.append(_Heading(section.title, styles["h1"], 0, section.anchor))
        for block in section.blocks:
            if isinstance(block, Text):
                story.append(Paragraph(_markup(block.text), styles["lead"]))
            elif isinstance(block, Bullets):
                story += [Paragraph(_markup(item), styles["bullet"], bulletText="\u2022") for item in block.items]
            elif isinstance(block, TableBlock):
                if block.title:
                    story.append(_Heading(block.title, styles["h2"], 1, block.anchor))
                if block.caption:
                    story.append(Paragraph(_markup(block.caption), styles["lead"]))
                story += [_table(block, width, styles), Spacer(1, 4 * mm)]
            elif isinstance(block, FigureBlock):
                figure_number += 1
                story.append(_figure(block, figure_number, width, height, styles))
            else:
                raise TypeError(f"not a report block: {block!r}")
    return story


def write_pdf(path: Path, sections: Sequence[Section], *, title: str, subtitle: str,
              facts: Sequence[tuple[str, str]] = (), claims: Sequence = (), claim_anchors: Sequence[str] = (),
              compress: bool = True) -> None:
    """Typeset ``sections`` into the PDF at ``path``.

    ``title`` and ``subtitle`` head the title page, ``facts`` are (item, value) lines under
    them, ``claims`` are objects with ``name`` and ``verdict()`` (:class:`validation.claims.Claim`)
    counted and listed there; ``claim_anchors``, none or one per claim, make each name a link
    to that anchor of ``sections`` (its row in the claims table). ``compress=False`` writes
    uncompressed page streams.
    Two passes (reportlab's ``multiBuild``) put the page numbers into the table of contents.
    A document that cannot be typeset (a link to an anchor that no block defines raises
    reportlab's ValueError naming it) writes nothing: it is built in memory, then written.
    """
    buffer = io.BytesIO()
    doc = _ReportDoc(buffer, footer=f"{title}, {subtitle}", title=_plain(f"{title} ({subtitle})"),
                     author="mpbed-vv", creator="mpbed-vv reports.pdf (reportlab)",
                     subject="verification and validation of creeping flow in micro-packed beds",
                     pageCompression=1 if compress else 0)
    styles = _styles()
    contents = TableOfContents()
    contents.levelStyles = [
        ParagraphStyle("toc0", fontName=_BOLD, fontSize=10, leading=14, leftIndent=0, firstLineIndent=0,
                       spaceBefore=4),
        ParagraphStyle("toc1", fontName=_FONT, fontSize=8.5, leading=11, leftIndent=14, firstLineIndent=0),
    ]
    story = _title_page(title, subtitle, facts, claims, claim_anchors, doc.width, styles)
    story += [PageBreak(), Paragraph("Contents", styles["h1"]), contents, PageBreak()]
    story += _section_story(sections, doc.width, doc.height, styles)
    doc.multiBuild(story)
    Path(path).write_bytes(buffer.getvalue())
