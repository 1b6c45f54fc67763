#!/usr/bin/env bash
# ./dev docker [--quick]: build the image and use it as a user would (slow: run by hand).
#
#   1. docker build --network host -t flexion .
#   2. a batch job in a mounted folder: its store must come back to the host with every row
#   3. the default command, the regression, without network (skipped with --quick; it takes
#      as long as ./dev regress)
#
# Needs a running Docker engine with the debian:12 image; on machines without a registry,
# ../shared/tools/docker-local-base.sh provides both (it builds debian:12 from Debian's archive).
set -euo pipefail
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$repo"
quick=${1:-}
docker info >/dev/null 2>&1 || { echo "docker-check: no Docker engine is running" >&2; exit 1; }
docker build --network host -t flexion .

work=$(mktemp -d /tmp/flexion-docker-job.XXXX)
cat > "$work/job.toml" <<'JOB'
name = "docker check"
timeout = 60
[[analyses]]
kind = "order"
methods = ["local", "dual"]
[inputs]
files = ["/opt/flexion/data/frameworks/triangle.toml", "/opt/flexion/data/frameworks/flat_triangle.toml"]
[[sweeps]]
template = "/opt/flexion/data/frameworks/flat_triangle.toml"
copies = 10
seed = 1
perturb = "1/100"
points = ["B"]
JOB
# as the host's user, so that the store comes back owned by them (not by root)
docker run --rm --network none --user "$(id -u):$(id -g)" -v "$work:/jobs" flexion \
    flexion batch /jobs/job.toml --out /jobs/out --workers 2 --json -q
owner=$(stat -c %u "$work/out/results.sqlite")
[ "$owner" -eq "$(id -u)" ] || { echo "docker-check: the store belongs to uid $owner" >&2; exit 1; }
rows=$(python3 -c 'import sqlite3, sys; db = sqlite3.connect(sys.argv[1]); print(db.execute("SELECT COUNT(*) FROM results WHERE status = '"'ok'"'").fetchone()[0])' "$work/out/results.sqlite")
[ "$rows" -eq 12 ] || { echo "docker-check: the store in $work/out has $rows ok rows, not 12" >&2; exit 1; }
echo "docker-check: mounted batch job ok ($rows rows in $work/out/results.sqlite)"

if [ "$quick" != "--quick" ]; then
    docker run --rm --network none flexion
fi
