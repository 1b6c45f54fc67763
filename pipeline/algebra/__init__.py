"""Exact algebra: expressions, polynomials, number fields of radicals, linear algebra
(layer 1 of docs/architecture.md; imports nothing of ours but pipeline.errors)."""
