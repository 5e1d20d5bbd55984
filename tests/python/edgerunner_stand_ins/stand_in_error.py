"""The error every stand-in raises for a call it does not serve (see README.md)."""


class StandInError(BaseException):
    """Not an Exception: EdgeRunner's dataset retries on Exception, which would hide it."""
