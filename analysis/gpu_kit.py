"""The GPU benchmark kit: what ``analysis/bench_warp.py --device cuda`` needs on a lent
device machine, packed here and unpacked there.

Why a kit: the device machine (the tool library's ``device`` entry) reaches no package
index and takes at most 64 MiB a call, the working tree included. Its image has Python
3.12 with numpy, scipy, pyarrow, tqdm, threadpoolctl, absl-py, fsspec, zipp and
typing-extensions, but neither MuJoCo nor Warp, and warp-lang's wheel alone is 150 MB
(its ``warp/bin/warp.so`` is 303 MB, 78 MB under ``xz -9``). So the kit travels in two
calls to one warm machine (it stays warm 30 s after a call), and leaves out what a
CUDA run does not load: ``warp-clang.so`` (Warp's CPU compiler, 69 MB; Warp runs
without it, CPU device off) and Warp's examples.

Here (network; the device's Python, 3.12, to build the plugin for it)::

    python analysis/gpu_kit.py pack [--python-exe /root/.pyenv/versions/3.12.1/bin/python]

writes ``.gpu/part1`` and ``.gpu/part2`` (git-ignored), each under the call's limit
beside the working tree as it is then (part 1 fills what the tree leaves, less
:data:`MARGIN`: pack again after the tree has grown), and prints the two device calls::

    run(carry=[".gpu/part1"], command="python3 analysis/gpu_kit.py device --part 1")
    run(carry=[".gpu/part2"], command="python3 analysis/gpu_kit.py device --part 2")

Part 1 stages its files in ``/tmp/mjcrash-gpu`` on the machine. Part 2 stages the rest,
checks every file's SHA-256 against the kit's manifest, rebuilds ``warp.so``, unpacks
the wheels into ``/tmp/mjcrash-gpu/site``, puts the plugin built for that Python
beside the package (``mjcrash/_elements.cpython-312-...so``; refused if
``mjcrash/plugin/elements.c`` is not the one it was built from), prints what it found
(``nvidia-smi -L``, the Warp devices) and runs the benchmark with the arguments after
``--`` (default :data:`BENCH_ARGS`, sized to end within a call), its JSON and log into
``$OUT``. A part 2 that finds no part 1 (the machine went back between the calls) says
so: run part 1 again, then part 2 at once.

The versions are those of the environment this runs in (``pack`` reads them with
importlib.metadata), i.e. the ones the CPU tests ran with. The device side was
rehearsed here in a Python 3.12 venv holding only the image's packages: part 1, then
part 2 with ``--no-bench`` (the C engine ran ``frontal_56kph`` with the plugin built
for 3.12; Warp loaded without its CPU compiler), then ``bench_warp.py --device cpu``
on the kit's site with ``warp-clang.so`` put back. CUDA itself was not: no device was
lent when this was written. tests/test_gpu_kit.py holds the unpacking on a fake kit.
"""

from __future__ import annotations

import argparse
import hashlib
import importlib.metadata
import io
import json
import lzma
import os
import shutil
import subprocess
import sys
import tarfile
import tempfile
import zipfile
from collections.abc import Sequence
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
KIT = ROOT / ".gpu"
#: bytes a device call carries at most (the working tree and the carried paths)
CALL_LIMIT = 64 * 2**20
#: bytes kept free under CALL_LIMIT for files the tree gains after packing
MARGIN = 4 * 2**20
#: the device image's Python
DEVICE_PYTHON = "3.12"
#: distributions the device lacks, by the name this environment knows them by
WHEELS = ("mujoco", "mujoco-core", "mujoco-warp", "warp-lang", "etils", "pint",
          "flexcache", "flexparser", "platformdirs", "tomli-w")
#: files of the warp-lang wheel a CUDA run does not load
WARP_DROPPED = ("warp/bin/warp-clang.so", "warp/examples/")
WARP_SO = "warp/bin/warp.so"
#: where the device side stages and installs (outside the working tree)
STAGE = Path("/tmp/mjcrash-gpu")
#: the benchmark's arguments on the device: a few minutes in all, the Warp kernels'
#: compile included (16 cores for the C engine and its process pool)
BENCH_ARGS = ("--worlds", "1024", "8192", "65536", "--steps", "1000", "--repeats", "3",
              "--pool-cases", "256")
