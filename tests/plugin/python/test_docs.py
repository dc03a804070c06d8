"""The examples of docs/python.md run as written."""
import os
import pathlib
import re

from conftest import SOURCE_DIR


def test_the_examples_in_docs_python_md_run(tmp_path):
    text = (SOURCE_DIR / "docs" / "python.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert len(blocks) >= 2
    cwd = os.getcwd()
    os.chdir(tmp_path)  # the examples write their outputs where they run
    try:
        scope = {}
        for block in blocks:
            exec(compile(block, "docs/python.md", "exec"), scope)
    finally:
        os.chdir(cwd)
    assert (tmp_path / "wave.glb").is_file()
