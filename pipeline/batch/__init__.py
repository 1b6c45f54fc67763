"""``flexion batch``: job files, the SQLite results store, resumable parallel runs on Dask,
and progress; layer 8 of docs/architecture.md (it calls the public API)."""
