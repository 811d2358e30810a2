# SPDX-License-Identifier: Apache-2.0
# A GitLab CI job that gates an estimator plugin on driftlab. Copy it into
# your .gitlab-ci.yml and driftlab_gate.sh to ci/, and set the three
# variables: where you get driftlab's source, which version, and your
# scenario. driftlab's packages are built once per version (about five
# minutes) and kept in the cache; every later job installs them instead (apt
# fetches their dependencies).
# The JUnit report shows in the merge request and on the pipeline's Tests tab.
driftlab-gate:
  image: debian:12
  variables:
    DRIFTLAB_REPOSITORY: https://gitlab.example.org/your-group/driftlab.git   # driftlab's source
    DRIFTLAB_REF: v0.2.0
    SCENARIO: ci/my_scenario.yaml
  cache:
    key: driftlab-debs-$DRIFTLAB_REF-debian12-amd64
    paths:
      - driftlab-debs/
  script:
    - apt-get update -qq && apt-get install -y -qq --no-install-recommends git ca-certificates
    - ls driftlab-debs/driftlab_*.deb >/dev/null 2>&1 || git clone --depth 1 --branch "$DRIFTLAB_REF" "$DRIFTLAB_REPOSITORY" driftlab-source
    - bash ci/driftlab_gate.sh packages driftlab-source driftlab-debs
    - bash ci/driftlab_gate.sh install driftlab-debs
    - bash ci/driftlab_gate.sh plugin . build
    - bash ci/driftlab_gate.sh gate "$SCENARIO" --seeds 1..20
  artifacts:
    when: always
    paths:
      - driftlab-sweep/
    reports:
      junit: driftlab-junit.xml
