"""Stand-in for tyro.extras: the test builds Options directly, so no command line is parsed."""


def subcommand_type_from_defaults(defaults, descriptions=None, **_):
    return None
