#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The Debian packages as a user gets them, in the fast form the suite can
# afford (`bash tools/dev.sh bare-check` installs them into a bare Debian 12
# with apt): CPack builds the three from this build tree; their control
# fields, contents and manual page are checked; they are unpacked with
# dpkg -x into an empty root, and from an empty folder, with no source tree
# or build tree in reach, that root's driftlab runs a shipped scenario by
# name, a user's scenario with a Python estimator over the pipe (the module
# python3-driftlab installs), map, plot, the bash completion, bench, and the
# Slurm scripts (under a stand-in sbatch that runs each job here); the
# plugin template of libdriftlab-dev is built against the root and run; and
# the CI kit (examples/ci/driftlab_gate.sh) installs, builds and gates with
# these packages, passing and failing as it should.
# Usage: debian_packages_test.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
build=$(realpath "$1") source=$(realpath "$2") work=$(realpath -m "$3")
rm -rf "$work"
mkdir -p "$work"
trap 'rm -rf "$work"' EXIT
fail() { echo "debian_packages_test: $*" >&2; exit 1; }

version=$(sed -n 's/^CMAKE_PROJECT_VERSION:STATIC=//p' "$build/CMakeCache.txt")
arch=$(dpkg --print-architecture)
rm -rf "$build/packages"
(cd "$build" && cpack -G DEB >/dev/null)
debs="$build/packages"
cli="$debs/driftlab_${version}_${arch}.deb" dev="$debs/libdriftlab-dev_${version}_${arch}.deb"
python="$debs/python3-driftlab_${version}_${arch}.deb"  # the Python module's extension is built for this machine
for deb in "$cli" "$dev" "$python"; do [ -f "$deb" ] || fail "cpack made no $(basename "$deb"): $(ls "$debs")"; done

echo "== control fields"
field() { dpkg-deb -f "$1" "$2"; }
[ "$(field "$cli" Version)" = "$version" ] || fail "driftlab's version is $(field "$cli" Version), not $version"
# The shared libraries come from dpkg-shlibdeps, one for each library the binary links.
for depends in libbullet libyaml-cpp libosmesa6 liburdfdom-model librosbag-storage libfastcdr libsqlite3 libzstd fonts-dejavu-core; do
  field "$cli" Depends | grep -q "$depends" || fail "driftlab does not depend on $depends: $(field "$cli" Depends)"
done
field "$dev" Depends | grep -q "driftlab (= $version)" || fail "libdriftlab-dev does not depend on this very driftlab"
field "$dev" Depends | grep -q "libeigen3-dev" || fail "libdriftlab-dev does not depend on Eigen"
[ "$(field "$python" Architecture)" = "$arch" ] || fail "python3-driftlab is not Architecture: $arch"
abi=$(/usr/bin/python3 -c 'import sys; print("%d.%d" % sys.version_info[:2])')
for depends in "python3 (>= $abi)" "python3-numpy" libyaml-cpp libbullet; do
  field "$python" Depends | grep -qF "$depends" || fail "python3-driftlab does not depend on $depends: $(field "$python" Depends)"
done

echo "== contents"
contains() { dpkg-deb -c "$1" | awk '{print $6}' | grep -qx "./usr/$2" || fail "$(basename "$1") lacks /usr/$2"; }
for path in bin/driftlab share/man/man1/driftlab.1.gz share/bash-completion/completions/driftlab \
            share/driftlab/plot_run.py share/driftlab/scenarios/office_global.yaml share/driftlab/worlds/office.yaml \
            share/driftlab/robots/pioneer3dx.urdf share/driftlab/examples/python_ekf/sonar_ekf.py \
            share/driftlab/slurm/submit.sh lib/driftlab/plugins/libdriftlab_gaussian_plugin.so \
            libexec/driftlab/driftlab_pipe_null_client share/doc/driftlab/copyright share/doc/driftlab/changelog.gz; do
  contains "$cli" "$path"
done
for path in include/driftlab/estimators/estimator_plugin.h lib/libdriftlab_estimators.a lib/cmake/driftlab/driftlabConfig.cmake \
            share/doc/libdriftlab-dev/examples/gaussian_plugin/CMakeLists.txt share/doc/libdriftlab-dev/copyright; do
  contains "$dev" "$path"
done
contains "$python" lib/python3/dist-packages/driftlab_estimator.py
for path in __init__.py _results.py _errors.py _bench.py _driftlab.pyi py.typed; do
  contains "$python" "lib/python3/dist-packages/driftlab/$path"
done
dpkg-deb -c "$python" | awk '{print $6}' | grep -qE '^\./usr/lib/python3/dist-packages/driftlab/_driftlab\.cpython-[0-9]+-[^/]*\.so$' ||
  fail "python3-driftlab lacks the extension _driftlab"
