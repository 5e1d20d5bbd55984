"""Stand-in for trimesh.util.wrap_as_stream."""
import io


def wrap_as_stream(data):
    return io.BytesIO(data)
