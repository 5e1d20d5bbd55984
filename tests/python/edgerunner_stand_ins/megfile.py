"""Stand-in for megfile.smart_open: s3://BUCKET/KEY read from a local folder per bucket.
MEGFILE_ROOTS maps bucket names to folders (the test fills it)."""
from stand_in_error import StandInError

MEGFILE_ROOTS = {}
opened = []  # every path opened, for the test


def smart_open(path, mode="rb"):
    if not path.startswith("s3://") or "r" not in mode:
        raise StandInError("megfile stand-in reads s3:// paths only, not %r (%s)" % (path, mode))
    bucket, _, key = path[len("s3://"):].partition("/")
    if bucket not in MEGFILE_ROOTS:
        raise StandInError("megfile stand-in has no folder for bucket %r" % bucket)
    opened.append(path)
    return open(MEGFILE_ROOTS[bucket] + "/" + key, mode)
