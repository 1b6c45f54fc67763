"""Text reports for people: each module turns one kind of typed result into the text that a
command prints (pure functions of the result; nothing here runs a CAS or reads a file)."""
