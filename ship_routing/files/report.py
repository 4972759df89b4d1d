# Copyright 2026 ship_routing contributors
# SPDX-License-Identifier: Apache-2.0
"""
Reports a navigator reads: plain-text tables and JSON with stable keys.

Everything here is presentation; the numbers arrive already converted to
nautical units (see :mod:`ship_routing.units`).
"""

import json
import math


def format_table(rows, columns):
    """
    Return a fixed-width text table.

    ``rows`` is a sequence of mappings; ``columns`` a sequence of
    ``(key, heading, format)`` triples, where ``format`` is a format spec
    such as ``'.2f'`` or a callable taking the value and returning text.
    Text columns (format ``'s'``) are left-aligned, numbers right-aligned.
    """
    cells = []
    for row in rows:
        line = []
        for key, _, fmt in columns:
            value = row[key]
            if callable(fmt):
                line.append(fmt(value))
            elif isinstance(value, float) and not math.isfinite(value):
                line.append(str(value))
            else:
                line.append(format(value, fmt))
        cells.append(line)
    headings = [heading for _, heading, _ in columns]
    widths = [max([len(h)] + [len(c[i]) for c in cells]) for i, h in enumerate(headings)]
    left = [fmt == 's' for _, _, fmt in columns]

    def join(items):
        return '  '.join(c.ljust(w) if lft else c.rjust(w)
                         for c, w, lft in zip(items, widths, left)).rstrip()
    out = [join(headings), join(['-' * w for w in widths])]
    out.extend(join(line) for line in cells)
    return '\n'.join(out)


def position_text(lat_deg, lon_deg):
    """
    Return a position as a navigator writes it: ``35°00.0'N 140°30.0'E``.

    Degrees and minutes to a tenth, latitude in two digits and longitude in
    three, the longitude wrapped to [-180°, 180°).
    """
    def dm(value, width, pos, neg):
        hemi = pos if value >= 0 else neg
        minutes = round(abs(value) * 60.0, 1)
        return "%0*d°%04.1f'%s" % (width, int(minutes // 60), minutes % 60, hemi)
    lon = (float(lon_deg) + 180.0) % 360.0 - 180.0
    return '%s %s' % (dm(float(lat_deg), 2, 'N', 'S'), dm(lon, 3, 'E', 'W'))


def dash_missing(fmt):
    """Return a table formatter of ``fmt`` that prints '-' for None or NaN (no value)."""
    def text(value):
        if value is None or (isinstance(value, float) and math.isnan(value)):
            return '-'
        return format(value, fmt)
    return text


def _jsonable(value):
    """Convert numpy scalars and arrays to plain Python for json."""
    if hasattr(value, 'tolist'):
        return value.tolist()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def to_json(obj):
    """Return ``obj`` as indented JSON, numpy values made plain, inf/NaN as null."""
    def convert(o):
        if isinstance(o, dict):
            return {k: convert(v) for k, v in o.items()}
        if isinstance(o, (list, tuple)):
            return [convert(v) for v in o]
        return _jsonable(o)
    return json.dumps(convert(obj), indent=2, allow_nan=False)
