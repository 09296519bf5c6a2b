"""The README's Python examples run as written (the repository's README.md, and python/README.md
that an sdist carries)."""

import os
import re

import pytest

from conftest import HERE, ROOT


def examples(path, section=None):
    text = path.read_text()
    if section is not None:
        text = text.split(section, 1)[1].split("\n## ", 1)[0]
    return re.findall(r"```python\n(.*?)```", text, re.S)


@pytest.mark.parametrize("path,section", [(ROOT / "README.md", "\n## Python\n"),
                                          (HERE.parent / "README.md", None)])
def test_readme_examples_run(tmp_path, path, section):
    if not path.is_file():
        pytest.skip("%s is not in this tree" % path)
    blocks = examples(path, section)
    assert blocks, "no python example in %s" % path
    cwd = os.getcwd()
    os.chdir(tmp_path)  # the examples write their images here
    try:
        for code in blocks:
            try:
                exec(compile(code, str(path), "exec"), {})
            except NotImplementedError as e:  # PNG where the build found no libpng
                if "png" not in str(e).lower():
                    raise
    finally:
        os.chdir(cwd)
