"""Reading and validating definition files: one DefinitionError naming the file, the field and
the problem for bad input (layer 4)."""
