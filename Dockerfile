# Reproducible job: Debian 12 with Singular, Macaulay2, PHCpack and the pipeline.
# The same set-up script as on a developer's machine; the default command is the main job
# (the regression table of published versus computed flexion orders).
#
#   docker build -t flexion .
#   docker run --rm flexion                                   # ./dev regress
#   docker run --rm -v "$PWD/mine:/in" flexion .venv/bin/flexion order /in/x.toml --method all
FROM debian:12
ENV DEBIAN_FRONTEND=noninteractive PYTHON=/usr/bin/python3
RUN apt-get update -qq && apt-get install -y -qq --no-install-recommends python3 python3-venv ca-certificates \
    && rm -rf /var/lib/apt/lists/*
WORKDIR /opt/flexion
COPY pyproject.toml README.md dev ./
COPY scripts ./scripts
COPY pipeline ./pipeline
COPY m2scripts ./m2scripts
RUN scripts/setup.sh && rm -rf /var/lib/apt/lists/*
COPY . .
CMD ["./dev", "regress"]
