#!/usr/bin/env python3
"""Runs the Dockerfile's stages without a Docker engine: each stage in a chroot of a minimal
Debian bookworm made by debootstrap, executing its own FROM/RUN/COPY/WORKDIR/USER/ENV/ARG lines.

  tools/docker-emulate.py prepare
      debootstrap --variant=minbase bookworm once, kept as a tarball in the tools cache
      (RSYM_TOOLS_CACHE, default ~/.cache/rsym-tools); needs root, debootstrap and apt access.
  tools/docker-emulate.py build OUT [--stage NAME] [--stage-root NAME=DIR] [--dockerfile F]
      runs the stages up to NAME (default: the last) and leaves the last one's file system in
      OUT/root with its USER, WORKDIR, ENV, ENTRYPOINT and CMD in OUT/image.json.
      --stage-root build=DIR skips running stage "build" and uses DIR as its file system
      (COPY --from=build then copies from DIR), e.g. to test the runtime stage on a host build.
  tools/docker-emulate.py run OUT [--volume HOST:PATH] [--user UID:GID] [-- ARGS...]
      `docker run` of that image: ENTRYPOINT + (ARGS or CMD), as its USER in its WORKDIR.
      Exits with the command's exit code.

Both debian:bookworm and debian:bookworm-slim start from the minbase tarball, which holds the
packages of priority required (about what bookworm-slim holds, fewer than debian:bookworm),
so a package that a stage needs but does not install is missing here too. Each RUN runs in a
private mount namespace with /proc mounted; nothing stays mounted afterwards. Only what this
project's Dockerfile uses is supported: other instructions are an error, not ignored.
"""
import argparse
import json
import os
import re
import shlex
import shutil
import subprocess
import sys
import tarfile
import tempfile

DEFAULT_PATH = "/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin"
BASE_IMAGES = {"debian:bookworm", "debian:bookworm-slim"}
REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def cache_dir():
    default = os.path.join(os.environ.get("XDG_CACHE_HOME", os.path.expanduser("~/.cache")), "rsym-tools")
    return os.environ.get("RSYM_TOOLS_CACHE", default)


def base_tarball():
    return os.path.join(cache_dir(), "debian-bookworm-minbase.tar")


def prepare():
    if os.path.exists(base_tarball()):
        print(f"docker-emulate: {base_tarball()} exists")
        return 0
    if shutil.which("debootstrap") is None:
        sys.exit("docker-emulate: debootstrap not found (apt-get install debootstrap)")
    os.makedirs(cache_dir(), exist_ok=True)
    with tempfile.TemporaryDirectory(dir=cache_dir()) as tmp:
        root = os.path.join(tmp, "root")
        subprocess.run(["debootstrap", "--variant=minbase", "bookworm", root], check=True,
                       stdout=subprocess.DEVNULL)
        # As in the Docker images: no package caches, no recommends.
        with open(os.path.join(root, "etc/apt/apt.conf.d/90rsym-emulate"), "w") as f:
            f.write('APT::Install-Recommends "false";\n')
        subprocess.run(["tar", "-C", root, "-cf", base_tarball() + ".tmp", "."], check=True)
        os.replace(base_tarball() + ".tmp", base_tarball())
    print(f"docker-emulate: wrote {base_tarball()}")
    return 0


def instructions(path):
    """(line number, INSTRUCTION, arguments) with continuations joined and comments dropped."""
    result, current, start = [], "", None
    with open(path) as f:
        for number, line in enumerate(f, 1):
            stripped = line.strip()
            if stripped.startswith("#") or (not stripped and not current):
                continue
            start = start or number
            if stripped.endswith("\\"):
                current += stripped[:-1] + " "
                continue
            current += stripped
            word, _, rest = current.partition(" ")
            result.append((start, word.upper(), rest.strip()))
            current, start = "", None
    return result


