"""The analyses, each declared once (:mod:`pipeline.analyses.protocol`): the command line,
``flexion batch``, the public API and the regression all run an analysis through its
declaration (``docs/architecture.md``, "How an analysis is declared")."""
