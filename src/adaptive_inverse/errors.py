"""Expected failures: each message says what went wrong and what to do, so no traceback is shown."""


class StudyError(Exception):
    """A step cannot go on; the message names the file or key and the remedy."""
