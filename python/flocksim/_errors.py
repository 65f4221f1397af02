"""flocksim.ScenarioError: a scenario that does not load, with every issue found."""

from collections import namedtuple

ScenarioIssue = namedtuple("ScenarioIssue", ["file", "line", "column", "key_path", "reason", "option", "text"])
ScenarioIssue.__doc__ = """One problem of a scenario: where (file, 1-based line and column, 0 if
unknown; key_path such as "swarm.count") and why (reason). option is "--set"
when the value came from an override, "" from the file; text is the CLI's line."""
# The brief's 5-tuple view: (file, line, column, key_path, reason).
ScenarioIssue.location = property(lambda self: (self.file, self.line, self.column, self.key_path, self.reason))


class ScenarioError(ValueError):
    """A scenario file, text or dict that does not load.

    .issues is the list of ScenarioIssue (file, line, column, key_path, reason, ...);
    str() is the text `flocksim validate` prints: one "error: ..." line per issue
    and "N errors found".
    """

    def __init__(self, text, issues):
        super().__init__(text)
        self.issues = list(issues)

    def __str__(self):
        return self.args[0]
