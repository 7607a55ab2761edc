"""Log-log line plots as SVG for the benchmark scripts (bench/*_scaling.py): decades as grid lines,
one polyline with dots per series, a legend, and the least-squares slope of log(y) against log(x)
(the exponent k of y ∝ x^k) that the scripts print beside their tables."""
import math


def slope(points):
    xs = [math.log(x) for x, _ in points]
    ys = [math.log(y) for _, y in points]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx > 0 else float("nan")


def panel(series, box, title, xlabel, x_tick, y_tick, legend_right=False):
    """SVG elements of one plot. series: [(label, colour, [(x, y), ...])]; box: (left, top,
    width, height) of the whole panel, axes inside its margins; x_tick(k), y_tick(k): the labels of
    the decades 10^k."""
    ox, oy, w, h = box
    m, left = 60, 88
    xs = [x for _, _, pts in series for x, _ in pts]
    ys = [y for _, _, pts in series for _, y in pts]
    x0, x1 = math.floor(math.log10(min(xs))), math.ceil(math.log10(max(xs)))
    y0, y1 = math.floor(math.log10(min(ys))), math.ceil(math.log10(max(ys)))
    x1, y1 = max(x1, x0 + 1), max(y1, y0 + 1)
    X = lambda x: ox + left + (math.log10(x) - x0) / (x1 - x0) * (w - left - m)
    Y = lambda y: oy + h - m - (math.log10(y) - y0) / (y1 - y0) * (h - 2 * m)
    out = []
    for k in range(x0, x1 + 1):
        out.append(f'<line x1="{X(10**k):.1f}" y1="{oy+m}" x2="{X(10**k):.1f}" y2="{oy+h-m}" stroke="#ddd"/>')
        out.append(f'<text x="{X(10**k):.1f}" y="{oy+h-m+18}" text-anchor="middle">{x_tick(k)}</text>')
    for k in range(y0, y1 + 1):
        out.append(f'<line x1="{ox+left}" y1="{Y(10**k):.1f}" x2="{ox+w-m}" y2="{Y(10**k):.1f}" stroke="#ddd"/>')
        out.append(f'<text x="{ox+left-8}" y="{Y(10**k)+4:.1f}" text-anchor="end">{y_tick(k)}</text>')
    out.append(f'<text x="{ox+w/2}" y="{oy+h-16}" text-anchor="middle">{xlabel}</text>')
    out.append(f'<text x="{ox+w/2}" y="{oy+22}" text-anchor="middle">{title}</text>')
    for i, (label, colour, pts) in enumerate(series):
        pts = sorted(pts)
        out.append('<polyline fill="none" stroke="%s" stroke-width="2" points="%s"/>' % (colour, " ".join(f"{X(x):.1f},{Y(y):.1f}" for x, y in pts)))
        for x, y in pts:
            out.append(f'<circle cx="{X(x):.1f}" cy="{Y(y):.1f}" r="3" fill="{colour}"/>')
        if legend_right:
            out.append(f'<text x="{ox+w-m-6}" y="{oy+m+16+16*i}" text-anchor="end" fill="{colour}">{label}</text>')
        else:
            out.append(f'<text x="{ox+left+8}" y="{oy+m+14+15*i}" fill="{colour}">{label}</text>')
    return out


def write(path, width, height, panels):
    """The SVG file: a white page of width x height with the panels' elements."""
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" font-family="sans-serif" font-size="12">',
           f'<rect width="{width}" height="{height}" fill="white"/>']
    for p in panels:
        out.extend(p)
    out.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")
