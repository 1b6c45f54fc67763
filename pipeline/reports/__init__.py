"""Text tables, the regression runs against published values, and the JSON Schemas of the
--json outputs (layer 8)."""
