"""The ctypes structs (ltmc/_native.py) have the C headers' layouts: every field's offset and each
struct's size, as a C compiler lays them out from codec/include/ltmc."""
import ctypes
import os
import shutil
import subprocess

import pytest

from ltmc import _native

DECODER_STRUCTS = [_native.ltmc_info, _native.ltmc_segment, _native.ltmc_settings]
ENCODER_STRUCTS = [_native.ltmc_encoder_settings, _native.ltmc_encoder_stats, _native.ltmc_encoder_gop]


def c_layouts(header, structs, tmp_path):
    """{struct name: [sizeof, offsetof each field...]} as compiled from `header`."""
    include = os.environ.get("LTMC_INCLUDE", "")
    compiler = os.environ.get("CC") or shutil.which("cc") or shutil.which("gcc")
    if not compiler or not os.path.exists(os.path.join(include, "ltmc", header)):
        pytest.skip("needs a C compiler and LTMC_INCLUDE/ltmc/%s" % header)
    lines = ["#include <stddef.h>", "#include <stdio.h>", "#include <ltmc/%s>" % header, "int main(void) {"]
    for s in structs:
        lines.append('printf("%s %%zu", sizeof(%s));' % (s.__name__, s.__name__))
        lines += ['printf(" %%zu", offsetof(%s, %s));' % (s.__name__, name) for name, _ in s._fields_]
        lines.append('printf("\\n");')
    lines.append("return 0; }")
    (tmp_path / "layout.c").write_text("\n".join(lines))
    subprocess.run([compiler, "-std=c99", "-I", include, str(tmp_path / "layout.c"), "-o", str(tmp_path / "layout")],
                   check=True)
    out = subprocess.run([str(tmp_path / "layout")], capture_output=True, text=True, check=True).stdout
    return {line.split()[0]: [int(x) for x in line.split()[1:]] for line in out.splitlines()}


def python_layout(s):
    return [ctypes.sizeof(s)] + [getattr(s, name).offset for name, _ in s._fields_]


@pytest.mark.parametrize("header, structs", [("ltmc.h", DECODER_STRUCTS), ("ltmc_encoder.h", ENCODER_STRUCTS)])
def test_ctypes_structs_have_the_headers_layouts(header, structs, tmp_path):
    layouts = c_layouts(header, structs, tmp_path)
    for s in structs:
        assert python_layout(s) == layouts[s.__name__], s.__name__
