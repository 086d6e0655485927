"""Exception types the CLI turns into one-line messages."""


class UserInputError(ValueError):
    """Bad case file, campaign, part file or CLI argument. The message is one line that
    names the file/key, the value and what was expected."""


class SimulationDiverged(RuntimeError):
    """A simulation stopped because the solution left physical bounds; the message
    gives the simulated time and the likely cause."""
