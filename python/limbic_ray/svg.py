"""A bar chart with error bars as SVG, without plotting libraries."""

import math
from xml.sax.saxutils import escape


def bar_chart(title: str, labels: list, values: list, errors: list, width=640, height=360) -> str:
    left, right, top, bottom = 70, 20, 40, 90
    finite = [v for v in values if not math.isnan(v)]
    lo = min([0.0] + [v - e for v, e in zip(values, errors) if not math.isnan(v)])
    hi = max([0.0] + [v + e for v, e in zip(values, errors) if not math.isnan(v)])
    if hi == lo:
        hi = lo + 1.0
    plot_w, plot_h = width - left - right, height - top - bottom
    y = lambda v: top + (hi - v) / (hi - lo) * plot_h
    n = max(len(values), 1)
    slot = plot_w / n
    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
             f'font-family="sans-serif" font-size="12">',
             f'<text x="{width / 2}" y="20" text-anchor="middle" font-size="14">{escape(title)}</text>',
             f'<line x1="{left}" y1="{y(0)}" x2="{width - right}" y2="{y(0)}" stroke="black"/>',
             f'<line x1="{left}" y1="{top}" x2="{left}" y2="{top + plot_h}" stroke="black"/>']
    for k in range(5):
        v = lo + (hi - lo) * k / 4
        parts.append(f'<text x="{left - 6}" y="{y(v) + 4}" text-anchor="end">{v:.1f}</text>')
    for i, (lab, v, e) in enumerate(zip(labels, values, errors)):
        x0 = left + i * slot + slot * 0.2
        w = slot * 0.6
        if not math.isnan(v):
            top_y, bot_y = sorted([y(v), y(0)])
            parts.append(f'<rect x="{x0:.1f}" y="{top_y:.1f}" width="{w:.1f}" '
                         f'height="{bot_y - top_y:.1f}" fill="#4477aa"/>')
            cx = x0 + w / 2
            parts.append(f'<line x1="{cx:.1f}" y1="{y(v - e):.1f}" x2="{cx:.1f}" '
                         f'y2="{y(v + e):.1f}" stroke="black"/>')
        parts.append(f'<text x="{x0 + w / 2:.1f}" y="{top + plot_h + 16}" text-anchor="middle">'
                     f'{escape(lab)}</text>')
    parts.append("</svg>")
    return "\n".join(parts) + "\n"