def passwd_entry(root, user):
    """(uid, gid, home) of user (a name or a number, optionally NAME:GROUP) inside root."""
    name, _, group = user.partition(":")
    entry = None
    with open(os.path.join(root, "etc/passwd")) as f:
        for line in f:
            fields = line.rstrip("\n").split(":")
            if fields[0] == name or fields[2] == name:
                entry = fields
    if entry is None:
        if not name.isdigit():
            sys.exit(f"docker-emulate: unknown user {name}")
        entry = [name, "", name, group or name, "", "/", ""]
    gid = entry[3]
    if group:
        gid = group
        if not group.isdigit():
            with open(os.path.join(root, "etc/group")) as f:
                gid = next(line.split(":")[2] for line in f if line.split(":")[0] == group)
    return int(entry[2]), int(gid), entry[5]


def in_root(root, image, argv, volumes=()):
    """Runs argv in root as image's user and workdir, in a private mount namespace."""
    uid, gid, home = passwd_entry(root, image["user"])
    env = {"PATH": DEFAULT_PATH, "HOME": home if uid else "/root", "HOSTNAME": "emulated"}
    env.update(image["env"])
    mounts = [f"mount -t proc proc {shlex.quote(os.path.join(root, 'proc'))}"]
    for host, target in volumes:
        inside = os.path.join(root, target.lstrip("/"))
        os.makedirs(inside, exist_ok=True)
        mounts.append(f"mount --bind {shlex.quote(host)} {shlex.quote(inside)}")
    chroot = ["chroot", f"--userspec={uid}:{gid}", "--groups=" + str(gid), root,
              "/usr/bin/env", "-i"] + [f"{k}={v}" for k, v in env.items()] + \
             ["/bin/sh", "-c", 'cd "$0" && exec "$@"', image["workdir"]] + argv
    script = " && ".join(mounts) + " && exec " + " ".join(shlex.quote(a) for a in chroot)
    return subprocess.run(["unshare", "--mount", "--propagation", "private", "--pid", "--fork", "/bin/sh", "-c", script]).returncode


def copy_into(sources, destination, root, image, context):
    """COPY semantics: a directory's contents are copied; several sources need a directory."""
    target = os.path.join(image["workdir"], destination) if not destination.startswith("/") else destination
    into_directory = destination.endswith("/") or len(sources) > 1
    target_path = os.path.join(root, target.lstrip("/"))
    for source in sources:
        from_path = os.path.join(context, source.lstrip("/"))
        if not os.path.exists(from_path):
            sys.exit(f"docker-emulate: COPY {source}: not found in {context}")
        if os.path.isdir(from_path):
            shutil.copytree(from_path, target_path, symlinks=True, dirs_exist_ok=True)
        else:
            dest = os.path.join(target_path, os.path.basename(source)) if into_directory else target_path
            os.makedirs(os.path.dirname(dest), exist_ok=True)
            shutil.copy2(from_path, dest)


