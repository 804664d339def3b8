"""The open hand's UV atlas: every chart in a fixed, documented place.

The unit square holds the palmar side on its left half and the dorsal side on its right half. Seen as
images (v up), the palmar half looks like the palm of a right hand (little finger left, thumb right) and
the dorsal half like its back (mirrored: thumb left). Each finger segment has one palmar and one dorsal
chart; the palm and dorsum are one chart each; the wrist cut has its own small chart.

Inside a tube chart, u runs across the half ring (ulnar to radial on the palmar side, radial to ulnar on
the dorsal side) and v runs along the segment (proximal to distal). Because charts are assigned by
construction rather than by unwrapping, texel (u, v) names the same skin point for every shape and pose.
"""

FINGERS = ("thumb", "index", "middle", "ring", "pinky")
SEGMENTS = ("proximal", "middle", "distal")

# palmar-half rectangles (u0, v0, u1, v1); dorsal charts are their mirror images u -> 1 - u
_FINGER_COLUMNS = {"pinky": (0.010, 0.090), "ring": (0.100, 0.180), "middle": (0.190, 0.270), "index": (0.280, 0.360)}
_FINGER_ROWS = {"proximal": (0.440, 0.620), "middle": (0.630, 0.790), "distal": (0.800, 0.990)}
_THUMB_COLUMN = (0.380, 0.490)
_THUMB_ROWS = {"proximal": (0.010, 0.200), "middle": (0.210, 0.340), "distal": (0.350, 0.480)}
_PALM = (0.010, 0.010, 0.360, 0.420)
_WRIST = (0.380, 0.880, 0.490, 0.990)


def _mirror(rect):
    u0, v0, u1, v1 = rect
    return (1.0 - u1, v0, 1.0 - u0, v1)


def _build_charts() -> dict[str, tuple[float, float, float, float]]:
    charts = {"palm": _PALM, "dorsum": _mirror(_PALM), "wrist": _WRIST}
    for finger in FINGERS:
        for segment in SEGMENTS:
            if finger == "thumb":
                (u0, u1), (v0, v1) = _THUMB_COLUMN, _THUMB_ROWS[segment]
            else:
                (u0, u1), (v0, v1) = _FINGER_COLUMNS[finger], _FINGER_ROWS[segment]
            charts[f"{finger}_{segment}_palmar"] = (u0, v0, u1, v1)
            charts[f"{finger}_{segment}_dorsal"] = _mirror((u0, v0, u1, v1))
    return charts


CHARTS = _build_charts()
CHART_NAMES = tuple(CHARTS)


def chart_point(chart: str, u_local, v_local):
    """Map chart-local coordinates in [0,1]^2 to atlas UV. Dorsal charts are mirrored, so u_local still runs
    radial -> ulnar on the dorsal side and reads left to right in the dorsal half."""
    u0, v0, u1, v1 = CHARTS[chart]
    return u0 + u_local * (u1 - u0), v0 + v_local * (v1 - v0)
