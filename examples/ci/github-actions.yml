# SPDX-License-Identifier: Apache-2.0
# A GitHub Actions workflow that gates an estimator plugin on driftlab. Copy
# it to .github/workflows/driftlab.yml and driftlab_gate.sh to ci/, and set
# the three values under env: where you get driftlab's source, which version,
# and your scenario. driftlab's packages are built once per version (about
# five minutes) and kept in the cache; every later job installs them instead
# (apt fetches their dependencies). The JUnit report shows as a check run.
name: driftlab gate
on: [push, pull_request]
permissions:
  contents: read
  checks: write          # the JUnit report, as a check run
env:
  DRIFTLAB_REPOSITORY: your-org/driftlab   # a GitHub repository holding driftlab's source
  DRIFTLAB_REF: v0.2.0
  SCENARIO: ci/my_scenario.yaml
jobs:
  gate:
    runs-on: ubuntu-latest
    container: debian:12
    steps:
      - run: apt-get update -qq && apt-get install -y -qq --no-install-recommends git ca-certificates
      - uses: actions/checkout@v4
      - id: debs
        uses: actions/cache@v4
        with:
          path: driftlab-debs
          key: driftlab-debs-${{ env.DRIFTLAB_REF }}-debian12-amd64
      - if: steps.debs.outputs.cache-hit != 'true'
        uses: actions/checkout@v4
        with:
          repository: ${{ env.DRIFTLAB_REPOSITORY }}
          ref: ${{ env.DRIFTLAB_REF }}
          path: driftlab-source
      - if: steps.debs.outputs.cache-hit != 'true'
        run: bash ci/driftlab_gate.sh packages driftlab-source driftlab-debs
      - run: bash ci/driftlab_gate.sh install driftlab-debs
      - run: bash ci/driftlab_gate.sh plugin . build
      - run: bash ci/driftlab_gate.sh gate "$SCENARIO" --seeds 1..20
      - if: always()
        uses: dorny/test-reporter@v1
        with:
          name: driftlab
          path: driftlab-junit.xml
          reporter: java-junit
      - if: always()
        uses: actions/upload-artifact@v4
        with:
          name: driftlab-sweep
          path: |
            driftlab-junit.xml
            driftlab-sweep/
