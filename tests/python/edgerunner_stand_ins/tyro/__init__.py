"""Stand-in for tyro: core/options.py calls extras.subcommand_type_from_defaults at import."""
from . import extras  # noqa: F401
