#!/usr/bin/env python3
"""Checks that the Dockerfile's package lists cannot drift from the build.

  tools/check-dockerfile-packages.py [--binary build/rsym] [--repo DIR]

(a) The build stage installs exactly the build packages of .ci/install-deps (`--list build`),
    so the image builds and tests with what CI builds and tests with.
(b) Every find_package() in the repository's CMakeLists.txt files maps, through
    FIND_PACKAGE_DEV below, to a Debian package that both the build stage and install-deps
    install. A find_package() missing from the map is an error: add it there.
(c) The runtime stage installs the runtime package of every shared library the binary links
    directly (its DT_NEEDED entries). With --binary, ldd resolves each library to a file and
    `dpkg -S` names the package that owns it; without it, FIND_PACKAGE_RUNTIME gives the
    packages. Libraries of the base image (BASE_IMAGE_PACKAGES) need no entry. Libraries
    those libraries pull in come with apt's dependencies and are not listed.
(d) The build stage COPYs every top-level path the build and the tests read: CMakeLists.txt,
    each ${CMAKE_SOURCE_DIR}/DIR that a CMakeLists.txt globs or adds as a subdirectory (except
    OPTIONAL_SUBDIRS that the Dockerfile turns off), and each rsym_test::source_dir() + "/NAME" a test
    opens.
Runtime packages that the binary does not link are reported as warnings (image bloat).
Prints one line per problem and exits 1 if there is any error, 0 otherwise.
"""
import argparse
import os
import re
import shlex
import subprocess
import sys

# find_package() name -> the Debian bookworm package with its headers and CMake config.
FIND_PACKAGE_DEV = {
    "Eigen3": "libeigen3-dev",
    "TBB": "libtbb-dev",
    "spectra": "libspectra-dev",
    "CGAL": "libcgal-dev",
    "HDF5": "libhdf5-dev",
    "CLI11": "libcli11-dev",
    "Catch2": "catch2",
    "PNG": "libpng-dev",
    "ZLIB": "zlib1g-dev",
}
# find_package() name -> the runtime packages of the shared libraries it makes rsym link;
# header-only and test-only packages have none. Used only when no built binary is given.
FIND_PACKAGE_RUNTIME = {
    "Eigen3": [],
    "TBB": ["libtbb12"],
    "spectra": [],
    "CGAL": ["libgmp10"],  # CGAL's exact number types; libmpfr is dropped by --as-needed
    "HDF5": ["libhdf5-103-1"],
    "CLI11": [],
    "Catch2": [],
    "PNG": ["libpng16-16"],
    "ZLIB": ["zlib1g"],
}
# In every debian:bookworm-slim image: the C and C++ runtimes that apt itself needs.
BASE_IMAGE_PACKAGES = {"libc6", "libgcc-s1", "libstdc++6"}
# add_subdirectory() folders the image may leave out, with the -D setting that turns them off.
OPTIONAL_SUBDIRS = {"bench": "-DRSYM_BUILD_BENCH=OFF"}
# Runtime-stage packages that are programs, not libraries of rsym, and why they are there.
RUNTIME_TOOLS = {"tini": "PID 1 of the ENTRYPOINT, forwards signals to rsym"}


def dockerfile_instructions(text):
    """Yields (instruction, arguments) with continuation lines joined and comments dropped."""
    current = ""
    for line in text.splitlines():
        stripped = line.strip()
        if stripped.startswith("#") and not current.strip():
            continue
        if stripped.startswith("#"):
            continue  # a comment inside a continued instruction
        if stripped.endswith("\\"):
            current += stripped[:-1] + " "
            continue
        current += stripped
        if current.strip():
            parts = current.strip().split(None, 1)
            yield parts[0].upper(), parts[1] if len(parts) > 1 else ""
        current = ""


def apt_packages_by_stage(text):
    """Returns {stage name: set of packages named after `apt-get install`} for each FROM."""
    stages = {}
    stage = None
    for instruction, arguments in dockerfile_instructions(text):
        if instruction == "FROM":
            words = arguments.split()
            stage = words[2] if len(words) >= 3 and words[1].upper() == "AS" else words[0]
            stages[stage] = set()
        elif instruction == "RUN" and stage is not None:
            for command in re.split(r"&&|\|\||;|\|", arguments):
                words = shlex.split(command)
                while words and "=" in words[0]:  # leading VAR=value assignments
                    words.pop(0)
                if words[:2] in (["apt-get", "install"], ["apt", "install"]):
                    stages[stage].update(w for w in words[2:] if not w.startswith("-"))
    return stages


