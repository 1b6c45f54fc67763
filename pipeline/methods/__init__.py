"""The flexion-order methods (local, global, global-m2, uresultant, numeric, dual), their
result types and the registry of names (layer 6; docs/architecture.md, "How a method is registered")."""
