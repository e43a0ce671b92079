"""analysis/gpu_kit.py: the device side of the GPU kit on a small fake kit (its pieces
rejoin to the bytes they were cut from; a missing part 1, a changed file or another
elements.c are refused with what to do)."""

from __future__ import annotations

import hashlib
import importlib.util
import io
import json
import lzma
import os
import sys
import tarfile
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def _kit():
    spec = importlib.util.spec_from_file_location("gpu_kit", ROOT / "analysis" / "gpu_kit.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


kit = _kit()
PLUGIN = "_elements.cpython-312-x86_64-linux-gnu.so"


def fake_kit(tmp: Path) -> tuple[Path, Path, bytes]:
    """(stage, root, warp.so bytes): a staged kit of one wheel, a warp rest tarball, a
    warp.so cut in two xz pieces and a plugin, and a project root with elements.c."""
    stage, root = tmp / "stage", tmp / "root"
    stage.mkdir()
    (root / "mjcrash" / "plugin").mkdir(parents=True)
    (root / "mjcrash" / "plugin" / "elements.c").write_text("int x;\n")
    with zipfile.ZipFile(stage / "fakepkg-1.0-py3-none-any.whl", "w") as z:
        z.writestr("fakepkg/__init__.py", "VALUE = 1\n")
    with tarfile.open(stage / "warp_rest.tar.xz", "w:xz") as tar:
        data = b"__version__ = '0'\n"
        info = tarfile.TarInfo("warp/__init__.py")
        info.size = len(data)
        tar.addfile(info, io.BytesIO(data))
    so = os.urandom(300_000) + bytes(700_000)  # some incompressible, some not
    (stage / "warp.so.full").write_bytes(so)
    packed = tmp / "warp.so.xz"
    packed.write_bytes(lzma.compress(so, preset=1))
    pieces = kit.split(packed, packed.stat().st_size // 2, stage / "warp.so.xz.0",
                       stage / "warp.so.xz.1")
    (stage / "warp.so.full").unlink()
    (stage / PLUGIN).write_bytes(b"\x7fELF plugin")
    files = {f"part{1 if p.name.endswith('.0') else 2}/{p.name}": kit.sha256(p)
             for p in sorted(stage.iterdir())}
    manifest = {"warp_so": {"sha256": hashlib.sha256(so).hexdigest(),
                            "pieces": [p.name for p in pieces]},
                "plugin": {"file": PLUGIN,
                           "elements_c": kit.sha256(root / "mjcrash/plugin/elements.c")},
                "wheels": ["fakepkg-1.0-py3-none-any.whl"], "files": files,
                "python": "{}.{}".format(*sys.version_info[:2])}
    (stage / "manifest.json").write_text(json.dumps(manifest))
    return stage, root, so


def test_split_and_join_give_back_the_bytes(tmp_path: Path) -> None:
    data = os.urandom(5000)
    src = tmp_path / "a.xz"
    src.write_bytes(lzma.compress(data))
    for first in (1, src.stat().st_size // 3, src.stat().st_size, src.stat().st_size + 10):
        pieces = kit.split(src, first, tmp_path / f"p{first}.0", tmp_path / f"p{first}.1")
        assert b"".join(p.read_bytes() for p in pieces) == src.read_bytes(), first
        kit.join_xz(pieces, tmp_path / "out")
        assert (tmp_path / "out").read_bytes() == data, f"rejoined at {first} bytes"


def test_a_cut_short_stream_is_refused(tmp_path: Path) -> None:
    src = tmp_path / "a.xz"
    src.write_bytes(lzma.compress(os.urandom(5000)))
    first, _rest = kit.split(src, 100, tmp_path / "p.0", tmp_path / "p.1")
    with pytest.raises(ValueError, match="cut short"):
        kit.join_xz([first], tmp_path / "out")


def test_install_unpacks_the_kit(tmp_path: Path) -> None:
    stage, root, so = fake_kit(tmp_path)
    site = kit.install(stage, root)
    assert (site / "fakepkg" / "__init__.py").read_text() == "VALUE = 1\n"
    assert (site / "warp" / "__init__.py").is_file()
    assert (site / kit.WARP_SO).read_bytes() == so, "warp.so rebuilt from its pieces"
    assert (root / "mjcrash" / PLUGIN).read_bytes() == b"\x7fELF plugin"


def test_install_without_part_1_says_to_run_it_again(tmp_path: Path) -> None:
    stage, root, _ = fake_kit(tmp_path)
    (stage / "warp.so.xz.0").unlink()
    with pytest.raises(SystemExit, match=r"part1/warp\.so\.xz\.0 missing: part 1 is not on "
                                         r"this machine .* run part 1 again"):
        kit.install(stage, root)


def test_install_refuses_a_changed_file(tmp_path: Path) -> None:
    stage, root, _ = fake_kit(tmp_path)
    with (stage / "warp.so.xz.1").open("ab") as f:
        f.write(b"x")
    with pytest.raises(SystemExit, match=r"part2/warp\.so\.xz\.1: SHA-256 differs"):
        kit.install(stage, root)


def test_install_refuses_a_plugin_built_from_another_source(tmp_path: Path) -> None:
    stage, root, _ = fake_kit(tmp_path)
    (root / "mjcrash" / "plugin" / "elements.c").write_text("int y;\n")
    with pytest.raises(SystemExit, match="elements.c is not the one .* pack again"):
        kit.install(stage, root)
    assert not (root / "mjcrash" / PLUGIN).exists(), "nothing installed"


def test_install_refuses_a_kit_for_another_python(tmp_path: Path) -> None:
    stage, root, _ = fake_kit(tmp_path)
    manifest = json.loads((stage / "manifest.json").read_text())
    manifest["python"] = "2.7"
    (stage / "manifest.json").write_text(json.dumps(manifest))
    with pytest.raises(SystemExit, match=r"this Python is 3\.\d+, the kit was packed for 2\.7"):
        kit.install(stage, root)
