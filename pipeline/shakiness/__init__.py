"""The shakiness hierarchy V_1 > V_2 > ... (seed 001): an analysis on the models, the Singular
libraries and the flexion-order methods; layer 6 of docs/architecture.md."""
