"""The command line builds only the parser of the subcommand it runs (start-up, issue 12):
that parser must read every command line as the full parser does."""

from __future__ import annotations

import pytest

from pipeline.cli import COMMANDS, build_parser


def test_every_subcommand_is_listed():
    usage = build_parser().format_usage()
    assert "{" + ",".join(COMMANDS) + "}" in usage.replace("\n", "").replace(" ", "")


@pytest.mark.parametrize("argv", [
    ["order", "a.toml", "b.toml", "--method", "all", "--no-peel", "--json", "--timeout", "5"],
    ["linkage", "l.toml", "--order", "3"],
    ["infinitesimal", "f.toml", "--json"],
    ["shakiness", "f.toml", "--levels", "2"],
    ["draw", "f.toml", "-o", "out.svg", "--no-flexes"],
    ["report", "store.sqlite", "--html", "out.html"],
    ["batch", "job.toml", "--workers", "2", "--resume"],
    ["classical", "f.toml", "--max-order", "5"],
    ["compare", "f.toml", "--method", "exact"],
    ["rpr", "hierarchy", "m.toml", "--levels", "3"],
    ["rpr", "bar-joint", "m.toml"],
    ["regress", "data", "--method", "local"],
])
def test_the_parser_of_one_subcommand_reads_as_the_full_one(argv):
    assert vars(build_parser(argv).parse_args(argv)) == vars(build_parser().parse_args(argv))
