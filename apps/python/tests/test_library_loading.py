"""Where the module finds its libraries: its own folder first (an add-on carrying the .so files),
then the build's _library_paths.py, then the system."""
import ctypes.util
import os
import shutil
import subprocess
import sys

import pytest

import ltmc
from ltmc import _library_paths, _native


def copy_package(destination, libraries):
    """This ltmc package's .py files, without _library_paths.py, and `libraries`, into destination/ltmc."""
    source = os.path.dirname(ltmc.__file__)
    os.makedirs(os.path.join(destination, "ltmc"))
    for name in os.listdir(source):
        if name.endswith(".py") and name != "_library_paths.py":
            shutil.copy(os.path.join(source, name), os.path.join(destination, "ltmc", name))
    for library in libraries:
        shutil.copy(library, os.path.join(destination, "ltmc", os.path.basename(library).split(".so")[0] + ".so.0"))


def run_python(path, code):
    env = dict(os.environ, PYTHONPATH=str(path))
    return subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)


def test_libraries_in_the_packages_folder_come_first(tmp_path, files):
    libraries = [_library_paths.DECODER]
    if ltmc.encoder_available():
        libraries.append(_native.encoder_library()._name)
    copy_package(tmp_path, libraries)
    result = run_python(tmp_path, "import ltmc; from ltmc import _native\n"
                        "print(_native.decoder_library()._name)\n"
                        "print(ltmc.open(%r).frame_count)\n"
                        "print(ltmc.encoder_available() and _native.encoder_library()._name)" % files["gop10"])
    assert result.returncode == 0, result.stderr
    decoder, frames, encoder = result.stdout.split()
    assert decoder == str(tmp_path / "ltmc" / "libltmc.so.0") and frames == "40"
    assert encoder == (str(tmp_path / "ltmc" / "libltmc_enc.so.0") if len(libraries) == 2 else "False")


def test_the_build_copy_finds_the_built_decoder():
    assert os.path.samefile(_native.decoder_library()._name, _library_paths.DECODER)


def test_without_a_library_import_works_and_use_raises_os_error(tmp_path):
    if ctypes.util.find_library("ltmc"):
        pytest.skip("an installed libltmc would be found")
    copy_package(tmp_path, [])
    result = run_python(tmp_path, "import ltmc\ntry:\n    ltmc.open('x.ltmc')\nexcept OSError as e:\n    print(e)")
    assert result.returncode == 0 and "libltmc" in result.stdout, result.stderr