#: the installed kit's check before the benchmark: the C engine (the plugin built for
#: this Python) runs a scene, and Warp lists its devices
SMOKE = ("import mujoco, mujoco_warp, warp; from mjcrash import scenes; "
         "from mjcrash.engine import simulate; r = simulate(scenes.load('frontal_56kph')); "
         "print(f'C engine: frontal_56kph, energy error {r.energy_error:.2e}, mujoco "
         "{mujoco.__version__}, mujoco_warp {mujoco_warp.__version__}'); warp.init(); "
         "print('Warp devices:', warp.get_devices())")
PLATFORMS = ("manylinux_2_28_x86_64", "manylinux_2_27_x86_64", "manylinux_2_17_x86_64",
             "manylinux2014_x86_64", "manylinux1_x86_64")


def sha256(path: Path) -> str:
    """Hex SHA-256 of a file."""
    h = hashlib.sha256()
    with path.open("rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def split(path: Path, first: int, out_first: Path, out_rest: Path) -> list[Path]:
    """Cut ``path`` into its first ``first`` bytes (into ``out_first``) and the rest
    (``out_rest``, if any); returns the pieces in order."""
    pieces = []
    with path.open("rb") as f:
        for target, size in ((out_first, first), (out_rest, -1)):
            data = f.read(size)
            if data:
                target.write_bytes(data)
                pieces.append(target)
    return pieces


def join_xz(pieces: Sequence[Path], target: Path) -> None:
    """Concatenate the pieces of an xz stream and decompress them into ``target``."""
    decomp = lzma.LZMADecompressor()
    target.parent.mkdir(parents=True, exist_ok=True)
    with target.open("wb") as out:
        for p in pieces:
            with p.open("rb") as f:
                for block in iter(lambda f=f: f.read(1 << 22), b""):
                    out.write(decomp.decompress(block))
    if not decomp.eof:
        raise ValueError(f"{target.name}: the xz stream of {len(pieces)} pieces is cut short")


def tree_bytes() -> int:
    """Bytes of the working tree that travels (tracked and untracked-not-ignored files)."""
    names = subprocess.run(["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
                           cwd=ROOT, check=True, capture_output=True).stdout.split(b"\0")
    return sum((ROOT / n.decode()).stat().st_size for n in names
               if n and (ROOT / n.decode()).is_file())


def pinned() -> dict[str, str]:
    """{distribution: version} of :data:`WHEELS` as installed here."""
    return {name: importlib.metadata.version(name) for name in WHEELS}


def download(pins: dict[str, str], into: Path) -> list[Path]:
    """The device Python's wheels of ``pins`` (no dependencies: each is named)."""
    into.mkdir(parents=True, exist_ok=True)
    cmd = [sys.executable, "-m", "pip", "download", "-q", "--no-deps", "--only-binary=:all:",
           "--python-version", DEVICE_PYTHON, "--implementation", "cp", "-d", str(into)]
    for p in PLATFORMS:
        cmd += ["--platform", p]
    subprocess.run(cmd + [f"{n}=={v}" for n, v in pins.items()], check=True)
    norm = {n.replace("-", "_").lower(): v for n, v in pins.items()}
    found = [w for w in sorted(into.glob("*.whl"))
             if norm.get(w.name.split("-")[0].lower()) == w.name.split("-")[1]]
    if len(found) != len(pins):
        raise RuntimeError(f"wheels found {[w.name for w in found]}, wanted {sorted(pins)}")
    return found


def device_python() -> str:
    """A local interpreter of the device's Python version (:data:`DEVICE_PYTHON`)."""
    candidates = [shutil.which(f"python{DEVICE_PYTHON}")] + sorted(
        str(p) for p in Path.home().glob(f".pyenv/versions/{DEVICE_PYTHON}*/bin/python"))
    for exe in filter(None, candidates):
        got = subprocess.run([exe, "-c", "import sys; print('%d.%d' % sys.version_info[:2])"],
                             capture_output=True, text=True)
        if got.returncode == 0 and got.stdout.strip() == DEVICE_PYTHON:
            return exe
    raise SystemExit(f"no Python {DEVICE_PYTHON} here to build the plugin for the device "
                     "(install one, or name it with --python-exe)")


def build_plugin(python_exe: str, into: Path) -> Path:
    """The plugin (mjcrash/_elements) built for ``python_exe``'s version: mjcrash's wheel
    built in pip's isolated environment, the library taken out of it."""
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([python_exe, "-m", "pip", "wheel", "-q", "--no-deps", "-w", tmp,
                        str(ROOT)], check=True)
        (wheel,) = Path(tmp).glob("mjcrash-*.whl")
        with zipfile.ZipFile(wheel) as z:
            (name,) = [n for n in z.namelist() if n.startswith("mjcrash/_elements")]
            target = into / Path(name).name
            target.write_bytes(z.read(name))
    return target


def pack(python_exe: str) -> int:
    """Write .gpu/part1 and .gpu/part2; print the device calls."""
    pins = pinned()
    cache = KIT / "cache"
    wheels = download(pins, cache)
    # built aside and moved into place at the end: a pack that fails leaves the last kit
    building = KIT / "building"
    shutil.rmtree(building, ignore_errors=True)
    p1, p2, work = building / "part1", building / "part2", building / "work"
    for d in (p1, p2, work):
        d.mkdir(parents=True)
    tree = tree_bytes()
    (warp_wheel,) = [w for w in wheels if w.name.startswith("warp_lang-")]
    # warp-lang: warp.so xz-compressed and cut in two, the rest as one tarball
    with zipfile.ZipFile(warp_wheel) as z:
        so = work / "warp.so"
        so.write_bytes(z.read(WARP_SO))
        with tarfile.open(p2 / "warp_rest.tar.xz", "w:xz") as tar:
            for info in z.infolist():
                n = info.filename
                if n == WARP_SO or any(n.startswith(d) for d in WARP_DROPPED) or n.endswith("/"):
                    continue
                member = tarfile.TarInfo(n)
                data = z.read(n)
                member.size = len(data)
                member.mode = 0o755 if n.endswith(".so") else 0o644
                tar.addfile(member, io.BytesIO(data))
    xz = cache / f"warp.so.{sha256(so)[:16]}.xz"  # minutes to make: kept with the wheels
    if not xz.is_file():
        if shutil.which("xz"):
            subprocess.run(["xz", "-9", "-T0", "-k", "-f", str(so)], check=True)
            (work / "warp.so.xz").rename(xz)
        else:
            xz.write_bytes(lzma.compress(so.read_bytes(), preset=9))
    for w in wheels:
        if w is not warp_wheel:
            shutil.copy2(w, p2 / w.name)
    plugin = build_plugin(python_exe, p2)
    room = CALL_LIMIT - MARGIN - tree
    pieces = split(xz, room, p1 / "warp.so.xz.0", p2 / "warp.so.xz.1")
    manifest = {
        "versions": pins, "python": DEVICE_PYTHON,
        "warp_so": {"sha256": sha256(so), "pieces": [p.name for p in pieces]},
        "plugin": {"file": plugin.name, "elements_c": sha256(ROOT / "mjcrash/plugin/elements.c")},
        "wheels": [w.name for w in wheels if w is not warp_wheel],
        "files": {f"{p.parent.name}/{p.name}": sha256(p)
                  for part in (p1, p2) for p in sorted(part.iterdir())},
    }
    (p2 / "manifest.json").write_text(json.dumps(manifest, indent=2) + "\n")
    shutil.rmtree(work)
    for part in (p1, p2):
        size = sum(p.stat().st_size for p in part.iterdir())
        print(f".gpu/{part.name}: {size / 2**20:.1f} MiB (with the tree: "
              f"{(size + tree) / 2**20:.1f} of {CALL_LIMIT / 2**20:.0f})")
        if size + tree > CALL_LIMIT:
            raise SystemExit(f"{part.name} does not fit one call (the last kit is kept)")
    for part in (p1, p2):
        shutil.rmtree(KIT / part.name, ignore_errors=True)
        part.rename(KIT / part.name)
    building.rmdir()
    print('device call 1: carry [".gpu/part1"], command '
          '"python3 analysis/gpu_kit.py device --part 1"')
    print('device call 2, at once: carry [".gpu/part2"], command '
          '"python3 analysis/gpu_kit.py device --part 2"')
    return 0


def stage(part: Path, stage_dir: Path) -> None:
    """Copy a part's files into the stage."""
    stage_dir.mkdir(parents=True, exist_ok=True)
    for p in sorted(part.iterdir()):
        shutil.copy2(p, stage_dir / p.name)


def install(stage_dir: Path, root: Path = ROOT) -> Path:
    """Check the staged kit, rebuild warp.so, unpack the wheels into ``stage_dir/site``
    and put the plugin beside the package; returns the site folder."""
    manifest_file = stage_dir / "manifest.json"
    if not manifest_file.is_file():
        raise SystemExit(f"{stage_dir}: no manifest.json: stage part 2 first")
    manifest = json.loads(manifest_file.read_text())
    here_python = "{}.{}".format(*sys.version_info[:2])
    if here_python != manifest["python"]:
        raise SystemExit(f"this Python is {here_python}, the kit was packed for "
                         f"{manifest['python']} (its wheels and plugin): set DEVICE_PYTHON "
                         "in analysis/gpu_kit.py and pack again")
    missing = [k for k in manifest["files"] if not (stage_dir / Path(k).name).is_file()]
    if missing:
        raise SystemExit(
            f"{stage_dir}: {', '.join(missing)} missing: part 1 is not on this machine (it "
            "went back between the calls, 30 s after the last one): run part 1 again, then "
            "part 2 at once")
    for name, digest in manifest["files"].items():
        if sha256(stage_dir / Path(name).name) != digest:
            raise SystemExit(f"{name}: SHA-256 differs from the manifest: pack again")
    here = sha256(root / "mjcrash/plugin/elements.c")
    if here != manifest["plugin"]["elements_c"]:
        raise SystemExit("mjcrash/plugin/elements.c is not the one the kit's plugin was "
                         "built from: pack again")
    site = stage_dir / "site"
    shutil.rmtree(site, ignore_errors=True)
    site.mkdir()
    for w in manifest["wheels"]:
        with zipfile.ZipFile(stage_dir / w) as z:
            z.extractall(site)
    with tarfile.open(stage_dir / "warp_rest.tar.xz") as tar:
        tar.extractall(site, filter="data")
    so = site / WARP_SO
    join_xz([stage_dir / p for p in manifest["warp_so"]["pieces"]], so)
    if sha256(so) != manifest["warp_so"]["sha256"]:
        raise SystemExit("warp.so rebuilt from its pieces differs from the original")
    so.chmod(0o755)
    plugin = manifest["plugin"]["file"]
    shutil.copy2(stage_dir / plugin, root / "mjcrash" / plugin)
    return site


def device(part: int, bench_args: Sequence[str], *, bench: bool = True) -> int:
    """The device side: stage part 1, or stage part 2, install, check (:data:`SMOKE`) and
    benchmark (``bench``)."""
    src = ROOT / ".gpu" / f"part{part}"
    if not src.is_dir():
        raise SystemExit(f"{src}: not carried (name it in the call's carry)")
    stage(src, STAGE)
    if part == 1:
        print(f"part 1 staged in {STAGE}; run part 2 now")
        return 0
    site = install(STAGE)
    out = Path(os.environ.get("OUT", STAGE / "out"))
    out.mkdir(parents=True, exist_ok=True)
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT), str(site)]),
           "PYTHONUNBUFFERED": "1"}
    if shutil.which("nvidia-smi"):
        subprocess.run(["nvidia-smi", "-L"], check=False)
    subprocess.run([sys.executable, "-c", SMOKE], env=env, check=True)
    if not bench:
        return 0
    args = list(bench_args) or list(BENCH_ARGS)
    cmd = [sys.executable, str(ROOT / "analysis" / "bench_warp.py"), "--device", "cuda",
           "--json", str(out / "bench_warp_cuda.json"), *args]
    with (out / "bench_warp_cuda.log").open("w") as log:
        proc = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                text=True)
        assert proc.stdout is not None
        for line in proc.stdout:
            sys.stdout.write(line)
            log.write(line)
        return proc.wait()


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="verb", required=True)
    p = sub.add_parser("pack", help="here: write .gpu/part1 and .gpu/part2")
    p.add_argument("--python-exe", default=None,
                   help=f"a Python {DEVICE_PYTHON} to build the plugin with (default: the "
                        "first found on PATH or under ~/.pyenv)")
    d = sub.add_parser("device", help="on the device machine: stage a part (2: and run)")
    d.add_argument("--part", type=int, choices=(1, 2), required=True)
    d.add_argument("--no-bench", action="store_true", help="install and check only")
    d.add_argument("bench_args", nargs="*", help="after --: bench_warp.py's arguments")
    args = ap.parse_args()
    if args.verb == "pack":
        return pack(args.python_exe or device_python())
    return device(args.part, args.bench_args, bench=not args.no_bench)


if __name__ == "__main__":
    raise SystemExit(main())