def build_stage_copies(text):
    """(set of top-level context paths that the build stage COPYs, the stage's RUN text)."""
    copied, runs, stage = set(), "", None
    for instruction, arguments in dockerfile_instructions(text):
        if instruction == "FROM":
            words = arguments.split()
            stage = words[2] if len(words) >= 3 else words[0]
        elif stage == "build" and instruction == "COPY" and "--from=" not in arguments:
            sources = [w for w in shlex.split(arguments) if not w.startswith("--")][:-1]
            copied.update(os.path.normpath(source).split(os.sep)[0] for source in sources)
        elif stage == "build" and instruction == "RUN":
            runs += arguments + "\n"
    return copied, runs


def paths_the_build_reads(repo):
    """{top-level path: why} for what CMake and the tests read from the source tree."""
    needed = {"CMakeLists.txt": "the top-level CMakeLists.txt"}
    for root, dirs, files in os.walk(repo):
        dirs[:] = [d for d in dirs if not d.startswith((".", "build")) and d != "node_modules"]
        for name in files:
            path = os.path.join(root, name)
            relative = os.path.relpath(path, repo)
            if name == "CMakeLists.txt" and relative.split(os.sep)[0] not in OPTIONAL_SUBDIRS:
                with open(path) as f:
                    text = f.read()
                for match in re.finditer(r"\$\{CMAKE_SOURCE_DIR\}/([\w.-]+)/", text):
                    if match.group(1) != "..":  # above the source tree (the data root): data, never in the image
                        needed.setdefault(match.group(1), f"named in {relative}")
                if os.path.dirname(relative) == "":
                    for match in re.finditer(r"^\s*add_subdirectory\s*\(\s*([\w.-]+)", text, re.M):
                        needed.setdefault(match.group(1), f"add_subdirectory in {relative}")
            elif relative.startswith("tests" + os.sep) and name.endswith((".cpp", ".h")):
                with open(path) as f:
                    for match in re.finditer(r'source_dir\(\)\)?\s*\+\s*"/?([\w.-]+)', f.read()):
                        if match.group(1) != "..":
                            needed.setdefault(match.group(1), f"read by {relative}")
    return needed


def find_package_names(repo):
    """Returns {name: [files]} for every find_package(NAME ...) in the repo's CMake files."""
    names = {}
    for root, dirs, files in os.walk(repo):
        dirs[:] = [d for d in dirs if not d.startswith((".", "build")) and d != "node_modules"]
        for name in files:
            if name == "CMakeLists.txt" or name.endswith(".cmake"):
                path = os.path.join(root, name)
                with open(path) as f:
                    for match in re.finditer(r"^[^#\n]*\bfind_package\s*\(\s*(\w+)", f.read(), re.M):
                        names.setdefault(match.group(1), []).append(os.path.relpath(path, repo))
    return names


def owning_package(path):
    """The Debian package that owns the file at path (trying the /usr-merged spellings)."""
    real = os.path.realpath(path)
    candidates = [path, real]
    for p in (path, real):
        if p.startswith("/usr/"):
            candidates.append(p[4:])
        else:
            candidates.append("/usr" + p)
    for candidate in candidates:
        result = subprocess.run(["dpkg", "-S", candidate], capture_output=True, text=True)
        if result.returncode == 0:
            return result.stdout.split(":", 1)[0].strip()
    return None


