# SPDX-License-Identifier: Apache-2.0
# Debian 12 slim with driftlab installed from its three packages, for a CI
# that runs jobs in images. The build context is a folder holding the .debs
# and driftlab_gate.sh; `bash tools/dev.sh package` makes one:
#   docker build -t driftlab -f examples/ci/Dockerfile build-package/packages
#   docker run --rm -v "$PWD:/work" driftlab run office_global
FROM debian:12-slim
COPY driftlab_gate.sh *.deb /tmp/driftlab/
RUN bash /tmp/driftlab/driftlab_gate.sh install /tmp/driftlab \
 && apt-get install -y -qq --no-install-recommends python3-matplotlib \
 && rm -rf /tmp/driftlab /var/lib/apt/lists/*
WORKDIR /work
ENTRYPOINT ["driftlab"]
