"""A small YAML writer for scene trees (dicts, lists, numbers, strings, booleans, None).

Numbers are written so that they read back as the same double (repr); short lists of scalars
are written inline ([1, 2, 3]), maps and lists of maps as blocks. What it writes is read by the
engine's parser, the one that reads scene files.
"""

import json
import math
import re

_PLAIN = re.compile(r"^[A-Za-z0-9_.+/\-]+$")
_RESERVED = {"true", "false", "yes", "no", "on", "off", "null", "~", "y", "n"}


def _numeric(s):
    try:
        float(s)
        return True
    except ValueError:
        return s.lower().lstrip("+-") in (".inf", ".nan")


def scalar(value):
    if value is None:
        return "null"
    if value is True:
        return "true"
    if value is False:
        return "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return ".nan"
        if math.isinf(value):
            return ".inf" if value > 0 else "-.inf"
        return repr(value)
    if isinstance(value, str):
        # Plain where it reads back as this string (the parser wants words such as `soft` or
        # `2s` plain), quoted where it would read as something else.
        if (_PLAIN.match(value) and value.lower() not in _RESERVED and not _numeric(value)
                and value[0] not in "-+."):
            return value
        return json.dumps(value)  # a double-quoted YAML string
    # numpy scalars and the like
    if hasattr(value, "item"):
        return scalar(value.item())
    raise TypeError(f"cannot write {type(value).__name__} {value!r} in a scene")


def _is_scalar(v):
    return not isinstance(v, (dict, list, tuple))


def _inline(v):
    """A flow form for scalars and short lists of scalars; None when it needs a block."""
    if _is_scalar(v):
        return scalar(v)
    if isinstance(v, (list, tuple)) and all(_is_scalar(x) for x in v):
        return "[" + ", ".join(scalar(x) for x in v) + "]"
    if isinstance(v, dict) and not v:
        return "{}"
    if isinstance(v, (list, tuple)) and not v:
        return "[]"
    return None


def _key(k):
    if not isinstance(k, (str, int, float)):  # animation keys are frame numbers
        raise TypeError(f"scene keys are strings or numbers, not {k!r}")
    return scalar(k)


def _lines(v, indent):
    pad = "  " * indent
    out = []
    if isinstance(v, dict):
        for k, x in v.items():
            flow = _inline(x)
            if flow is not None:
                out.append(f"{pad}{_key(k)}: {flow}")
            else:
                out.append(f"{pad}{_key(k)}:")
                out.extend(_lines(x, indent + 1))
    else:  # a list with at least one map or list in it
        for x in v:
            flow = _inline(x)
            if flow is not None:
                out.append(f"{pad}- {flow}")
                continue
            sub = _lines(x, indent + 1)
            # "- " then the first line of the item, the rest indented under it
            out.append(f"{pad}- {sub[0].lstrip()}")
            out.extend(sub[1:])
    return out


def dump(tree):
    """The YAML text of a tree whose top is a map."""
    if not isinstance(tree, dict):
        raise TypeError("a scene is a map at the top")
    return "\n".join(_lines(tree, 0)) + "\n"