contains "$python" share/doc/python3-driftlab/copyright
# Nothing of the build or source tree, and no file in two packages (apt would refuse the second).
for deb in "$cli" "$dev" "$python"; do
  if dpkg-deb -c "$deb" | grep -E "CMakeFiles|\.o$|/build/|$source"; then fail "$(basename "$deb") holds build output"; fi
done
overlap=$(for deb in "$cli" "$dev" "$python"; do dpkg-deb -c "$deb" | awk '$1 !~ /^d/ {print $6}'; done | sort | uniq -d)
[ -z "$overlap" ] || fail "files in two packages: $overlap"

echo "== the manual page"
warnings=$(zcat "$build/tools/driftlab.1.gz" | groff -man -ww -z 2>&1)
[ -z "$warnings" ] || fail "groff warns on driftlab.1: $warnings"
page=$(zcat "$build/tools/driftlab.1.gz" | groff -man -Tutf8 -P -cbou 2>/dev/null)
for command in $("$build/tools/driftlab" --help | sed -n '/^Subcommands:/,$p' | awk 'NR > 1 && NF {print $1}'); do
  grep -q "^   $command\$" <<< "$page" || fail "the manual page has no section for '$command'"
done
grep -q -- "--seeds" <<< "$page" || fail "the manual page lists no options"

echo "== unpacked into an empty root, run from an empty folder"
root="$work/root"
for deb in "$cli" "$dev" "$python"; do dpkg -x "$deb" "$root"; done
driftlab="$root/usr/bin/driftlab"
mkdir "$work/user"
cd "$work/user"
unset DRIFTLAB_PATH PYTHONPATH
listed=$("$driftlab" list worlds | awk '$1 == "office" {print $2}')
[ "$listed" = "$root/usr/share/driftlab/worlds/office.yaml" ] || fail "the world office is $listed, not the root's"
"$driftlab" run quickstart --out "$work/quickstart" | grep -q 'hash 7d805f2c963b8f41' || fail "quickstart by name"
"$driftlab" map office --out "$work/office_map.yaml" >/dev/null
[ -f "$work/office_map.png" ] || fail "map wrote no image"
"$driftlab" plot "$work/quickstart" >/dev/null
[ -f "$work/quickstart/errors.png" ] || fail "plot from the root"
bash -c "source '$root/usr/share/bash-completion/completions/driftlab' && complete -p driftlab" | grep -q _driftlab ||
  fail "the bash completion does not complete driftlab"
cmp -s <("$driftlab" completion bash) "$root/usr/share/bash-completion/completions/driftlab" || fail "the installed completion is stale"
"$driftlab" bench quickstart --sweep 2 --repeat 1 >/dev/null

# The Python module from the root: the command line's hash, an in-process estimator.
PYTHONPATH="$root/usr/lib/python3/dist-packages" /usr/bin/python3 - "$root" <<'PY' || fail "the Python module from the root"
import sys, driftlab
assert driftlab.__file__.startswith(sys.argv[1]), driftlab.__file__
result = driftlab.run("quickstart")
assert result.hash_hex == "7d805f2c963b8f41", result.hash_hex
class Still(driftlab.Estimator):
    def estimate(self):
        return self.hello.start
assert driftlab.run("quickstart", estimators={"still": Still}).metrics["still"]["ate_rmse_m"] > 1.0
PY

# A user's estimator in Python: the module comes from the root, not the source tree.
cat > mine.py <<'PY'
import sys
import driftlab_estimator
class Mine(driftlab_estimator.Estimator):
    def estimate(self):
        return self.hello.start, [1e-2, 0, 0, 0, 1e-2, 0, 0, 0, 1e-2]
print("module " + driftlab_estimator.__file__, file=sys.stderr)
driftlab_estimator.serve(Mine)
PY
cat > mine.yaml <<'YAML'
name: mine
world: room
robot: pioneer3dx
duration_s: 2.0
commands:
  - {at: 0.5, move: 0.3}
estimators:
  mine: {type: process, command: [python3, mine.py]}
YAML
"$driftlab" run mine.yaml --out "$work/mine" >/dev/null
grep -qx "module $root/usr/lib/python3/dist-packages/driftlab_estimator.py" "$work/mine/mine.log" ||
  fail "the estimator imported $(grep module "$work/mine/mine.log" || echo nothing), not the root's module"

