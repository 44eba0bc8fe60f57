"""The README's Python section runs as written (ctest `python_readme`).

Every ```python fenced block under the "## Python" heading of README.md
(until the next "## " heading) is run, in order, as one script in a fresh
temporary folder, with the module of this build on PYTHONPATH.
"""
import os
import pathlib
import re
import subprocess
import sys

README = pathlib.Path(os.environ.get("HAIRFAB_README", pathlib.Path(__file__).parents[2] / "README.md"))


def python_blocks(text):
    section = re.search(r"^## Python\s*$(.*?)(?=^## |\Z)", text, re.M | re.S)
    assert section, "README.md has no '## Python' section"
    return re.findall(r"^```python\n(.*?)^```", section.group(1), re.M | re.S)


def test_extractor_finds_blocks_only_in_the_python_section():
    text = "## A\n```python\nA\n```\n## Python\nx\n```python\nB\n```\n```sh\nC\n```\n```python\nD\n```\n## Z\n```python\nE\n```\n"
    assert python_blocks(text) == ["B\n", "D\n"]


def test_readme_python_section_runs(tmp_path):
    blocks = python_blocks(README.read_text(encoding="utf-8"))
    assert blocks, "the Python section holds no ```python block"
    script = tmp_path / "readme_example.py"
    script.write_text("\n".join(blocks))
    run = subprocess.run([sys.executable, str(script)], cwd=tmp_path, capture_output=True, text=True,
                         timeout=600)
    assert run.returncode == 0, f"stdout:\n{run.stdout}\nstderr:\n{run.stderr}"
