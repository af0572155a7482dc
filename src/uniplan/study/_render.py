"""Rendering of report blocks: Markdown (figures as files) and self-contained HTML.

A report is a list of ``(kind, payload)`` blocks: ``("h1" | "h2" | "h3" | "p", text)``,
``("list", [items])``, ``("table", [row dicts with the same keys])`` and ``("figure",
Figure)``. Both renderers
take the same blocks, so the two formats always say the same thing; the HTML embeds each
figure as a base64 PNG, the Markdown links ``figures/STEM.png``.
"""

from __future__ import annotations

import base64
import html
from dataclasses import dataclass

__all__ = ["Figure", "html_page", "markdown"]


@dataclass(frozen=True)
class Figure:
    """A PNG figure with its file stem and caption."""

    stem: str
    png: bytes
    caption: str


def _md_table(rows: list[dict[str, str]]) -> str:
    if not rows:
        return "_(no data)_\n"
    keys = list(rows[0])
    lines = ["| " + " | ".join(keys) + " |", "|" + "---|" * len(keys)]
    lines += ["| " + " | ".join(r[k].replace("|", "/") for k in keys) + " |" for r in rows]
    return "\n".join(lines) + "\n"


def _html_table(rows: list[dict[str, str]]) -> str:
    if not rows:
        return "<p><em>(no data)</em></p>"
    keys = list(rows[0])
    head = "".join(f"<th>{html.escape(k)}</th>" for k in keys)
    body = "".join(
        "<tr>" + "".join(f"<td>{html.escape(r[k])}</td>" for k in keys) + "</tr>" for r in rows
    )
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def markdown(blocks) -> str:
    """The blocks as Markdown."""
    out = []
    for kind, payload in blocks:
        if kind == "h1":
            out.append(f"# {payload}\n")
        elif kind in ("h2", "h3"):
            out.append(f"{'#' * int(kind[1])} {payload}\n")
        elif kind == "p":
            out.append(f"{payload}\n")
        elif kind == "list":
            out.append("".join(f"- {item}\n" for item in payload))
        elif kind == "table":
            out.append(_md_table(payload))
        elif kind == "figure":
            out.append(f"![{payload.caption}](figures/{payload.stem}.png)\n\n*{payload.caption}*\n")
    return "\n".join(out)


_CSS = """
body{font-family:system-ui,sans-serif;max-width:70em;margin:2em auto;padding:0 1em;
line-height:1.45;color:#222}table{border-collapse:collapse;margin:1em 0;font-size:.9em}
td,th{border:1px solid #ccc;padding:.3em .6em;text-align:right}th{background:#f2f2f2}
td:first-child,th:first-child{text-align:left}figure{margin:1em 0}
figure img{max-width:100%;border:1px solid #ddd}figcaption{font-size:.9em;color:#444}
"""


def html_page(blocks) -> str:
    """The blocks as one self-contained HTML page (figures embedded)."""
    out = []
    for kind, payload in blocks:
        if kind in ("h1", "h2", "h3"):
            out.append(f"<{kind}>{html.escape(payload)}</{kind}>")
        elif kind == "p":
            out.append(f"<p>{html.escape(payload)}</p>")
        elif kind == "list":
            items = "".join(f"<li>{html.escape(item)}</li>" for item in payload)
            out.append(f"<ul>{items}</ul>")
        elif kind == "table":
            out.append(_html_table(payload))
        elif kind == "figure":
            data = base64.b64encode(payload.png).decode("ascii")
            alt = html.escape(payload.caption)
            out.append(
                f'<figure><img alt="{alt}" src="data:image/png;base64,{data}">'
                f"<figcaption>{alt}</figcaption></figure>"
            )
    title = html.escape(next((p for k, p in blocks if k == "h1"), "uniplan report"))
    return (
        f'<!DOCTYPE html><html lang="en"><head><meta charset="utf-8"><title>{title}</title>'
        f"<style>{_CSS}</style></head><body>{''.join(out)}</body></html>\n"
    )