echo "== the Slurm scripts from the root, each job run here by a stand-in sbatch"
mkdir -p "$work/bin"
cat > "$work/bin/sbatch" <<'SH'
#!/usr/bin/env bash
# sbatch --parsable [--array=1-N] [OPTIONS] SCRIPT: runs the job now, each array task in turn.
tasks=0
for arg in "$@"; do case "$arg" in --array=1-*) tasks=${arg#--array=1-} ;; esac; done
script="${*: -1}"
if [ "$tasks" -gt 0 ]; then
  for ((k = 1; k <= tasks; k++)); do
    SLURM_ARRAY_TASK_ID=$k SLURM_ARRAY_TASK_COUNT=$tasks bash "$script" > /dev/null || exit 1
  done
else
  bash "$script" > /dev/null || exit 1
fi
echo 42
SH
chmod +x "$work/bin/sbatch"
PATH="$work/bin:$PATH" bash "$root/usr/share/driftlab/slurm/submit.sh" --shards 2 --out "$work/slurm" quickstart --seeds 1..4 \
  >/dev/null 2>&1
[ -f "$work/slurm/sweep/sweep.json" ] && [ -f "$work/slurm/junit.xml" ] || fail "the Slurm scripts merged no sweep"
"$driftlab" sweep quickstart --seeds 1..4 --out "$work/unsharded" >/dev/null 2>&1
cmp -s "$work/slurm/sweep/sweep.csv" "$work/unsharded/sweep.csv" || fail "the sharded sweep differs from the unsharded one"

echo "== the plugin template of libdriftlab-dev, built against the root alone"
cp -r "$root/usr/share/doc/libdriftlab-dev/examples/gaussian_plugin" "$work/template"
cd "$work/template"
cmake -S . -B build -DCMAKE_PREFIX_PATH="$root/usr" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF >/dev/null
[ "$(sed -n 's/^driftlab_DIR:PATH=//p' build/CMakeCache.txt)" = "$root/usr/lib/cmake/driftlab" ] || fail "the template found another driftlab"
cmake --build build >/dev/null
"$driftlab" run gaussian_plugin.yaml --out "$work/template_run" > "$work/template_run.txt"
# The plugin is the built-in Gaussian pose through the plugin seam: the same figures.
[ "$(awk '$1 == "gaussian" {$1 = ""; print}' "$work/template_run.txt")" = \
  "$(awk '$1 == "plugin" {$1 = ""; print}' "$work/template_run.txt")" ] || fail "the template's plugin differs from the built-in"

echo "== the CI kit (examples/ci) against these packages"
kit="$source/examples/ci/driftlab_gate.sh"
cd "$work/user"
export DRIFTLAB_ROOT="$work/ci_root"
bash "$kit" install "$debs" | grep -q "^driftlab $version " || fail "the kit's install step"
bash "$kit" packages /nonexistent "$debs" | grep -q "in $debs already" || fail "the kit rebuilt cached packages"
cp -r "$work/template" "$work/ci_plugin" && rm -rf "$work/ci_plugin/build"
bash "$kit" plugin "$work/ci_plugin" "$work/ci_plugin/build" >/dev/null
cat >> "$work/ci_plugin/gaussian_plugin.yaml" <<'YAML'
expect_sweep:
  seeds: 3
  plugin:
    ate_rmse_m: {mean: {max: 0.5}}
YAML
(cd "$work/ci_plugin" && DRIFTLAB_JUNIT="$work/pass.xml" DRIFTLAB_OUT="$work/pass" bash "$kit" gate gaussian_plugin.yaml --seeds 1..3 >/dev/null 2>&1) ||
  fail "the kit's gate failed an estimator within its bounds"
grep -q '<testsuite' "$work/pass.xml" && ! grep -q '<failure' "$work/pass.xml" || fail "the passing gate's JUnit"
status=0
(cd "$work/ci_plugin" && DRIFTLAB_JUNIT="$work/fail.xml" DRIFTLAB_OUT="$work/fail" bash "$kit" gate gaussian_plugin.yaml --seeds 1..3 \
   --set 'expect_sweep.plugin.ate_rmse_m.mean.max=0.000001' >/dev/null 2>&1) || status=$?
[ "$status" -eq 1 ] || fail "the kit's gate exited $status for a missed bound, not 1"
grep -q '<failure' "$work/fail.xml" || fail "the failing gate's JUnit has no failure"
# What a user copies calls the kit's steps, and nothing else of it.
/usr/bin/python3 - "$source/examples/ci" <<'PY'
import re, sys, yaml
folder = sys.argv[1]
steps = set(re.findall(r"^  (\w+)\)$", open(folder + "/driftlab_gate.sh").read(), re.M)) - {"*"}
for name in ("github-actions.yml", "gitlab-ci.yml"):
    text = open(f"{folder}/{name}").read()
    yaml.safe_load(text)
    commands = "\n".join(line for line in text.splitlines() if not line.lstrip().startswith("#"))
    used = re.findall(r"driftlab_gate\.sh (\S+)", commands)
    assert used and set(used) <= steps, f"{name} calls {used}; the kit has {sorted(steps)}"
    assert "gate" in used and "install" in used, f"{name} neither installs nor gates"
PY
echo "the Debian packages hold what they should and work from an empty root"
