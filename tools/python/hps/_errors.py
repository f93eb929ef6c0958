"""hps's exception types."""


class ScenarioError(ValueError):
    """A scenario that cannot be used: the message names the file, the line
    (and column inside an expression), the key and what was expected, as the
    hps program prints it. The parts are attributes too."""

    def __init__(self, message, file="", line=0, column=0, key="", expectation=""):
        super().__init__(message)
        self.file = file
        self.line = line
        self.column = column
        self.key = key
        self.expectation = expectation

    def __reduce__(self):
        return (type(self), (str(self), self.file, self.line, self.column, self.key, self.expectation))
