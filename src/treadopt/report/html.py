"""Self-contained HTML reports.

A report is a list of sections, each with prose, tables and figures. Figures
are embedded as base64 PNG data URIs so the single ``.html`` file can be
mailed or archived without its folder.
"""

from __future__ import annotations

import base64
import html
import io
import os
from dataclasses import dataclass, field
from pathlib import Path

from treadopt._atomic import atomic_write_text

__all__ = ["Figure", "Table", "Section", "render_html", "write_html", "figure_from_matplotlib"]


@dataclass(frozen=True)
class Figure:
    """A PNG image with its caption."""

    png: bytes
    caption: str
    name: str = ""


@dataclass(frozen=True)
class Table:
    """A table of already formatted cells; the first row is the header."""

    rows: list[list[str]]
    caption: str = ""


@dataclass
class Section:
    """One report section: a heading, paragraphs, tables and figures in order."""

    title: str
    paragraphs: list[str] = field(default_factory=list)
    tables: list[Table] = field(default_factory=list)
    figures: list[Figure] = field(default_factory=list)


def figure_from_matplotlib(fig, caption: str, name: str = "", dpi: int = 110) -> Figure:
    """Render a matplotlib figure to PNG bytes and close it."""
    import matplotlib.pyplot as plt

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, bbox_inches="tight")
    plt.close(fig)
    return Figure(png=buf.getvalue(), caption=caption, name=name)


_CSS = """
body{font-family:system-ui,-apple-system,Segoe UI,Roboto,sans-serif;max-width:1100px;margin:2em auto;
padding:0 1em;color:#1b1b1b;line-height:1.45}
h1{border-bottom:2px solid #345;padding-bottom:.2em}
h2{margin-top:2em;color:#234}
table{border-collapse:collapse;margin:1em 0;font-size:.92em}
th,td{border:1px solid #bbb;padding:.3em .6em;text-align:right}
th{background:#eef2f6}
td:first-child,th:first-child{text-align:left}
figure{margin:1.2em 0}
figure img{max-width:100%;border:1px solid #ddd}
figcaption{font-size:.9em;color:#444}
.caption{font-size:.9em;color:#444;margin-top:-.6em}
nav ul{columns:2}
"""


def _anchor(i: int) -> str:
    return f"sec{i + 1}"


def render_html(title: str, sections: list[Section], intro: str = "") -> str:
    """Return the report as one HTML string."""
    out = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        f"<title>{html.escape(title)}</title>",
        f"<style>{_CSS}</style></head><body>",
        f"<h1>{html.escape(title)}</h1>",
    ]
    if intro:
        out.append(f"<p>{html.escape(intro)}</p>")
    out.append("<nav><ul>")
    for i, sec in enumerate(sections):
        out.append(f'<li><a href="#{_anchor(i)}">{html.escape(sec.title)}</a></li>')
    out.append("</ul></nav>")
    for i, sec in enumerate(sections):
        out.append(f'<section id="{_anchor(i)}"><h2>{html.escape(sec.title)}</h2>')
        for para in sec.paragraphs:
            out.append(f"<p>{html.escape(para)}</p>")
        for tab in sec.tables:
            out.append("<table>")
            for r, row in enumerate(tab.rows):
                cell = "th" if r == 0 else "td"
                cells = "".join(f"<{cell}>{html.escape(str(c))}</{cell}>" for c in row)
                out.append(f"<tr>{cells}</tr>")
            out.append("</table>")
            if tab.caption:
                out.append(f'<p class="caption">{html.escape(tab.caption)}</p>')
        for figure in sec.figures:
            data = base64.b64encode(figure.png).decode("ascii")
            alt = html.escape(figure.name or figure.caption)
            out.append(
                f'<figure><img alt="{alt}" src="data:image/png;base64,{data}">'
                f"<figcaption>{html.escape(figure.caption)}</figcaption></figure>"
            )
        out.append("</section>")
    out.append("</body></html>")
    return "\n".join(out)


def write_html(path: str | os.PathLike, title: str, sections: list[Section], intro: str = "") -> Path:
    """Write the report atomically and return its path."""
    return atomic_write_text(path, render_html(title, sections, intro))
