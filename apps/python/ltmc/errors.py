"""ltmc.Error and the C APIs' status codes (ltmc.h), whose numbers are stable across versions."""

OK = 0
END = 1
NEED_DATA = 2
NEW_TOPOLOGY = 3
ERROR_INVALID_ARGUMENT = -1
ERROR_IO = -2
ERROR_NOT_LTMC = -3
ERROR_VERSION = -4
ERROR_TRUNCATED = -5
ERROR_DAMAGED = -6
ERROR_LIMIT = -7
ERROR_MALFORMED = -8
ERROR_OUT_OF_MEMORY = -9
ERROR_STATE = -10
ERROR_ENCODING = -11
ERROR_TOPOLOGY_CHANGES = -12


class Error(Exception):
    """A failure reported by the decoder or encoder library.

    `status` is the C API's status code (one of the ERROR_* constants, a negative int) and
    `message` the library's one-line description of it (its error message, or the status's name
    when the library gave none). str(error) is the message.
    """

    def __init__(self, status, message):
        super().__init__(status, message)
        self.status = int(status)
        self.message = message

    def __str__(self):
        return self.message
