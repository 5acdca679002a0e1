"""RFC 7396 JSON merge patches: the change between two documents, and a patch applied.
The mission's PATCH takes them (docs/api.md); client.edit() sends the first."""

_ABSENT = object()


def merge_patch_between(before, after):
    """The merge patch that turns `before` into `after` ({} when they are equal). Objects are
    compared key by key; anything else (arrays included) is replaced whole; a key removed is
    null. A value that is itself null cannot be set this way (RFC 7396): it removes the key."""
    if not isinstance(before, dict) or not isinstance(after, dict):
        raise TypeError("a merge patch is between two objects")
    patch = {}
    for key in before.keys() | after.keys():
        old, new = before.get(key, _ABSENT), after.get(key, _ABSENT)
        if new is _ABSENT:
            patch[key] = None
        elif isinstance(old, dict) and isinstance(new, dict):
            inner = merge_patch_between(old, new)
            if inner:
                patch[key] = inner
        elif old is _ABSENT or old != new or type(old) is not type(new):
            patch[key] = new
    return patch


def apply_merge_patch(target, patch):
    """RFC 7396 section 2, on a copy."""
    if not isinstance(patch, dict):
        return patch
    out = dict(target) if isinstance(target, dict) else {}
    for key, value in patch.items():
        if value is None:
            out.pop(key, None)
        else:
            out[key] = apply_merge_patch(out.get(key), value)
    return out
