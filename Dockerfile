# Reproducible job: Debian 12 with Singular, Macaulay2, PHCpack and the pipeline.
# The same set-up script as on a developer's machine, in three layers that change at
# different rates: the Debian CAS packages (the slow part), the Python dependencies of
# pyproject.toml, then the code (an edit of the code rebuilds only the last layers).
# The default command is the main job: the regression table of published versus computed
# flexion orders. `flexion` is on the PATH.
#
#   docker build --network host -t flexion .
#   docker run --rm --network none flexion                      # ./dev regress
#   docker run --rm --user "$(id -u):$(id -g)" -v "$PWD/jobs:/jobs" flexion \
#       flexion batch /jobs/job.toml --out /jobs/out
#   ./dev docker                                                 # builds, runs both, checks
FROM debian:12
ENV DEBIAN_FRONTEND=noninteractive PYTHON=/usr/bin/python3 PATH=/opt/flexion/.venv/bin:$PATH
RUN apt-get update -qq && apt-get install -y -qq --no-install-recommends python3 python3-venv ca-certificates \
    && rm -rf /var/lib/apt/lists/*
WORKDIR /opt/flexion
COPY scripts/setup.sh ./scripts/setup.sh
RUN scripts/setup.sh --debian && rm -rf /var/lib/apt/lists/*
COPY pyproject.toml ./
RUN scripts/setup.sh --deps
COPY . .
RUN scripts/setup.sh && flexion --version
CMD ["./dev", "regress"]