def build(args):
    if not os.path.exists(base_tarball()):
        sys.exit(f"docker-emulate: no base image; run `{sys.argv[0]} prepare` first")
    overrides = dict(item.split("=", 1) for item in args.stage_root)
    out = os.path.abspath(args.out)
    os.makedirs(out, exist_ok=True)
    stage_roots = dict(overrides)
    lines = instructions(args.dockerfile)
    names = [re.split(r"\s+AS\s+", rest, flags=re.I)[-1] for _, word, rest in lines if word == "FROM"]
    if args.stage is None:
        args.stage = names[-1]
    elif args.stage not in names:
        sys.exit(f"docker-emulate: no stage named {args.stage} (stages: {', '.join(names)})")
    stage, root, image, skipping = None, None, None, False
    for number, word, rest in lines:
        where = f"{args.dockerfile}:{number}"
        if word == "FROM":
            if stage == args.stage:
                break
            match = re.fullmatch(r"(\S+)(?:\s+AS\s+(\S+))?", rest, re.I)
            base, stage = match.group(1), match.group(2) or match.group(1)
            if base not in BASE_IMAGES:
                sys.exit(f"{where}: docker-emulate only knows {sorted(BASE_IMAGES)}, not {base}")
            skipping = stage in overrides
            print(f"docker-emulate: stage {stage}" + (f" = {overrides[stage]} (given)" if skipping else f" from {base}"))
            if skipping:
                continue
            root = os.path.join(out, "root") if stage == args.stage else tempfile.mkdtemp(prefix=f"stage-{stage}-", dir=out)
            if os.path.exists(root) and os.listdir(root):
                sys.exit(f"docker-emulate: {root} is not empty")
            os.makedirs(root, exist_ok=True)
            with tarfile.open(base_tarball()) as tar:
                tar.extractall(root)
            shutil.copy("/etc/resolv.conf", os.path.join(root, "etc/resolv.conf"))
            stage_roots[stage] = root
            image = {"user": "root", "workdir": "/", "env": {}, "entrypoint": [], "cmd": []}
            continue
        if skipping:
            continue
        if word == "RUN":
            argv = json.loads(rest) if rest.startswith("[") else ["/bin/sh", "-c", rest]
            print(f"docker-emulate: {where} RUN {rest[:100]}", flush=True)
            status = in_root(root, image, argv)
            if status != 0:
                sys.exit(f"docker-emulate: {where}: RUN failed with exit code {status}")
        elif word == "WORKDIR":
            image["workdir"] = os.path.normpath(os.path.join(image["workdir"], rest))
            os.makedirs(os.path.join(root, image["workdir"].lstrip("/")), exist_ok=True)
        elif word == "COPY":
            words = shlex.split(rest)
            options = [w for w in words if w.startswith("--")]
            paths = [w for w in words if not w.startswith("--")]
            context = os.path.dirname(os.path.abspath(args.dockerfile))
            for option in options:
                if option.startswith("--from="):
                    context = stage_roots[option.split("=", 1)[1]]
                else:
                    sys.exit(f"{where}: COPY option {option} is not supported by docker-emulate")
            copy_into(paths[:-1], paths[-1], root, image, context)
        elif word == "USER":
            image["user"] = rest
        elif word in ("ENV", "ARG"):
            # Both set the stage's environment here (an ARG's default; no --build-arg).
            for pair in shlex.split(rest):
                key, _, value = pair.partition("=")
                image["env"][key] = value
        elif word in ("ENTRYPOINT", "CMD"):
            image[word.lower()] = json.loads(rest) if rest.startswith("[") else ["/bin/sh", "-c", rest]
        elif word != "LABEL":
            sys.exit(f"{where}: {word} is not supported by docker-emulate")
    with open(os.path.join(out, "image.json"), "w") as f:
        json.dump(image, f, indent=1)
    for name, path in stage_roots.items():  # intermediate stages are not kept
        if name not in overrides and path != os.path.join(out, "root"):
            shutil.rmtree(path)
    print(f"docker-emulate: image of stage {stage} in {out}")
    return 0


def run(args):
    out = os.path.abspath(args.out)
    with open(os.path.join(out, "image.json")) as f:
        image = json.load(f)
    if args.user:
        image["user"] = args.user
    volumes = [tuple(v.split(":", 1)) for v in args.volume]
    return in_root(os.path.join(out, "root"), image, image["entrypoint"] + (args.args or image["cmd"]), volumes)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="action", required=True)
    sub.add_parser("prepare")
    b = sub.add_parser("build")
    b.add_argument("out")
    b.add_argument("--stage")
    b.add_argument("--stage-root", action="append", default=[])
    b.add_argument("--dockerfile", default=os.path.join(REPO, "Dockerfile"))
    r = sub.add_parser("run")
    r.add_argument("out")
    r.add_argument("--volume", action="append", default=[])
    r.add_argument("--user")
    argv = sys.argv[1:]
    command = argv[argv.index("--") + 1:] if "--" in argv else []
    args = parser.parse_args(argv[:argv.index("--")] if "--" in argv else argv)
    args.args = command
    if os.geteuid() != 0:
        sys.exit("docker-emulate: needs root (chroot, mount namespaces)")
    if args.action == "prepare":
        return prepare()
    return build(args) if args.action == "build" else run(args)


if __name__ == "__main__":
    sys.exit(main())