def linked_runtime_packages(binary, problems):
    """{package: [sonames]} for each DT_NEEDED library of binary, resolved by ldd and dpkg -S."""
    dynamic = subprocess.run(["readelf", "-d", binary], capture_output=True, text=True, check=True).stdout
    needed = re.findall(r"\(NEEDED\)\s+Shared library: \[([^\]]+)\]", dynamic)
    resolved = {}
    for line in subprocess.run(["ldd", binary], capture_output=True, text=True, check=True).stdout.splitlines():
        match = re.match(r"\s*(\S+) => (\S+)", line)
        if match:
            resolved[match.group(1)] = match.group(2)
    packages = {}
    for soname in needed:
        path = resolved.get(soname)
        if path is None or path == "not":
            problems.append(("error", f"{binary}: ldd cannot resolve {soname}"))
            continue
        package = owning_package(path)
        if package is None:
            problems.append(("error", f"{binary}: no Debian package owns {path} ({soname})"))
            continue
        packages.setdefault(package, []).append(soname)
    return packages


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repo", default=os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    parser.add_argument("--binary", help="a built rsym to read the linked libraries from")
    args = parser.parse_args()
    repo = args.repo
    problems = []

    with open(os.path.join(repo, "Dockerfile")) as f:
        dockerfile = f.read()
    stages = apt_packages_by_stage(dockerfile)
    if "build" not in stages or "runtime" not in stages:
        print("Dockerfile: expected stages named 'build' and 'runtime', found: " + ", ".join(stages))
        return 1
    build_stage, runtime_stage = stages["build"], stages["runtime"]

    listed = subprocess.run(["bash", os.path.join(repo, ".ci/install-deps"), "--list", "build"],
                            capture_output=True, text=True, check=True).stdout.split()
    install_deps = set(listed)

    # (a) install-deps' build list and the build stage are the same set.
    for p in sorted(install_deps - build_stage):
        problems.append(("error", f"{p}: in .ci/install-deps but not installed in the Dockerfile's build stage"))
    for p in sorted(build_stage - install_deps):
        problems.append(("error", f"{p}: installed in the Dockerfile's build stage but not in .ci/install-deps"))

    # (b) every find_package() has its -dev package in both.
    found = find_package_names(repo)
    for name, files in sorted(found.items()):
        dev = FIND_PACKAGE_DEV.get(name)
        where = ", ".join(sorted(set(files)))
        if dev is None:
            problems.append(("error", f"find_package({name}) in {where}: no Debian package in FIND_PACKAGE_DEV "
                                      "of tools/check-dockerfile-packages.py"))
            continue
        if dev not in build_stage:
            problems.append(("error", f"find_package({name}) in {where} needs {dev}, which the build stage lacks"))
        if dev not in install_deps:
            problems.append(("error", f"find_package({name}) in {where} needs {dev}, which .ci/install-deps lacks"))

    # (c) the runtime stage has the runtime package of every linked library.
    if args.binary:
        needed = linked_runtime_packages(args.binary, problems)
        source = f"linked by {args.binary}"
    else:
        needed = {}
        for name in found:
            for package in FIND_PACKAGE_RUNTIME.get(name, []):
                needed.setdefault(package, []).append(f"find_package({name})")
        source = "mapped from find_package() (no --binary given)"
    for package, libraries in sorted(needed.items()):
        if package not in runtime_stage and package not in BASE_IMAGE_PACKAGES:
            problems.append(("error", f"{package} ({', '.join(libraries)}, {source}) is missing from the runtime stage"))
    for package in sorted(runtime_stage - set(needed) - set(RUNTIME_TOOLS)):
        problems.append(("warning", f"{package}: installed in the runtime stage but not {source}"))
    for package in sorted(runtime_stage):
        if package.endswith("-dev"):
            problems.append(("error", f"{package}: a -dev package in the slim runtime stage"))

    # (d) the build stage copies everything the build and the tests read.
    copied, runs = build_stage_copies(dockerfile)
    for path, why in sorted(paths_the_build_reads(repo).items()):
        if path in copied:
            continue
        if path in OPTIONAL_SUBDIRS and OPTIONAL_SUBDIRS[path] in runs:
            continue
        problems.append(("error", f"{path} ({why}) is not copied into the build stage"))

    for severity, message in problems:
        print(f"check-dockerfile-packages: {severity}: {message}")
    errors = sum(1 for severity, _ in problems if severity == "error")
    print(f"check-dockerfile-packages: {len(build_stage)} build-stage packages, {len(found)} find_package() "
          f"names, runtime needs {', '.join(sorted(needed)) or 'nothing'} ({source}): "
          f"{errors} error(s)")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
